"""How the SDE engine (:mod:`oddehd.stochastic.sde`) divides its trajectories.  No
imports, so that a job's budget (:mod:`oddehd.config_checks`) reads it without
loading numba."""

__all__ = ["N_CHUNKS"]

#: Chunks of trajectories reduced separately (their means give the standard errors;
#: each holds its own histograms); fixed, so that results do not depend on the
#: number of threads.
N_CHUNKS = 64
