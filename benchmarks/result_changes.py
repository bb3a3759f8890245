"""The worst relative change of every metric between two runs of one study, matched by
run id: how far a change of the solver moved the results.

    python benchmarks/result_changes.py OLD/results/default NEW/results/default

Reads each directory's `results.parquet`; prints, per numeric metric, the largest
`|new - old| / |old|` over the runs (runs where both are 0 count as unchanged) and the
largest absolute change, and which boolean or integer outputs differ anywhere.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

IGNORED = ("wall_s", "cached", "shard", "made_from")


def changes(old: pd.DataFrame, new: pd.DataFrame) -> pd.DataFrame:
    merged = old.merge(new, on="run_id", suffixes=("_old", "_new"))
    rows = []
    for name in old.columns:
        if name == "run_id" or name in IGNORED or f"{name}_new" not in merged:
            continue
        a, b = merged[f"{name}_old"], merged[f"{name}_new"]
        if not pd.api.types.is_numeric_dtype(a) or pd.api.types.is_bool_dtype(a):
            rows.append((name, "—", "—", int((a != b).sum())))
            continue
        a, b = a.to_numpy(dtype=float), b.to_numpy(dtype=float)
        diff = np.abs(b - a)
        scale = np.where(np.abs(a) > 0, np.abs(a), np.inf)
        relative = np.where(diff == 0, 0.0, diff / scale)
        rows.append(
            (name, f"{np.nanmax(relative):.1e}", f"{np.nanmax(diff):.1e}", int((diff > 0).sum()))
        )
    return pd.DataFrame(
        rows, columns=["metric", "worst relative", "worst absolute", "runs changed"]
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    args = parser.parse_args()
    old = pd.read_parquet(args.old / "results.parquet")
    new = pd.read_parquet(args.new / "results.parquet")
    shared = len(set(old.run_id) & set(new.run_id))
    print(f"{len(old)} runs before, {len(new)} after, {shared} shared ids")
    print(changes(old, new).to_markdown(index=False))


if __name__ == "__main__":
    main()
