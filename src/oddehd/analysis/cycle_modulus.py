"""The modulus on the limit cycle of fitted constants: the cycle's radius and angular
frequency, the modulus of ``omega O + kd D`` there (the even part vanishes on the
cycle), and the odd peak of a modulus.
"""

from __future__ import annotations

import numpy as np

from ..filament.elasticity import odd_elastic_modulus

__all__ = ["odd_peak", "limit_cycle_of", "cycle_modulus"]


def odd_peak(nu_hat, modulus_imag, sign=None):
    """Height and position (``nu_hat / 2 pi``) of the odd peak, the extremum of the
    imaginary part over ``nu_hat > 0``, for each row of ``modulus_imag``.

    The extremum, not the maximum: a wave that travels the other way (a mirrored
    microscope, the other beat direction) turns the peak over, and its maximum would be
    a small lobe elsewhere.  The extremum is refined by the parabola through the
    extreme sample and its two neighbours (on a uniform grid), so that the position is
    not quantised to the grid's spacing (0.025 by default, the size of a typical
    interval).

    Parameters
    ----------
    nu_hat : array_like
    modulus_imag : array_like, shape (n_nu_hat,) or (rows, n_nu_hat)
        NaN rows give NaN.
    sign : {1, -1}, optional
        The peak's sign: the extremum of ``sign * Im`` (the same peak in every
        resample of one record); default the sign of each row's largest ``|Im|``.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The signed heights and the positions.
    """
    positive = np.asarray(nu_hat) > 0
    k = np.asarray(nu_hat)[positive] / (2 * np.pi)
    im = np.atleast_2d(np.asarray(modulus_imag, dtype=float))[:, positive]
    rows = np.arange(im.shape[0])
    finite = np.nan_to_num(im, nan=0.0)
    if sign is None:
        signs = np.sign(finite[rows, np.argmax(np.abs(finite), axis=1)])
        signs[signs == 0] = 1.0
    else:
        signs = np.full(im.shape[0], float(sign))
    oriented = signs[:, None] * np.nan_to_num(im, nan=-np.inf)
    i = np.argmax(oriented, axis=1)
    height, position = oriented[rows, i], k[i].astype(float)
    inner = (i > 0) & (i < k.size - 1) & np.isfinite(height)
    left, mid, right = (oriented[rows[inner], i[inner] + d] for d in (-1, 0, 1))
    curvature = left - 2 * mid + right
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.where(curvature < 0, 0.5 * (left - right) / curvature, 0.0)
    step = k[1] - k[0] if k.size > 1 else 0.0
    position[inner] = k[i[inner]] + offset * step
    height[inner] = mid - 0.25 * (left - right) * offset
    missing = ~np.isfinite(height)
    height, position = signs * height, position
    height[missing], position[missing] = np.nan, np.nan
    return height, position


def limit_cycle_of(values):
    """Radius and angular frequency of the limit cycle of (ke, ko, kn, kno), or NaN."""
    ke, ko, kn, kno = values
    if not (ke < 0 < kn):
        return np.nan, np.nan
    r2 = -ke / kn
    return float(np.sqrt(r2)), float(ko + kno * r2)


def cycle_modulus(parts, omega, kd, s, nu_hat, dl):
    """Complex modulus of ``omega O + kd D`` (the even part vanishes on the limit cycle)."""
    return odd_elastic_modulus(omega * parts[1] + kd * parts[2], s, nu_hat, dl)
