"""Stokeslet shape mobility against its own limit: one Cholesky factorisation and
solve of the point-mobility matrix.

    python benchmarks/bench_stokeslets.py

80 links, 5 points per link (an 800 x 800 point mobility, 82 right-hand sides): the
median time of Filament.shape_mobility against that of cho_factor + cho_solve of the
same matrix and right-hand sides, measured alternately in one process.  Goal: <= 2x.
Also: with a head (200 surface points), and RFT for comparison.
"""

import time

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from oddehd.filament.hydrodynamics import Filament
from oddehd.filament.stokeslets import regularized_stokeslet


def median_time(fn, repeat=30):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def main():
    sigma = np.random.default_rng(0).normal(0.0, 0.05, 79)
    stokes = Filament(80, 3.0, hydrodynamics="stokeslets")
    points = np.column_stack([stokes.resistance_model.points(stokes, sigma)[0], np.zeros(400)])
    s = regularized_stokeslet(points, np.full(400, 0.01), stokes.viscosity,
                              planar=np.ones(400, dtype=bool))
    rhs = np.random.default_rng(1).normal(size=(800, 82))
    stokes.shape_mobility(sigma)  # compile the numba kernel
    mobility = median_time(lambda: stokes.shape_mobility(sigma))
    limit = median_time(lambda: cho_solve(cho_factor(s), rhs))
    head = median_time(lambda: Filament(80, 3.0, hydrodynamics="stokeslets",
                                        head_radius=0.05).shape_mobility(sigma), repeat=10)
    rft = median_time(lambda: Filament(80, 3.0).shape_mobility(sigma))
    print(f"Stokeslet shape mobility, 80 links x 5 points: {1e3 * mobility:.1f} ms; one "
          f"Cholesky factorisation + solve of its 800 x 800 mobility: {1e3 * limit:.1f} ms; "
          f"ratio {mobility / limit:.2f} (goal <= 2)")
    print(f"  with a head of 200 points: {1e3 * head:.1f} ms; RFT: {1e3 * rft:.2f} ms")


if __name__ == "__main__":
    main()
