rule design:
    """One row per run of the study (docs/pipeline.md, design.parquet)."""
    output:
        f"{RESULTS}/design.parquet",
    log:
        f"{RESULTS}/logs/design.log",
    retries: 0
    localrule: True
    conda:
        "../envs/study.yaml"
    params:
        settings=design_settings(config),
    script:
        "../scripts/design.py"
