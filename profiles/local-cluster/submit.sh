#!/usr/bin/env bash
# Submit a Snakemake job script as a background process and print its job id (the PID).
# The process records "success" or "failed" in .snakemake/local-cluster/<pid>.status
# before it exits, for status.sh.
set -euo pipefail
jobscript="$1"
logdir=".snakemake/local-cluster"
mkdir -p "$logdir"
nohup bash -c '
  if bash "$0" > "$1/$$.out" 2>&1; then echo success; else echo failed; fi > "$1/$$.status"
' "$jobscript" "$logdir" > /dev/null 2>&1 &
echo "$!"
