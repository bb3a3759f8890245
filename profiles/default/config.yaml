# Local settings, picked up automatically (Snakemake's default workflow profile is
# profiles/default/ beside the Snakefile). `--workflow-profile none` turns it off.
cores: all
scheduler: greedy            # the ILP scheduler slows down as the queue grows
retries: 2                   # a shard or history process that dies is tried 3 times in all;
                             # the rules that compute from tables (every localrule) have
                             # `retries: 0`: they would fail the same way again
rerun-incomplete: true       # after a kill, outputs of unfinished jobs are made again
keep-going: true             # one failing shard does not stop the others
printshellcmds: false
show-failed-logs: true       # print the log of a job that failed
latency-wait: 5
