# Config validation, shard arithmetic and input functions. Runs in every job on a
# cluster, so everything here is cheap; the results-directory check runs only in the
# main process.
import sys

import jsonschema
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from corrugation.study.config import (
    ConfigError,
    check_config,
    design_settings,
    format_schema_error,
)
from corrugation.study.io import SchemaVersionError
from corrugation.study.runner import check_results_dir
from corrugation.study.shards import shard_count, shard_paths
from corrugation.study.variants import variant_fixed


def validated(config):
    """The config with the schema's defaults filled in, or one line saying what is wrong."""
    try:
        validate(config, "../schemas/config.schema.yaml", set_default=True)
    except WorkflowError as error:
        cause = error.__context__
        if isinstance(cause, jsonschema.ValidationError):
            raise ConfigError(format_schema_error(cause)) from None
        raise
    check_config(config)
    return config


def checked_results(results_dir):
    """Remove unreadable tables (so they are made again); refuse foreign versions.

    Dry runs too (Snakemake does not say at parse time which this is): the plan they
    show is then the plan that runs.
    """
    try:
        damaged, stale = check_results_dir(results_dir)
    except SchemaVersionError as error:
        raise ConfigError(str(error)) from None
    for path in damaged:
        print(
            f"corrugation: removed unreadable {path}; it will be made again",
            file=sys.stderr,
        )
    for path in stale:
        print(
            f"corrugation: removed {path} too, so that it is made again",
            file=sys.stderr,
        )


try:
    config = validated(config)
except ConfigError as error:
    raise ConfigError(str(error)) from None  # one line, without the checks' traceback
STUDY = config["study"]
RESULTS = f"results/{STUDY}"
CACHE = "results/cache"
N_SHARDS = shard_count(config)
SHARDS = shard_paths(RESULTS, N_SHARDS)
HISTORIES = {entry["name"]: entry for entry in config["histories"]}
# A shard job needs its biggest run's memory plus the interpreter and the tables.
SIMULATE_MEM_MB = int(config["budget"]["max_memory_mb"]) + 1000
SIMULATE_RUNTIME_MIN = max(10, config["shard_size"])

if workflow.is_main_process:
    try:
        checked_results(RESULTS)
    except ConfigError as error:
        raise ConfigError(str(error)) from None


wildcard_constraints:
    shard=r"\d{5}",
    name="|".join(HISTORIES) or "no-histories",


def shard_number(wildcards):
    """The shard of a simulate job, as an int."""
    return int(wildcards.shard)


def history_entry(wildcards):
    """The `histories:` entry of a history job."""
    return HISTORIES[wildcards.name]


def history_paths():
    return [f"{RESULTS}/histories/{name}.parquet" for name in HISTORIES]


def final_targets():
    """The default target's inputs: the results, the histories and the report."""
    report_files = [f"{RESULTS}/report/report.html", f"{RESULTS}/report/report.pdf"]
    return [f"{RESULTS}/results.parquet", *history_paths(), *report_files]
