"""Benchmark: shape mobility against one numpy.linalg.inv of the same size.

    python benchmarks/bench_mobility.py

Prints, for n_links = 80 and 320, the best-of-repeats time of
Filament.shape_mobility (free and clamped), of the resistance assembly, and of
one numpy.linalg.inv of an (n_links - 1)-square matrix (the size of Q).  Goal:
shape_mobility at most 2x that inversion.
"""

import timeit

import numpy as np

from oddehd.filament.hydrodynamics import Filament
from oddehd.filament.kinematics import joint_positions


def best(fn, number=50, repeat=7):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def main():
    rng = np.random.default_rng(0)
    print(f"{'n_links':>7} {'inv [ms]':>9} {'Q free [ms]':>11} {'ratio':>6} "
          f"{'Q clamped [ms]':>14} {'ratio':>6} {'M only [ms]':>11}")
    for n in (80, 320):
        f = Filament(n, 3.0)
        sigma = 0.2 * np.sin(3 * np.pi * joint_positions(n))
        a = rng.normal(size=(n - 1, n - 1)) + n * np.eye(n - 1)
        t_inv = best(lambda a=a: np.linalg.inv(a))
        t_free = best(lambda f=f, sigma=sigma: f.shape_mobility(sigma))
        t_clamped = best(lambda f=f, sigma=sigma: f.shape_mobility(sigma, clamped=True))
        t_m = best(lambda f=f, sigma=sigma: f.resistance(sigma))
        print(f"{n:>7} {1e3 * t_inv:>9.3f} {1e3 * t_free:>11.3f} {t_free / t_inv:>6.2f} "
              f"{1e3 * t_clamped:>14.3f} {t_clamped / t_inv:>6.2f} {1e3 * t_m:>11.3f}")


if __name__ == "__main__":
    main()
