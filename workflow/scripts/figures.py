"""rule figures: every figure the study's tables support, into results/<study>/figures/."""

import logging

from corrugation.report.figures import make_figures

logging.basicConfig(
    filename=snakemake.log[0],  # noqa: F821 (snakemake is injected)
    filemode="w",
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
inputs = dict(snakemake.input.items())  # noqa: F821 (snakemake is injected)
try:
    written = make_figures(
        snakemake.config,  # noqa: F821
        inputs["results"],
        {k.removeprefix("table_"): v for k, v in inputs.items() if k.startswith("table_")},
        {k.removeprefix("history_"): v for k, v in inputs.items() if k.startswith("history_")},
        snakemake.output[0],  # noqa: F821
    )
    logging.info("wrote %d files:\n%s", len(written), "\n".join(map(str, written)))
except Exception:
    logging.exception("rule figures failed")
    raise
