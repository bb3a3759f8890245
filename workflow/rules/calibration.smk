# Calibration against reported responses (docs/pipeline.md): the sample runs are ordinary
# design rows (design "calibration"); one job ranks them and refines the best through the
# run cache. Nothing runs for a study without a `calibration:` section. Its tables
# (CALIBRATION_KINDS, in ANALYSIS_DIR) are listed by analysis_tables() in inputs.smk,
# its script rebuilds the study (`load_study`) for the refinement.
rule calibrate:
    """Misfit of every sample, least_squares from the best (runs through the cache)."""
    input:
        results=ANALYSIS_RESULTS,
    output:
        **{kind: f"{ANALYSIS_DIR}/{kind}.parquet" for kind in CALIBRATION_KINDS},
    log:
        f"{ANALYSIS_LOGS}/calibrate.log",
    conda:
        "../envs/study.yaml"
    resources:
        mem_mb=SIMULATE_MEM_MB,
        runtime=SIMULATE_RUNTIME_MIN,
    params:
        cache=CACHE,
        made_from=made_from(config, "calibration_samples"),
    script:
        "../scripts/calibrate.py"


rule calibration_verdict:
    """The calibration's verdict in numbers: misfits, plausibility, the worst target."""
    input:
        **{kind: f"{ANALYSIS_DIR}/{kind}.parquet" for kind in CALIBRATION_KINDS},
    output:
        f"{ANALYSIS_DIR}/calibration_verdict.parquet",
    log:
        f"{ANALYSIS_LOGS}/calibration_verdict.log",
    retries: 0
    localrule: True
    conda:
        "../envs/study.yaml"
    params:
        n_targets=calibration_target_count,
        tolerance_pct=calibration_tolerance_pct,
        made_from=made_from(config, "calibration_verdict"),
    script:
        "../scripts/calibration_verdict.py"
