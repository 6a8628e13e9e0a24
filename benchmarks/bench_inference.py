"""Time of a fit of the stochastic normal form (oddehd.stochastic.inference) to 10^5 samples.

    python benchmarks/bench_inference.py

Each fit runs in a fresh process, so the time includes importing JAX and SFI and
compiling SFI's kernels: once with an empty JAX compilation cache (a first run on a
new machine) and three times with the cache it left (every later run; median).
Fits: fine sampling (64 samples per period) of the multiplicative model, one noise
model with the recommended (linear) estimator and the PASTIS check, and the full
default (both noise models, both estimators).  Goal: a fit of 10^5 samples in
under 10 s on 2 cores.
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.normal_form import NormalForm
from oddehd.stochastic.sde import trajectories

N_SAMPLES = 100_000
FIT = """
import xarray as xr
from oddehd.stochastic.inference import fit_normal_form
q = xr.load_dataarray({path!r})
fit_normal_form(q, noise={noise!r}, estimator={estimator!r}).to_dataset()
"""


def run(code, cache):
    env = dict(os.environ, ODDEHD_JAX_CACHE=str(cache))
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, env=env, capture_output=True)
    return time.perf_counter() - start


def main():
    limit_cycle = NoisyLimitCycle(NormalForm(-1.0, 1.0, 1.0, 0.5), "multiplicative", 0.1, 0.2)
    q = trajectories(limit_cycle, n_samples=N_SAMPLES, sample_interval=2 * np.pi / 1.5 / 64,
                     seed=1).isel(trajectory=0)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "q.nc"
        q.to_netcdf(path)
        for label, noise, estimator in (
                ("recommended (multiplicative, linear, PASTIS)", "multiplicative", "linear"),
                ("full default (2 noise models x 2 estimators, PASTIS)",
                 ("additive", "multiplicative"), ("linear", "parametric"))):
            cache = Path(tmp) / f"cache-{len(label)}"
            code = FIT.format(path=str(path), noise=noise, estimator=estimator)
            cold = run(code, cache)
            warm = statistics.median(run(code, cache) for _ in range(3))
            print(f"{label}, {N_SAMPLES} samples: {cold:.1f} s with an empty JAX cache, "
                  f"{warm:.1f} s with it (median of 3), fresh process each (goal < 10 s)")


if __name__ == "__main__":
    main()
