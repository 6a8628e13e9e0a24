"""The tracking error of a record of centrelines, mode by mode: its spectrum over the
spatial modes (the orthonormal DCT of each coordinate along the points), estimated
as the temporally white part of each mode's coefficients, and its model
``a + b / (4 sin^2(pi k / 2n))`` (white points plus white steps between them: a random
walk along the flagellum), fitted on the modes shorter than any flagellar shape
(:data:`NOISE_SCALE_UM`) and carried to the longer ones.  Used by
:mod:`oddehd.data.denoise`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.fft import dct
from scipy.optimize import nnls
from scipy.stats import chi2

__all__ = ["NOISE_SCALE_UM", "MIN_NOISE_MODES", "dct_matrix", "noise_spectrum",
           "tracking_noise_model", "error_spectrum"]


#: Half-wavelength (um) below which a mode along the flagellum holds no shape of the
#: beat (a bending mode that short relaxes in well under a millisecond), only error:
#: the modes on which the error model is fitted.
NOISE_SCALE_UM = 2.5
#: Fewest such modes for the two-part error model; with fewer, white error from the
#: fourth differences of the points.
MIN_NOISE_MODES = 6


def dct_matrix(n: int) -> np.ndarray:
    """Orthonormal DCT-II as a matrix (``C @ x = scipy.fft.dct(x, norm="ortho")``)."""
    return dct(np.eye(n), type=2, norm="ortho", axis=0)


def noise_spectrum(values: npt.ArrayLike) -> np.ndarray:
    """The temporally white part of each spatial mode, per coordinate.

    Parameters
    ----------
    values : array_like, shape (n_time, n_points, n_coordinates)
        The record's points.

    Returns
    -------
    numpy.ndarray, shape (n_points,)
        For each mode ``k`` of the orthonormal DCT along the points, the median over
        temporal frequencies (0 and Nyquist left out) of the periodogram of its
        coefficients summed over the coordinates (unchanged by a rotation of the
        axes), over the median of that sum for white noise of unit variance per
        coordinate (a chi-square of ``2 n_coordinates`` degrees of freedom, halved):
        the variance per coordinate of the part of the mode that is independent
        between frames.
    """
    values = np.asarray(values, dtype=float)
    a = dct(values, type=2, norm="ortho", axis=1)
    a = a - a.mean(axis=0)
    n_time, dim = a.shape[0], a.shape[2]
    power = np.sum(np.abs(np.fft.rfft(a, axis=0)) ** 2, axis=2) / n_time
    inner = power[1:(n_time - 1) // 2 + 1]
    return np.median(inner, axis=0) / (0.5 * chi2.median(2 * dim))


def _step_gain(n: int, k_min: int = 1) -> np.ndarray:
    """Spectrum of a random walk of unit steps on the DCT modes, ``1 / (4 sin^2(pi k / 2n))``,
    held at its value at ``k_min`` on the longer modes (the steps' correlation is known
    down to the shortest modes only; a finite variance beyond)."""
    k = np.maximum(np.arange(n, dtype=float), max(k_min, 1))
    return 1.0 / (4.0 * np.sin(np.pi * k / (2 * n)) ** 2)


def tracking_noise_model(values: npt.ArrayLike, spacing_um: float) -> dict[str, Any]:
    """The tracking error's two-part spectrum, per coordinate (the same on each: a model
    that a rotation of the axes leaves as it is).

    Parameters
    ----------
    values : array_like, shape (n_time, n_points, n_coordinates)
        The record's points, in um.
    spacing_um : float
        Mean point spacing (um), to find the modes shorter than :data:`NOISE_SCALE_UM`.

    Returns
    -------
    dict
        ``white`` (``a``, um^2: independent points) and ``step`` (``b``, um^2: independent
        steps between neighbours), ``spectrum`` (the model on every mode,
        :func:`error_spectrum`), ``n_modes`` (modes the fit used; 0 for the
        fourth-difference fallback) and ``first_mode`` (the longest of them).
    """
    values = np.asarray(values, dtype=float)
    n = values.shape[1]
    k = np.arange(n)
    # Mode k has half-wavelength (n - 1) spacing / k.
    modes = k[(k > 0) & ((n - 1) * spacing_um / np.maximum(k, 1) <= NOISE_SCALE_UM)]
    first = int(modes.min()) if modes.size else 1
    gain = _step_gain(n, first)
    if modes.size >= MIN_NOISE_MODES:
        measured = noise_spectrum(values)[modes]
        scale = np.where(measured > 0, measured, np.inf)  # relative errors
        design = np.stack([np.ones(modes.size), gain[modes]], axis=1) / scale[:, None]
        (white, step), _ = nnls(design, measured / scale)
        used = int(modes.size)
    else:
        d4 = np.diff(values, n=4, axis=1)
        white, step, used = float(np.mean(d4**2)) / 70.0, 0.0, 0  # per coordinate
    return {"white": float(white), "step": float(step), "spectrum": white + step * gain,
            "n_modes": used, "first_mode": first}


def error_spectrum(white: float, step: float, n: int, first_mode: int) -> np.ndarray:
    """The two-part error model's variance on each of the ``n`` DCT modes: ``white`` plus
    ``step`` times the random walk's spectrum, held at mode ``first_mode`` (the longest
    mode the fit saw) on the longer ones."""
    return white + step * _step_gain(n, first_mode)
