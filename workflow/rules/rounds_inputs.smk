# Paths and input functions of the Sobol' rounds (rounds.smk), apart from the rule file,
# which `snakemake --lint` wants free of functions.
from corrugation.study.identity import design_settings
from corrugation.study.rounds import round_spec, until_settings


def round_design_settings(wildcards):
    """The design settings of Sobol' round k (`rounds.round_spec`)."""
    return design_settings(round_spec(SPEC, int(wildcards.round)).raw)


def round_shard_made_from(wildcards):
    """The config hash of round k's shards and results."""
    return made_from(round_spec(SPEC, int(wildcards.round)).raw, "design")


def round_shards(wildcards):
    """Every shard file of round k (its count from its config alone, as the study's)."""
    k = int(wildcards.round)
    count = shard_count(round_spec(SPEC, k), f"{ROUNDS_DIR}/round-{k}/design.parquet")
    return shard_paths(f"{ROUNDS_DIR}/round-{k}", count)


def round_spectra(wildcards):
    """Every shard's spectra file of round k."""
    k = int(wildcards.round)
    count = shard_count(round_spec(SPEC, k), f"{ROUNDS_DIR}/round-{k}/design.parquet")
    return spectra_paths(f"{ROUNDS_DIR}/round-{k}", count)


def round_results(wildcards):
    """Round 0 is the study's own results; round k >= 1 has a results table of its own."""
    k = int(wildcards.round)
    return ANALYSIS_RESULTS if k == 0 else f"{ROUNDS_DIR}/round-{k}/results.parquet"


def until_settings_of_study(wildcards):
    return until_settings(config["designs"]["sobol"], config["outputs"])
