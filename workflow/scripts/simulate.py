"""rule simulate: the runs of one shard, progress a line per run in the log."""

import sys

from corrugation.study.runner import StorageError, run_shard

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake is injected)
    try:
        run_shard(
            design_path=snakemake.input.design,  # noqa: F821
            shard=snakemake.params.shard,  # noqa: F821
            model=snakemake.params.model,  # noqa: F821
            fixed=snakemake.params.fixed,  # noqa: F821
            cache_dir=snakemake.params.cache,  # noqa: F821
            output=snakemake.output[0],  # noqa: F821
            log=log,
            made_from=snakemake.params.made_from,  # noqa: F821
        )
    except StorageError as error:  # a full disk: one clear line, not a traceback
        sys.exit(f"corrugation: {error}")
