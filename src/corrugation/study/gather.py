"""Gathering: the shard files of a study, checked, joined to its design rows."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TextIO

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from corrugation.study.design import verify_run_ids
from corrugation.study.io import (
    SCHEMA_VERSION,
    SchemaVersionError,
    read_parquet_checked,
    write_parquet_atomic,
)
from corrugation.study.models import MODEL_METRICS
from corrugation.study.shard_run import DESIGN_COLUMNS, STATUS_COLUMNS, _log

__all__ = ["ShardFileError", "footer_version", "gather", "read_shard"]


class ShardFileError(RuntimeError):
    """A shard file that cannot be read back; it has been removed so that it is rerun."""


def footer_version(path: str | os.PathLike) -> str | None:
    """The schema version in a Parquet file's footer ("none" if untagged), or None if
    the footer cannot be read (a truncated or corrupt file)."""
    try:
        meta = pq.read_schema(path).metadata or {}
    except (pa.ArrowInvalid, OSError):
        return None
    return meta.get(b"corrugation_schema_version", b"none").decode()


def read_shard(path: str | os.PathLike, model: str) -> pd.DataFrame:
    """A shard file, checked. A corrupt one is removed (`ShardFileError`) so that the
    next run of the workflow recomputes it; a foreign version is refused, not removed."""
    columns = ["run_id", *MODEL_METRICS[model], *STATUS_COLUMNS]
    version = footer_version(path)
    if version is not None and version != SCHEMA_VERSION:
        return read_parquet_checked(path, "shard", columns)  # raises, naming the versions
    try:
        if version is None:
            raise SchemaVersionError(f"{path}: unreadable Parquet footer")
        return read_parquet_checked(path, "shard", columns)
    except SchemaVersionError as error:
        Path(path).unlink(missing_ok=True)
        reason = " ".join(str(error).split())
        raise ShardFileError(
            f"{path} was corrupt ({reason}) and has been removed; run the workflow again "
            "to recompute that shard (its finished runs come from the cache)"
        ) from error


def gather(
    design_path: str | os.PathLike,
    shard_paths: list[str],
    model: str,
    output: str | os.PathLike,
    log: TextIO | None = None,
    fixed: dict | None = None,
    made_from: str | None = None,
    variants: dict[str, dict] | None = None,
) -> dict:
    """`results.parquet`: the design's rows with each run's metrics and status.

    With `fixed` (the study's, and `variants` for a study that has them), every row's
    `run_id` is checked against its inputs."""
    design = read_parquet_checked(design_path, "design", [*DESIGN_COLUMNS, "shard"])
    if fixed is not None:
        verify_run_ids(design, {"model": model, "fixed": fixed}, design_path, variants)
    runs = pd.concat([read_shard(p, model) for p in shard_paths], ignore_index=True)
    if runs["run_id"].duplicated().any():
        dup = runs.loc[runs["run_id"].duplicated(), "run_id"].iloc[0]
        raise ValueError(f"run {dup} appears in more than one shard file")
    missing = sorted(set(design["run_id"]) - set(runs["run_id"]))
    if missing:
        raise ValueError(
            f"{len(missing)} runs of the design are in no shard file, e.g. {missing[0]}"
        )
    results = design.merge(runs, on="run_id", how="left", validate="many_to_one", sort=False)
    write_parquet_atomic(results, output, "results", made_from)
    counts = {
        "rows": len(results),
        "runs": len(runs),
        "reused": int(runs["cached"].sum()),
        "failed": int((runs["status"] == "failed").sum()),
    }
    counts["computed"] = counts["runs"] - counts["reused"] - counts["failed"]
    _log(log, f"gathered {counts['rows']} rows: {counts['runs']} distinct runs, "
              f"{counts['computed']} computed, {counts['reused']} reused from the cache, "
              f"{counts['failed']} failed")  # fmt: skip
    for row in runs.loc[runs["status"] == "failed"].itertuples():
        _log(log, f"failed: {row.run_id}: {row.error}")
    return counts
