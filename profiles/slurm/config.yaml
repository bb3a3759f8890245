# SLURM via snakemake-executor-plugin-slurm: `snakemake --profile profiles/slurm ...`.
# profiles/default/ (retries, rerun-incomplete, greedy scheduler) still applies on top.
# `make slurm-test` runs a study through this profile on a one-node cluster.
#
# ---- Your site: the only lines to edit -------------------------------------------------
# Partition and account: leave them out to use the cluster's default partition and no
# account (the plugin then tries to guess one from `sacct` and, finding none, submits
# without). Per-rule values go in set-resources below, e.g. simulate: {slurm_partition: x}.
default-resources:
  # slurm_partition: compute
  # slurm_account: my_group
  mem_mb: 2000
  runtime: 30                # minutes
  cpus_per_task: 1
# CPUs of one node: a group job never asks for more. Shards beyond that in one group run
# one after another inside the same job (its runtime request grows to match).
cores: 8
# Shards (and history runs) per sbatch. Equal to `cores`, one group fills its CPUs once.
group-components: [shards=8]
# Job status by squeue: works without accounting (slurmdbd). Sites whose slurmctld keeps
# finished jobs less than 3 x slurm-init-seconds-before-status-checks (MinJobAge; SLURM's
# default is 300 s) make the plugin fall back to sacct; with accounting, `sacct` also works.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
# ----------------------------------------------------------------------------------------

executor: slurm
jobs: 100                    # SLURM jobs queued at once
# design, gather, the analyses, figures and report are `localrule`s: they run here, on the
# node that runs snakemake, with up to this many CPUs.
local-cores: 2
groups: [simulate=shards, history=shards]
# Per rule. simulate's mem_mb comes from the rule (the study's run budget + 1 GB); its own
# runtime (a minute a run) would ask for days for a large shard, so it is set here: 60 min
# is 24,000 runs of the hardest default corner (0.15 s). A group of shards in series asks
# for the sum.
set-resources:
  simulate: {runtime: 60, cpus_per_task: 1}
  history: {runtime: 10, mem_mb: 2000, cpus_per_task: 1}
latency-wait: 60             # shared file systems show new files late
max-jobs-per-second: 5
max-status-checks-per-second: 0.5
