"""Benchmark: SDE trajectory-steps per second on this machine.

    python benchmarks/bench_sde.py

For each model, times oddehd.stochastic.sde.simulate with every estimator on (moments,
histograms and current sampled every 10 steps, area and work increments every
step) and with the estimators off (burn-in only), after a warm-up call that
compiles the kernel.  Goal: at least 3e7 trajectory-steps per second.
"""

import time

import numba

from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.normal_form import NormalForm
from oddehd.stochastic.sde import simulate

NORMAL_FORM = NormalForm(ke=-1.0, ko=1.0, kn=1.0, kno=1.0)


def rate(noise, t_burn, t_run, n_traj=4096, dt=2e-3):
    start = time.perf_counter()
    simulate(NoisyLimitCycle(NORMAL_FORM, noise, 0.3, 0.3), n_traj=n_traj, t_burn=t_burn,
             t_run=t_run, dt=dt)
    return n_traj * round((t_burn + t_run) / dt) / (time.perf_counter() - start)


def main():
    simulate(NoisyLimitCycle(NORMAL_FORM, "multiplicative", 0.3, 0.3), n_traj=64, t_burn=0.01,
             t_run=0.01)  # compile
    print(f"numba threads: {numba.get_num_threads()}")
    print(f"{'model':>15} {'with estimators':>16} {'dynamics only':>14}  [trajectory-steps/s]")
    rates = {}
    for model in ("multiplicative", "literal", "additive"):
        full = rate(model, 1.0, 40.0)
        bare = rate(model, 40.0, 0.002)
        print(f"{model:>15} {full:>16.2e} {bare:>14.2e}")
        rates[model] = (full, bare)
    return rates


if __name__ == "__main__":
    main()
