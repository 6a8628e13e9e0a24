# Picked up automatically by Snakemake (the default workflow profile, profiles/default).
# A run that was killed is completed by simply running again: outputs are written
# atomically, and jobs that were interrupted are rerun.
rerun-incomplete: true
printshellcmds: true
# The two JAX jobs (noise_fit, modulus_from_data) compile many of the same XLA programs:
# one at a time, the second finds them in JAX's persistent cache (on a new machine the
# pair costs ~70 CPU-s instead of ~85).
resources:
  - jax_jobs=1
