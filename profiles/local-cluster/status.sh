#!/usr/bin/env bash
# Status of a job submitted by submit.sh: running while its process lives, then the
# outcome recorded by the job script's exit code (see submit.sh).
set -uo pipefail
pid="$1"
status_file=".snakemake/local-cluster/$pid.status"
if kill -0 "$pid" 2>/dev/null; then
  echo running
elif [ -f "$status_file" ]; then
  cat "$status_file"
else
  echo failed
fi
