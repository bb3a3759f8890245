"""rule sobol: sobol.parquet and sobol_convergence.parquet from results.parquet."""

import logging

from corrugation.study.sensitivity import write_sobol_tables

logging.basicConfig(
    filename=snakemake.log[0],  # noqa: F821 (snakemake is injected)
    filemode="w",
    level=logging.INFO,
    format="%(asctime)s %(levelname)s %(name)s: %(message)s",
)
try:
    write_sobol_tables(
        snakemake.input.results,  # noqa: F821 (snakemake is injected)
        snakemake.output.sobol,  # noqa: F821
        snakemake.output.convergence,  # noqa: F821
        parameters=snakemake.params.parameters,  # noqa: F821
        outputs=list(snakemake.params.outputs),  # noqa: F821
        second_order=snakemake.params.second_order,  # noqa: F821
        seed=snakemake.params.seed,  # noqa: F821
        allow_incomplete=snakemake.params.allow_incomplete,  # noqa: F821
    )
except Exception:
    logging.exception("rule sobol failed")
    raise
