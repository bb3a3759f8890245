# Sensitivity indices and critical speeds from results.parquet (docs/pipeline.md).
# A design absent from the config has no rule output requested, so nothing runs for it.


include: "inputs.smk"


rule sobol:
    """First-order, total (and second-order) Sobol' indices, and their convergence in N."""
    input:
        results=sobol_results,
    output:
        sobol=f"{ANALYSIS_DIR}/sobol.parquet",
        convergence=f"{ANALYSIS_DIR}/sobol_convergence.parquet",
    log:
        f"{ANALYSIS_LOGS}/sobol.log",
    localrule: True
    conda:
        "../envs/study.yaml"
    params:
        parameters=config["parameters"],
        outputs=config["outputs"],
        second_order=sobol_second_order,
        seed=sobol_seed,
        allow_incomplete=config.get("allow_incomplete_sobol", False),
        made_from=made_from(config, "sobol"),
    script:
        "../scripts/sobol.py"


rule morris:
    """Morris elementary-effect statistics (mu, mu*, sigma) in the unit cube."""
    input:
        results=ANALYSIS_RESULTS,
    output:
        f"{ANALYSIS_DIR}/morris.parquet",
    log:
        f"{ANALYSIS_LOGS}/morris.log",
    localrule: True
    conda:
        "../envs/study.yaml"
    params:
        parameters=config["parameters"],
        outputs=config["outputs"],
        levels=morris_levels,
        seed=morris_seed,
        made_from=made_from(config, "morris"),
    script:
        "../scripts/morris.py"


rule critical_speed:
    """Critical speed per wavelength on the grid, and the constant-frequency fit."""
    input:
        results=ANALYSIS_RESULTS,
    output:
        critical=f"{ANALYSIS_DIR}/critical_speed.parquet",
        fit=f"{ANALYSIS_DIR}/critical_speed_fit.parquet",
    log:
        f"{ANALYSIS_LOGS}/critical_speed.log",
    localrule: True
    conda:
        "../envs/study.yaml"
    params:
        factors=grid_factors,
        outputs=config["outputs"],
        made_from=made_from(config, "critical_speed"),
    script:
        "../scripts/critical_speed.py"
