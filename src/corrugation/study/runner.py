"""The stages of a study after the design, each a function of files: shard, gather, history.

Nothing here knows of Snakemake; `workflow/scripts/*.py` call these with the paths and
settings of one job. Every table goes through `corrugation.study.io` (atomic, versioned).

A run that raises is recorded (`status = "failed"`, its `error`) and the shard goes on.
Test-only fault hook: the environment variable `CORRUGATION_FAULT_INJECT` (see
`parse_faults`) makes chosen runs raise, sleep, or kill their shard process.
"""

from __future__ import annotations

import math
import operator
import os
import re
import resource
import signal
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from corrugation import ModelParameters, Scenario, simulate
from corrugation.study.cache import RunCache, metrics_problem
from corrugation.study.config import MODEL_INPUTS, MODEL_METRICS
from corrugation.study.design import verify_run_ids
from corrugation.study.factors import is_factor, row_parameters, split_row
from corrugation.study.io import (
    SCHEMA_VERSION,
    SchemaVersionError,
    read_footer,
    read_parquet_checked,
    write_parquet_atomic,
)
from corrugation.study.variants import VARIANT, as_discretisation

__all__ = [
    "FAULT_ENV",
    "DESIGN_COLUMNS",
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

FAULT_ENV = "CORRUGATION_FAULT_INJECT"
DESIGN_COLUMNS = ("run_id", "design", "design_index", "sweep")
STATUS_COLUMNS = ("status", "error", "cached")
ISHIGAMI_A = 7.0
ISHIGAMI_B = 0.1


class StorageError(OSError):
    """A stage could not write its files (a full disk, a quota); nothing finished is lost."""


class ShardFileError(RuntimeError):
    """A shard file that cannot be read back; it has been removed so that it is rerun."""


# ---------------------------------------------------------------- models


def ishigami(x1: float, x2: float, x3: float, a: float = ISHIGAMI_A, b: float = ISHIGAMI_B):
    """Ishigami & Homma (1990): `y = sin x1 + a sin² x2 + b x3⁴ sin x1`."""
    return math.sin(x1) + a * math.sin(x2) ** 2 + b * x3**4 * math.sin(x1)


def metric_dtypes(model: str) -> dict[str, str]:
    """Column types of a model's metrics; nullable where a failed run leaves a gap."""
    special = {"contact_loss": "boolean", "elements_per_bay": "Int64", "n_steps": "Int64"}
    return {name: special.get(name, "float64") for name in MODEL_METRICS[model]}


def evaluate(model: str, inputs: dict, fixed: dict, params: ModelParameters) -> dict:
    """The metrics of one run (plain Python numbers), or an exception."""
    start = time.perf_counter()
    if model == "ishigami":
        y = ishigami(inputs["x1"], inputs["x2"], inputs["x3"])
        return {"y": float(y), "wall_s": time.perf_counter() - start}
    result = simulate(
        Scenario(**inputs),
        discretisation=as_discretisation(fixed["discretisation"]),
        contact=fixed["contact"],
        params=params,
    )
    return dict(result.metrics)


# ---------------------------------------------------------------- fault hook


@dataclass(frozen=True)
class Fault:
    """One clause of `CORRUGATION_FAULT_INJECT`: what to do, and for which runs."""

    action: str  # raise | crash | crash_once | delay | fsize
    argument: str  # the flag file of crash_once, the seconds of delay, the bytes of fsize
    name: str | None  # None: every run
    op: str
    value: float

    def matches(self, inputs: dict) -> bool:
        if self.name is None:
            return True
        return _OPERATORS[self.op](inputs[self.name], self.value)


_OPERATORS = {"<": operator.lt, "<=": operator.le, "==": operator.eq, ">=": operator.ge,
              ">": operator.gt}  # fmt: skip
_CONDITION = re.compile(r"^(\w+)(<=|>=|==|<|>)([-+0-9.eE]+)$")
_ACTIONS = ("raise", "crash", "crash_once", "delay", "fsize")


def parse_faults(spec: str, inputs: tuple[str, ...]) -> list[Fault]:
    """Parse `action[=argument]@condition` clauses separated by `;`.

    `action`: `raise` (the run raises `RuntimeError`), `crash` (SIGKILL the shard
    process), `crash_once=<flag file>` (crash unless the flag file exists, creating it
    first: the retry then succeeds), `delay=<seconds>` (sleep before the run),
    `fsize=<bytes>` (from this run on, the shard process cannot write a file beyond
    that size, `RLIMIT_FSIZE`: a disk that fills up mid-shard).
    `condition`: `always`, or `<input><op><number>` with op in `< <= == >= >`.
    Example: `raise@x1>2.5;delay=0.05@always`.
    """
    faults = []
    for clause in filter(None, (c.strip() for c in spec.split(";"))):
        head, _, condition = clause.partition("@")
        action, _, argument = head.partition("=")
        if action not in _ACTIONS or not condition:
            raise ValueError(
                f"{FAULT_ENV} clause {clause!r}: expected action[=arg]@condition with "
                f"action in {', '.join(_ACTIONS)}"
            )
        if condition == "always":
            faults.append(Fault(action, argument, None, "", 0.0))
            continue
        match = _CONDITION.match(condition)
        if match is None or match.group(1) not in inputs:
            raise ValueError(
                f"{FAULT_ENV} condition {condition!r}: expected 'always' or "
                f"<input><op><number> with input in {', '.join(inputs)}"
            )
        faults.append(
            Fault(action, argument, match.group(1), match.group(2), float(match.group(3)))
        )
    return faults


def apply_faults(faults: list[Fault], inputs: dict) -> None:
    """Do what the faults matching `inputs` say (raising, sleeping or dying)."""
    for fault in faults:
        if not fault.matches(inputs):
            continue
        if fault.action == "delay":
            time.sleep(float(fault.argument))
        elif fault.action == "fsize":
            limit = int(fault.argument)
            resource.setrlimit(
                resource.RLIMIT_FSIZE, (limit, resource.getrlimit(resource.RLIMIT_FSIZE)[1])
            )
        elif fault.action == "raise":
            raise RuntimeError(f"injected fault ({FAULT_ENV}) at {inputs}")
        elif fault.action == "crash":
            os.kill(os.getpid(), signal.SIGKILL)
        elif fault.action == "crash_once" and not Path(fault.argument).exists():
            Path(fault.argument).touch()
            os.kill(os.getpid(), signal.SIGKILL)


# ---------------------------------------------------------------- stages


def _log(log: TextIO | None, line: str) -> None:
    if log is not None:
        print(line, file=log, flush=True)


def _describe(inputs: dict) -> str:
    return " ".join(
        f"{k}={v}" if isinstance(v, str) else f"{k}={v:.6g}" for k, v in inputs.items()
    )


def design_inputs(design: pd.DataFrame, model: str) -> list[str]:
    """The input columns of a design: the model's, then its model-parameter factors."""
    return [*MODEL_INPUTS[model], *(c for c in design.columns if is_factor(c))]


def _shard_rows(design: pd.DataFrame, shard: int, model: str) -> pd.DataFrame:
    variant = [VARIANT] if VARIANT in design else []
    columns = ["run_id", *variant, *design_inputs(design, model)]
    rows = design.loc[design["shard"] == shard, columns]
    return rows.drop_duplicates("run_id")


def _shard_frame(records: list[dict], model: str) -> pd.DataFrame:
    columns = ["run_id", *MODEL_METRICS[model], *STATUS_COLUMNS]
    frame = pd.DataFrame.from_records(records, columns=columns)
    types = {"run_id": "str", **metric_dtypes(model)}
    types |= {"status": "str", "error": "str", "cached": "bool"}
    return frame.astype(types)


def run_shard(
    design_path: str | os.PathLike,
    shard: int,
    model: str,
    fixed: dict,
    cache_dir: str | os.PathLike,
    output: str | os.PathLike,
    log: TextIO | None = None,
    variants: dict[str, dict] | None = None,
    made_from: str | None = None,
) -> dict:
    """Run the distinct runs of one shard, reusing and filling the run cache.

    `variants` ({name: fixed settings}, `study.variants.variant_fixed`) replaces `fixed`
    for the rows of a design with a `variant` column.

    Writes `runs/shard-NNNNN.parquet` (kind "shard"): `run_id`, the metrics, `status`,
    `error`, `cached`. Returns counts: runs, computed, reused, failed. A file that cannot
    be written (a full disk) raises `StorageError`; the runs finished before it are in
    the cache, and a rerun reuses them.
    """
    design = read_parquet_checked(design_path, "design", [*DESIGN_COLUMNS, "shard"])
    verify_run_ids(design, {"model": model, "fixed": fixed}, design_path, variants)
    rows = _shard_rows(design, shard, model)
    if rows.empty:
        raise ValueError(f"shard {shard} has no runs in {design_path}")
    faults = parse_faults(os.environ.get(FAULT_ENV, ""), MODEL_INPUTS[model])
    counts = {"runs": len(rows), "computed": 0, "reused": 0, "failed": 0}
    try:
        cache = RunCache(cache_dir, metric_dtypes(model))
        settings = (fixed, variants or {})
        records = _run_rows(rows, model, settings, cache, faults, counts, log)
        write_parquet_atomic(_shard_frame(records, model), output, "shard", made_from)
    except OSError as error:
        raise StorageError(
            f"shard {shard}: cannot write ({error}); the {counts['computed']} runs it "
            f"finished are in the cache {cache_dir} and a rerun reuses them"
        ) from error
    _log(log, f"shard {shard}: {counts['runs']} runs, {counts['computed']} computed, "
              f"{counts['reused']} reused from the cache, {counts['failed']} failed")  # fmt: skip
    return counts


def _run_rows(rows, model, settings, cache, faults, counts, log) -> list[dict]:
    study_fixed, variants = settings
    names = list(rows.columns[1:])
    records = []
    params_of: dict[tuple, ModelParameters] = {}
    for i, (run_id, *values) in enumerate(rows.itertuples(index=False, name=None), start=1):
        pairs = zip(names, values, strict=True)
        row = {n: v if isinstance(v, str) else float(v) for n, v in pairs}
        variant = row.pop(VARIANT, None)
        fixed = study_fixed if variant is None else variants[variant]
        inputs, overrides = split_row(row)
        key = (variant, *sorted((n, v) for n, v in row.items() if is_factor(n)))
        if key not in params_of:
            params_of[key] = row_parameters(fixed.get("params"), overrides)
        params = params_of[key]
        record, outcome = _one_run(run_id, inputs, model, fixed, params, cache, faults, log)
        counts[outcome] += 1
        records.append(record)
        status = record["error"] if outcome == "failed" else f"{record['wall_s']:.3f} s"
        where = "" if variant is None else f"{variant} "
        _log(log, f"[{i}/{len(rows)}] {run_id} {where}{_describe(row)} {outcome}: {status}")
    return records


def _one_run(run_id, inputs, model, fixed, params, cache, faults, log=None) -> tuple[dict, str]:
    cached, bad = cache.lookup(run_id)
    if cached is not None:
        return {"run_id": run_id, **cached, "status": "ok", "error": "", "cached": True}, "reused"
    if bad is not None:
        _log(log, f"cache entry {cache.path(run_id)} is bad ({bad}): recomputing it")
    try:
        apply_faults(faults, inputs)
        metrics = evaluate(model, inputs, fixed, params)
        problem = metrics_problem(metrics, cache.schema)
        if problem is not None:
            raise ValueError(f"metric {problem}")
    except Exception as error:  # any failure of one run is data, not the end of the shard
        message = f"{type(error).__name__}: {error}".replace("\n", " ")
        return {"run_id": run_id, "status": "failed", "error": message, "cached": False}, "failed"
    cache.put(run_id, metrics)
    return {"run_id": run_id, **metrics, "status": "ok", "error": "", "cached": False}, "computed"


def cached_run(run_id, inputs, model, fixed, params, cache) -> tuple[dict, str]:
    """One run as a shard runs it, through `cache` (a `RunCache`): the shard-table
    record and what happened (`computed`, `reused` or `failed`)."""
    return _one_run(run_id, inputs, model, fixed, params, cache, [])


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


def write_history(
    entry: dict, fixed: dict, output: str | os.PathLike, made_from: str | None = None
) -> None:
    """`histories/<name>.parquet`: the time histories of one run of the study's model."""
    inputs = {name: float(entry[name]) for name in MODEL_INPUTS["vehicle_track"]}
    result = simulate(
        Scenario(**inputs),
        discretisation=as_discretisation(fixed["discretisation"]),
        contact=fixed["contact"],
        params=ModelParameters.from_dict(fixed.get("params")),
        history=True,
    )
    write_parquet_atomic(result.history, output, "history", made_from)


# The tables the pipeline writes under results/<study>/ (relative, POSIX): only these are
# ever read, refused or removed by `check_results_dir`; anything else there is the user's.
PIPELINE_TABLES = re.compile(
    r"(design|results)\.parquet|runs/shard-\d{5,}\.parquet|(histories|analysis)/[^/]+\.parquet"
)


def check_results_dir(
    results_dir: str | os.PathLike,
    remove: bool = True,
    expected: dict[str, tuple[str, str | None]] | None = None,
) -> tuple[list[str], list[str]]:
    """Check the footer of each table the pipeline writes under `results_dir`.

    `expected` maps each table path the workflow would make to `(kind, made_from)`;
    without it, every file whose path is one the pipeline writes (`PIPELINE_TABLES`) is
    checked for damage only. Files elsewhere are never opened, refused or removed.

    Returns `(damaged, stale)`: the unreadable tables, and the tables made from another
    config (`made_from` not the expected hash, or none: written before tables carried
    it), plus `results.parquet` when a damaged or stale table upstream of it is not a
    history. With `remove`, both are deleted, so that they are made again (their runs
    come from the cache): Snakemake does not remake a missing intermediate file while
    the final one is present, so the gathered table goes too. Without `remove` (a dry
    run) nothing is touched. Raises `SchemaVersionError`, touching nothing, for a table
    at a pipeline path written by another schema version, of another kind, or not by
    this pipeline at all.
    """
    root = Path(results_dir)
    if expected is None:
        paths = {
            str(p): (None, None)
            for p in sorted(root.rglob("*.parquet"))
            if PIPELINE_TABLES.fullmatch(p.relative_to(root).as_posix())
        }
    else:
        paths = {str(p): spec for p, spec in expected.items() if Path(p).is_file()}
    damaged, stale = [], []
    for path, (kind, want) in paths.items():
        footer = read_footer(path)
        if footer is None:
            damaged.append(path)
            continue
        found = footer.get("schema_version")
        if found is None:
            raise SchemaVersionError(
                f"{path} is a Parquet file this pipeline did not write (no "
                "corrugation_schema_version tag), at a path it writes; move it elsewhere "
                "(it was left alone)"
            )
        if found != SCHEMA_VERSION:
            raise SchemaVersionError(
                f"{path} was written with schema version {found} and this version writes "
                f"{SCHEMA_VERSION}; results of the two cannot be mixed: move or delete "
                f"{results_dir} (or use another study name)"
            )
        if kind is not None and footer.get("kind") != kind:
            raise SchemaVersionError(
                f"{path} holds a {footer.get('kind')!r} table where the pipeline writes a "
                f"{kind!r} one; move it elsewhere (it was left alone)"
            )
        if want is not None and footer.get("made_from") != want:
            stale.append(path)
    gathered = str(root / "results.parquet")
    upstream = [p for p in damaged + stale if Path(p).parent.name not in ("histories",)
                and Path(p).parent.name != "analysis" and p != gathered]  # fmt: skip
    if upstream and Path(gathered).is_file() and gathered not in damaged + stale:
        stale.append(gathered)
    if remove:
        for path in damaged + stale:
            Path(path).unlink(missing_ok=True)
    return damaged, stale
