"""The peaks of an odd-bending modulus: one finder (the extremum over ``nu_hat > 0``,
refined by a parabola) for the odd peak of a record's modulus and its resamples and
for the odd and even peaks of a model's.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import xarray as xr

__all__ = ["modulus_extremum", "modulus_peaks", "EVEN_FLOOR"]

#: The real part of a modulus below this fraction of its odd peak is rounding (an odd
#: kernel's real part is zero): its position is NaN, not the place of the largest error.
EVEN_FLOOR = 1e-9


def modulus_extremum(nu_hat: npt.ArrayLike, values: npt.ArrayLike,
                     sign: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Height and position (``nu_hat / 2 pi``) of a peak of a modulus: the extremum over
    ``nu_hat > 0`` of each row of ``values`` (the imaginary part for the odd peak, the
    real part for the even one).

    The extremum, not the maximum: a wave that travels the other way (a mirrored
    microscope, the other beat direction) turns the peak over, and its maximum would be
    a small lobe elsewhere.  The extremum is refined by the parabola through the
    extreme sample and its two neighbours (on a uniform grid), so that the position is
    not quantised to the grid's spacing (0.025 by default, the size of a typical
    interval).

    Parameters
    ----------
    nu_hat : array_like
    values : array_like, shape (n_nu_hat,) or (rows, n_nu_hat)
        NaN rows give NaN.
    sign : {1, -1}, optional
        The peak's sign: the extremum of ``sign * values`` (the same peak in every
        resample of one record); default the sign of each row's largest magnitude.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The signed heights and the positions.
    """
    positive = np.asarray(nu_hat) > 0
    k = np.asarray(nu_hat)[positive] / (2 * np.pi)
    im = np.atleast_2d(np.asarray(values, dtype=float))[:, positive]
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



def modulus_peaks(modulus: xr.Dataset) -> xr.Dataset:
    """Position and height of the odd and even peaks of a modulus (the extrema of its
    imaginary and real parts, :func:`modulus_extremum`), for nu_hat > 0.

    Where the real part vanishes to rounding (below ``EVEN_FLOOR`` of the odd peak) the
    even position is NaN; a circle whose modulus is NaN (too few phase samples) has NaN
    peaks.

    Returns
    -------
    xarray.Dataset
        ``odd_position``, ``odd_height``, ``even_position``, ``even_height`` on ``r``
        (positions as nu_hat / 2 pi).
    """
    nu_hat = modulus.nu_hat.values
    odd_h, odd_pos = modulus_extremum(nu_hat, modulus.modulus_imag.values)
    even_h, even_pos = modulus_extremum(nu_hat, modulus.modulus_real.values)
    with np.errstate(invalid="ignore"):
        even_pos = np.where(np.abs(even_h) > EVEN_FLOOR * np.abs(odd_h), even_pos, np.nan)
    attrs = {"units": "1"}
    return xr.Dataset(
        {"odd_position": ("r", odd_pos, attrs | {"long_name": "odd peak, nu_hat / 2 pi"}),
         "odd_height": ("r", odd_h, attrs | {"long_name": "odd peak height"}),
         "even_position": ("r", even_pos, attrs | {"long_name": "even peak, nu_hat / 2 pi"}),
         "even_height": ("r", even_h, attrs | {"long_name": "even peak height (signed)"})},
        coords={"r": modulus.r},
    )
