# Calibration against reported responses (docs/pipeline.md): the sample runs are ordinary
# design rows (design "calibration"); one job ranks them and refines the best through the
# run cache. Nothing runs for a study without a `calibration:` section.
CALIBRATION_DIR = f"results/{config['study']}/analysis"
CALIBRATION_KINDS = (
    "calibration_samples",
    "calibration_evaluations",
    "calibration_parameters",
    "calibration_targets",
    "calibration_summary",
)


def calibration_tables():
    """The calibration's tables by kind, or {} when the study has no calibration."""
    if "calibration" not in config:
        return {}
    return {kind: f"{CALIBRATION_DIR}/{kind}.parquet" for kind in CALIBRATION_KINDS}


def calibration_study(wildcards):
    """What the refinement needs to run the targets as the design's runs: the model,
    fixed settings, base, parameters and the calibration section."""
    keys = ("model", "fixed", "parameters", "base", "designs", "calibration", "budget")
    return {key: config[key] for key in keys if key in config}


rule calibrate:
    """Misfit of every sample, least_squares from the best (runs through the cache)."""
    input:
        results=f"results/{config['study']}/results.parquet",
    output:
        **{kind: f"{CALIBRATION_DIR}/{kind}.parquet" for kind in CALIBRATION_KINDS},
    log:
        f"results/{config['study']}/logs/calibrate.log",
    resources:
        mem_mb=SIMULATE_MEM_MB,
        runtime=SIMULATE_RUNTIME_MIN,
    params:
        study=calibration_study,
        cache=CACHE,
    script:
        "../scripts/calibrate.py"
