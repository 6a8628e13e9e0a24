# Snakemake's generic cluster executor with a "cluster" made of local processes: each
# job is submitted as a separate background process by submit.sh, so that the whole
# cluster path (job scripts, submission, status polling) runs without a cluster.
# Use:  snakemake --profile profiles/local-cluster
executor: cluster-generic
cluster-generic-submit-cmd: "bash profiles/local-cluster/submit.sh"
cluster-generic-status-cmd: "bash profiles/local-cluster/status.sh"
jobs: 4
latency-wait: 10
rerun-incomplete: true
max-status-checks-per-second: 10
seconds-between-status-checks: 1
