"""Benchmark: SDE trajectory-steps per second on this machine.

    python benchmarks/bench_sde.py

For each model, times oddehd.stochastic.sde.simulate with every estimator on (moments,
histograms and current sampled every 10 steps, area and work increments every
step) and with the estimators off (burn-in only), after a warm-up call that
compiles the kernel.  Goal: at least 1.2e8 trajectory-steps per second, dynamics only
(issue 26), beside the limit: the random numbers alone, drawn as the simulations draw
them (two ziggurat normals a step, in the same lanes, chunks and threads).
"""

import statistics
import time

import numba
import numpy as np

from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.normal_form import NormalForm
from oddehd.stochastic import sde, sde_kernels
from oddehd.stochastic.sde import simulate

NORMAL_FORM = NormalForm(ke=-1.0, ko=1.0, kn=1.0, kno=1.0)


def rate(noise, t_burn, t_run, n_traj=4096, dt=2e-3):
    start = time.perf_counter()
    simulate(NoisyLimitCycle(NORMAL_FORM, noise, 0.3, 0.3), n_traj=n_traj, t_burn=t_burn,
             t_run=t_run, dt=dt)
    return n_traj * round((t_burn + t_run) / dt) / (time.perf_counter() - start)


@numba.njit(nogil=True, fastmath=True)
def _draws(chunk, n_chunks, n_traj, n_steps, out, stop):
    """The simulations' random-number work alone: each chunk's trajectories in lanes of
    sde_kernels.LANES, two normals a step, summed (so that nothing is optimised away)."""
    for first in range(chunk, n_traj, n_chunks * sde_kernels.LANES):
        n_l = min(sde_kernels.LANES, (n_traj - 1 - first) // n_chunks + 1)
        st = np.empty(n_l, dtype=np.uint64)
        acc = np.zeros(n_l)
        for lane in range(n_l):
            st[lane] = sde_kernels._seed_state(7, first + lane * n_chunks)
        for _ in range(n_steps):
            for lane in range(n_l):
                state, z1, z2 = sde_kernels._normal_pair(st[lane])
                st[lane] = state
                acc[lane] += z1 + z2
        for lane in range(n_l):
            out[chunk] += acc[lane]


def generator_rate(n_traj=4096, n_steps=20000):
    """Trajectory-steps per second of the random numbers alone (the SDE's limit;
    median of five)."""
    n_chunks = sde.N_CHUNKS
    out = np.zeros(n_chunks)
    sde._in_threads(_draws, n_chunks, n_chunks, n_traj, 10, out)  # compile
    times = []
    for _ in range(5):
        start = time.perf_counter()
        sde._in_threads(_draws, n_chunks, n_chunks, n_traj, n_steps, out)
        times.append(time.perf_counter() - start)
    return n_traj * n_steps / statistics.median(times)


def main():
    simulate(NoisyLimitCycle(NORMAL_FORM, "multiplicative", 0.3, 0.3), n_traj=64, t_burn=0.01,
             t_run=0.01)  # compile
    threads = numba.get_num_threads()
    print(f"numba threads: {threads}")
    limit = generator_rate()
    print(f"the generator alone (two normals a step, the simulations' lanes and threads, "
          f"no dynamics): {limit:.2e} steps/s")
    print(f"{'model':>15} {'with estimators':>16} {'dynamics only':>14}  [trajectory-steps/s]")
    rates = {"generator alone": (limit, limit)}
    for model in ("multiplicative", "literal", "additive"):
        full = rate(model, 1.0, 40.0)
        bare = rate(model, 40.0, 0.002)
        print(f"{model:>15} {full:>16.2e} {bare:>14.2e}")
        rates[model] = (full, bare)
    return rates


if __name__ == "__main__":
    main()
