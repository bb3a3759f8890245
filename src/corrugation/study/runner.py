"""The stages of a study after the design, re-exported from the modules that do each job.

This module is kept only so that old import paths work; new code imports from:

- `corrugation.study.models`: the models a study can run (`evaluate`, `ishigami`,
  `metric_dtypes`, `design_inputs`);
- `corrugation.study.faults`: the test-only fault hook (`FAULT_ENV`, `parse_faults`,
  `apply_faults`);
- `corrugation.study.shard_run`: running a shard (`run_shard`, `cached_run`,
  `StorageError`);
- `corrugation.study.gather`: gathering the shards (`gather`, `read_shard`,
  `footer_version`, `ShardFileError`);
- `corrugation.study.histories`: a run's time histories (`write_history`);
- `corrugation.study.results_dir`: the results-directory check (`check_results_dir`).

Nothing here knows of Snakemake; `workflow/scripts/*.py` call these with the paths and
settings of one job. Every table goes through `corrugation.study.io` (atomic, versioned).
"""

from __future__ import annotations

from corrugation.study.faults import FAULT_ENV, Fault, apply_faults, parse_faults
from corrugation.study.gather import ShardFileError, footer_version, gather, read_shard
from corrugation.study.histories import write_history
from corrugation.study.models import (
    ISHIGAMI_A,
    ISHIGAMI_B,
    design_inputs,
    evaluate,
    ishigami,
    metric_dtypes,
)
from corrugation.study.results_dir import PIPELINE_TABLES, check_results_dir
from corrugation.study.shard_run import (
    DESIGN_COLUMNS,
    STATUS_COLUMNS,
    StorageError,
    cached_run,
    run_shard,
)

__all__ = [
    "FAULT_ENV",
    "DESIGN_COLUMNS",
    "ISHIGAMI_A",
    "ISHIGAMI_B",
    "PIPELINE_TABLES",
    "STATUS_COLUMNS",
    "Fault",
    "apply_faults",
    "cached_run",
    "ShardFileError",
    "StorageError",
    "check_results_dir",
    "design_inputs",
    "footer_version",
    "evaluate",
    "gather",
    "ishigami",
    "metric_dtypes",
    "parse_faults",
    "read_shard",
    "run_shard",
    "write_history",
]
