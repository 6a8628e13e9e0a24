# Picked up automatically by Snakemake (the default workflow profile, profiles/default).
# A run that was killed is completed by simply running again: outputs are written
# atomically, and jobs that were interrupted are rerun.
rerun-incomplete: true
printshellcmds: true
