# Sensitivity indices and critical speeds from results.parquet (docs/pipeline.md).
# A design absent from the config has no rule output requested, so nothing runs for it.
ANALYSIS_RESULTS = f"results/{config['study']}/results.parquet"
ANALYSIS_DIR = f"results/{config['study']}/analysis"
ANALYSIS_LOGS = f"results/{config['study']}/logs"
CALIBRATION_KINDS = (
    "calibration_samples",
    "calibration_evaluations",
    "calibration_parameters",
    "calibration_targets",
    "calibration_summary",
)


def analysis_design(name):
    """The settings of design `name`, or {} when the study does not run it."""
    return config["designs"].get(name, {})


def analysis_tables():
    """The analysis tables this study makes, by kind (docs/pipeline.md)."""
    designs = config["designs"]
    tables = {}
    if "sobol" in designs:
        tables["sobol"] = f"{ANALYSIS_DIR}/sobol.parquet"
        tables["sobol_convergence"] = f"{ANALYSIS_DIR}/sobol_convergence.parquet"
    if "morris" in designs:
        tables["morris"] = f"{ANALYSIS_DIR}/morris.parquet"
    if "grid" in designs:
        tables["critical_speed"] = f"{ANALYSIS_DIR}/critical_speed.parquet"
        tables["critical_speed_fit"] = f"{ANALYSIS_DIR}/critical_speed_fit.parquet"
    if "calibration" in config:  # rule calibrate, workflow/rules/calibration.smk
        tables |= {kind: f"{ANALYSIS_DIR}/{kind}.parquet" for kind in CALIBRATION_KINDS}
    return tables


def sobol_second_order(wildcards):
    return bool(analysis_design("sobol").get("second_order", False))


def sobol_seed(wildcards):
    return analysis_design("sobol").get("seed")


def morris_levels(wildcards):
    return analysis_design("morris").get("levels")


def morris_seed(wildcards):
    return analysis_design("morris").get("seed")


def grid_factors(wildcards):
    return list(analysis_design("grid").get("factors", {}))


rule sobol:
    """First-order, total (and second-order) Sobol' indices, and their convergence in N."""
    input:
        results=ANALYSIS_RESULTS,
    output:
        sobol=f"{ANALYSIS_DIR}/sobol.parquet",
        convergence=f"{ANALYSIS_DIR}/sobol_convergence.parquet",
    log:
        f"{ANALYSIS_LOGS}/sobol.log",
    localrule: True
    params:
        parameters=config["parameters"],
        outputs=config["outputs"],
        second_order=sobol_second_order,
        seed=sobol_seed,
        allow_incomplete=config.get("allow_incomplete_sobol", False),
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
    params:
        parameters=config["parameters"],
        outputs=config["outputs"],
        levels=morris_levels,
        seed=morris_seed,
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
    params:
        factors=grid_factors,
        outputs=config["outputs"],
    script:
        "../scripts/critical_speed.py"
