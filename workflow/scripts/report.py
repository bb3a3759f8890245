"""rule report: report.html, report.pdf and the report's tables as CSV."""

import logging

from corrugation.report import write_report

logging.basicConfig(
    filename=snakemake.log[0],  # noqa: F821 (snakemake is injected)
    filemode="w",
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
inputs = dict(snakemake.input.items())  # noqa: F821 (snakemake is injected)
try:
    content = write_report(
        snakemake.config,  # noqa: F821
        inputs["results"],
        {k.removeprefix("table_"): v for k, v in inputs.items() if k.startswith("table_")},
        inputs["figures"],
        snakemake.output.html,  # noqa: F821
        snakemake.output.pdf,  # noqa: F821
        snakemake.output.tables,  # noqa: F821
    )
    logging.info(
        "report: %d figures, %d tables, %d failed runs",
        len(content.figures),
        len(content.tables),
        content.n_failed,
    )
except Exception:
    logging.exception("rule report failed")
    raise
