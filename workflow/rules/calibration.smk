# Calibration against reported responses (docs/pipeline.md): the sample runs are ordinary
# design rows (design "calibration"); one job ranks them and refines the best through the
# run cache. Nothing runs for a study without a `calibration:` section. Its tables
# (CALIBRATION_KINDS, in ANALYSIS_DIR) are listed by analysis_tables() in analysis.smk.
def calibration_study(wildcards):
    """What the refinement needs to run the targets as the design runs them (the same
    run_id, so the same cache entries): the model, the fixed settings, the calibration."""
    return {key: config[key] for key in ("model", "fixed", "calibration")}


rule calibrate:
    """Misfit of every sample, least_squares from the best (runs through the cache)."""
    input:
        results=ANALYSIS_RESULTS,
    output:
        **{kind: f"{ANALYSIS_DIR}/{kind}.parquet" for kind in CALIBRATION_KINDS},
    log:
        f"{ANALYSIS_LOGS}/calibrate.log",
    resources:
        mem_mb=SIMULATE_MEM_MB,
        runtime=SIMULATE_RUNTIME_MIN,
    params:
        study=calibration_study,
        cache=CACHE,
    script:
        "../scripts/calibrate.py"
