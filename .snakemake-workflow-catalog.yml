# Snakemake workflow catalog (https://snakemake.github.io/snakemake-workflow-catalog)
usage:
  mandatory-flags:
    desc: >-
      Install the pinned environment (python -m pip install -r environment.txt), then
      run from the repository root: snakemake --cores all.  The config is
      config/config.yaml (described in config/README.md); no flags are needed.
    flags: ""
  software-stack-deployment:
    conda: true
    apptainer: false
    apptainer+conda: false
  report: true
