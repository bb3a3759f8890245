"""The run cache: one small JSON file per finished run, keyed by its `run_id`.

`results/cache/<run_id[:2]>/<run_id>.json` holds `{"schema_version", "kind": "run",
"run_id", "metrics"}`. Entries are written atomically (temporary file, fsync, rename),
so a process killed mid-write leaves no entry rather than half of one; an entry that is
unreadable, of another schema version or of another run is a miss, and is overwritten.
JSON, not Parquet: writing takes ~1 ms (mostly the fsync) against ~4 ms, reading
~0.02 ms against ~2 ms, and Python's float repr round-trips exactly, so a cached run
gives bit-identical results. Only successful runs are cached: a failure may be
transient (memory, an injected fault) and is tried again next time.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from corrugation.study.io import SCHEMA_VERSION, atomic_path

__all__ = ["RunCache"]


class RunCache:
    """The runs finished so far, shared by every study under `root`."""

    def __init__(self, root: str | os.PathLike):
        self.root = Path(root)

    def path(self, run_id: str) -> Path:
        """Two-character fan-out keeps directories small at 10^5 entries."""
        return self.root / run_id[:2] / f"{run_id}.json"

    def get(self, run_id: str) -> dict | None:
        """The metrics of a finished run, or None if it is not (validly) cached."""
        try:
            entry = json.loads(self.path(run_id).read_text())
        except (OSError, ValueError):
            return None
        valid = (
            isinstance(entry, dict)
            and entry.get("schema_version") == SCHEMA_VERSION
            and entry.get("kind") == "run"
            and entry.get("run_id") == run_id
            and isinstance(entry.get("metrics"), dict)
        )
        return entry["metrics"] if valid else None

    def put(self, run_id: str, metrics: dict) -> None:
        """Store a run's metrics (finite numbers and bools) atomically."""
        for name, value in metrics.items():
            if isinstance(value, float) and not math.isfinite(value):
                raise ValueError(f"metric {name} = {value} of run {run_id} is not finite")
        entry = {
            "schema_version": SCHEMA_VERSION,
            "kind": "run",
            "run_id": run_id,
            "metrics": metrics,
        }
        with atomic_path(self.path(run_id)) as tmp:
            tmp.write_text(json.dumps(entry, sort_keys=True))

    def __contains__(self, run_id: str) -> bool:
        return self.get(run_id) is not None

    def run_ids(self) -> list[str]:
        """Every run_id with an entry file (valid or not), sorted."""
        return sorted(p.stem for p in self.root.glob("??/*.json"))
