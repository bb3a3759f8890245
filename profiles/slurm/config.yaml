# SLURM via snakemake-executor-plugin-slurm: `snakemake --profile profiles/slurm`.
# profiles/default/ (retries, rerun-incomplete, greedy scheduler) still applies on top.
# Set your account and partition here or in default-resources (slurm_account,
# slurm_partition); the simulate rule asks for its own mem_mb and runtime.
executor: slurm
jobs: 100                    # shards queued at once
cores: 1                     # rules marked localrule (design, gather) run on the head node
latency-wait: 60             # shared file systems show new files late
max-jobs-per-second: 5
max-status-checks-per-second: 0.5
default-resources:
  mem_mb: 2000
  runtime: 30                # minutes
  cpus_per_task: 1
