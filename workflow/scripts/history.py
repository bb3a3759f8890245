"""rule history: the time histories of one run."""

from corrugation.study.runner import write_history

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake is injected)
    entry = snakemake.params.entry  # noqa: F821
    write_history(entry, snakemake.params.fixed, snakemake.output[0],  # noqa: F821
                  made_from=snakemake.params.made_from)  # noqa: F821  # fmt: skip
    print(f"history {entry['name']}: written to {snakemake.output[0]}", file=log)  # noqa: F821
