# SLURM through Snakemake's executor plugin (snakemake-executor-plugin-slurm, pinned in
# environment.txt).  Use:  snakemake --profile profiles/slurm
# Set your account/partition here or with --default-resources; nothing cluster-specific
# is written in the rules.  Plots and target rules are local rules (see Snakefile).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
default-resources:
  mem_mb: 2000
  runtime: 20
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
# sweep_block asks for its runtime by its block's size (workflow/rules/sweeps.smk);
# a runtime set here would override it.
set-resources:
  noise_statistics:
    cpus_per_task: 2
    mem_mb: 4000
    runtime: 30
  convergence:
    mem_mb: 4000
set-threads:
  noise_statistics: 2
