# The corrugation study pipeline: config -> design -> shards -> results -> analysis -> report.
# docs/pipeline.md is the contract between the stages; workflow/rules/ holds them.
from snakemake.utils import min_version

min_version("9.0")


# A study named with --configfile stands alone: it is not merged into the default study.
if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/calibration.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        final_targets(),
