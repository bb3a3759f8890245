# Figures and the study report (HTML and PDF) from the analysis tables and histories.
REPORT_STUDY = f"results/{config['study']}"


def report_histories():
    """The history tables the figures draw, by name."""
    names = [entry["name"] for entry in config.get("histories") or []]
    return {name: f"{REPORT_STUDY}/histories/{name}.parquet" for name in names}


def figures_inputs(wildcards):
    """results.parquet, every analysis table of the study and every history."""
    tables = {f"table_{kind}": path for kind, path in analysis_tables().items()}
    histories = {f"history_{name}": path for name, path in report_histories().items()}
    return {"results": ANALYSIS_RESULTS, **tables, **histories}


def report_inputs(wildcards):
    """results.parquet, every analysis table of the study and the figures."""
    tables = {f"table_{kind}": path for kind, path in analysis_tables().items()}
    return {"results": ANALYSIS_RESULTS, "figures": f"{REPORT_STUDY}/figures", **tables}


rule figures:
    """Every figure the study's data supports, as PNG, SVG and PDF."""
    input:
        unpack(figures_inputs),
    output:
        report(
            directory(f"{REPORT_STUDY}/figures"),
            patterns=["{figure}.png"],
            caption="../report/figures.rst",
            category="Figures",
            labels={"figure": "{figure}"},
        ),
    log:
        f"{REPORT_STUDY}/logs/figures.log",
    localrule: True
    script:
        "../scripts/figures.py"


rule report:
    """The self-contained study report (HTML and PDF) and its tables as CSV."""
    input:
        unpack(report_inputs),
    output:
        html=report(
            f"{REPORT_STUDY}/report/report.html",
            caption="../report/report.rst",
            category="Report",
        ),
        pdf=report(
            f"{REPORT_STUDY}/report/report.pdf",
            caption="../report/report.rst",
            category="Report",
        ),
        tables=report(
            directory(f"{REPORT_STUDY}/report/tables"),
            patterns=["{table}.csv"],
            caption="../report/tables.rst",
            category="Tables",
            labels={"table": "{table}"},
        ),
    log:
        f"{REPORT_STUDY}/logs/report.log",
    localrule: True
    script:
        "../scripts/report.py"
