"""Solvable models of paper Sec. IV: the inverse problem solved numerically.

Sphere-spring chain (IV.A): ``N`` spheres on a periodic domain of length ``ell``,
``m zeta_ddot = -gamma zeta_dot - K zeta``.  Small-amplitude filament (IV.B):
``xi_perp h_t = -int kappa(s, s') h_ssss(s') ds'`` on a periodic domain.

Given a travelling wave ``A sin(nu s - omega t)``, :func:`inverse_elasticity`
finds the minimum-norm ``K`` (zero outside the wave's two-dimensional subspace)
that makes the sampled wave an exact solution, by least squares over time
samples; nothing here assumes the paper's closed forms, which the tests
compare against.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from scipy.linalg import expm


def periodic_grid(n: int, ell: float = 1.0) -> np.ndarray:
    """Material points ``s_alpha = alpha ell / n``, alpha = 0..n-1."""
    return ell * np.arange(n) / n


def travelling_wave_samples(s: np.ndarray, nu: float, omega: float, amplitude: float = 1.0,
                            n_times: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Samples of ``A sin(nu s - omega t)`` and its first two time derivatives.

    Returns
    -------
    zeta, zeta_dot, zeta_ddot : numpy.ndarray, shape (n, n_times)
    """
    t = 2 * np.pi * np.arange(n_times) / (omega * n_times)
    phase = nu * s[:, None] - omega * t[None, :]
    return (amplitude * np.sin(phase), -amplitude * omega * np.cos(phase),
            -amplitude * omega**2 * np.sin(phase))


def inverse_elasticity(zeta: npt.ArrayLike, rhs: npt.ArrayLike) -> np.ndarray:
    """Minimum-norm ``K`` with ``K zeta = rhs`` for every sample (``K = rhs zeta^+``).

    Parameters
    ----------
    zeta : array_like, shape (n, n_times)
        States of the prescribed motion.
    rhs : array_like, shape (n, n_times)
        What ``K zeta`` must equal, e.g. ``-(m zeta_ddot + gamma zeta_dot)``.
    """
    # Relative cutoff: the motion spans two dimensions; drop rounding-level directions.
    return np.asarray(rhs) @ np.linalg.pinv(np.asarray(zeta), rtol=1e-9)


def chain_elasticity(s: np.ndarray, nu: float, omega: float, m: float = 0.0,
                     gamma: float = 0.0) -> np.ndarray:
    """K sustaining ``sin(nu s - omega t)`` in ``m zeta_dd = -gamma zeta_d - K zeta``."""
    zeta, dot, ddot = travelling_wave_samples(s, nu, omega)
    return inverse_elasticity(zeta, -(m * ddot + gamma * dot))


def integrate_chain(k: np.ndarray, m: float, gamma: float, zeta0: np.ndarray,
                    zeta_dot0: np.ndarray, t: Sequence[float] | np.ndarray) -> np.ndarray:
    """Solve the linear chain ``m zeta_dd = -gamma zeta_d - K zeta`` exactly (matrix exponential).

    ``m = 0`` is the overdamped limit ``gamma zeta_d = -K zeta`` (``zeta_dot0`` unused).

    Returns
    -------
    numpy.ndarray, shape (len(t), n)
    """
    n = k.shape[0]
    if m == 0:
        gen = -k / gamma
        return np.array([expm(gen * ti) @ zeta0 for ti in t])
    gen = np.block([[np.zeros((n, n)), np.eye(n)], [-k / m, -gamma / m * np.eye(n)]])
    y0 = np.concatenate([zeta0, zeta_dot0])
    return np.array([(expm(gen * ti) @ y0)[:n] for ti in t])


def fourth_derivative_matrix(n: int, ell: float = 1.0) -> np.ndarray:
    """Spectral d^4/ds^4 on the periodic grid (exact for resolved Fourier modes)."""
    k = 2 * np.pi * np.fft.fftfreq(n, d=ell / n)
    eye = np.eye(n)
    return np.real(np.fft.ifft(k[:, None] ** 4 * np.fft.fft(eye, axis=0), axis=0))


def filament_kernel(s: np.ndarray, nu: float, omega: float, xi_perp: float,
                    ell: float = 1.0) -> np.ndarray:
    """Kernel ``kappa(s_a, s_b)`` of Eq. I18 sustaining ``A sin(nu s - omega t)``.

    Discretised as ``xi h_t = -sum_b kappa_ab (D4 h)_b ds``, solved like the chain.
    """
    n = s.size
    ds = ell / n
    h, h_t, _ = travelling_wave_samples(s, nu, omega)
    d4h = fourth_derivative_matrix(n, ell) @ h
    return inverse_elasticity(d4h * ds, -xi_perp * h_t)
