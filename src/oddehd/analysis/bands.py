"""The bands of a modulus from data: from the fit's covariance (parameter draws), from a
moving-block bootstrap of the whole pipeline, and from another smoothing; each source's
95 % band and interval of the odd peak, and their envelope.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import xarray as xr

from ..data.shape_basis import basis_dataset
from ..filament.shape_basis import ShapeBasis
from ..filament.elasticity import odd_elastic_modulus
from ..stopping import check_stop
from .cycle_modulus import cycle_modulus, limit_cycle_of
from .peaks import modulus_extremum

__all__ = ["BAND_LEVEL", "MIN_BLOCKS", "N_RADIUS_GRID", "interval", "covariance_band",
           "block_resample", "bootstrap_band", "band_variables"]

#: Level of the bands and intervals.
BAND_LEVEL = 0.95
#: Fewest blocks a record must hold for a block bootstrap (resampling fewer hardly varies).
MIN_BLOCKS = 4
#: Radii of the interpolation grid of the parts for the covariance draws.
N_RADIUS_GRID = 9


def interval(samples: np.ndarray, axis: int = 0) -> np.ndarray:
    tail = 100 * (1 - BAND_LEVEL) / 2
    return np.nanpercentile(samples, [tail, 100 - tail], axis=axis)


def covariance_band(values: np.ndarray, cov: np.ndarray, parts_at: Callable[..., np.ndarray],
                    n_draws: int, kd: float, s: np.ndarray, nu_hat: np.ndarray, dl: float,
                    rng: np.random.Generator) -> tuple[np.ndarray, int, int]:
    """Moduli of ``n_draws`` parameter sets drawn from the fit's joint normal law.

    The parts are computed on a grid of radii spanning the draws' limit cycles and
    interpolated (cubic) in r, so a draw costs a matrix product, not a pass over
    the shapes.  Where the circle leaves the model (its shapes cross themselves: NaN
    parts, :data:`oddehd.filament.elasticity.MIN_PHASE_FRACTION`) the draws are NaN:
    only the run of grid radii with a modulus around the median draw's is
    interpolated.

    Returns
    -------
    (numpy.ndarray, int, int)
        The moduli (draw, nu_hat), the draws without a limit cycle (left out) and those
        whose circle leaves the model (NaN rows).
    """
    from scipy.interpolate import CubicSpline

    draws = rng.multivariate_normal(values, cov, size=int(n_draws), method="eigh")
    cycles = np.array([limit_cycle_of(d) for d in draws])
    ok = np.isfinite(cycles[:, 0])
    radius, omega = cycles[ok, 0], cycles[ok, 1]
    grid = np.linspace(radius.min(), radius.max(), N_RADIUS_GRID)
    per_part = np.stack([[odd_elastic_modulus(p, s, nu_hat, dl) for p in parts[1:]]
                         for parts in parts_at(grid)])  # (radius, part, nu_hat)
    finite = np.all(np.isfinite(per_part.reshape(grid.size, -1)), axis=1)
    kappa = np.full((radius.size,) + per_part.shape[1:], complex(np.nan, np.nan))
    centre = int(np.argmin(np.abs(grid - np.median(radius))))
    if finite[centre]:
        lo, hi = centre, centre
        while lo > 0 and finite[lo - 1]:
            lo -= 1
        while hi < grid.size - 1 and finite[hi + 1]:
            hi += 1
        inside = (radius >= grid[lo]) & (radius <= grid[hi])
        if hi > lo:
            spline = CubicSpline(grid[lo:hi + 1], per_part[lo:hi + 1], axis=0)
            kappa[inside] = spline(radius[inside])
        else:
            kappa[inside] = per_part[lo]
    moduli = omega[:, None] * kappa[:, 0] + kd * kappa[:, 1]
    return moduli, int((~ok).sum()), int(np.sum(~np.all(np.isfinite(moduli), axis=1)))


def block_resample(n_frames: int, block: int,
                   rng: np.random.Generator) -> tuple[np.ndarray, int]:
    """Frame indices of a moving-block resample (blocks of ``block`` frames starting
    anywhere, as many as fit in the record) and the number of blocks."""
    n_blocks = n_frames // block
    starts = rng.integers(0, n_frames - block + 1, size=n_blocks)
    return np.concatenate([np.arange(a, a + block) for a in starts]), n_blocks


def _carried(t: np.ndarray, m: np.ndarray) -> np.ndarray:
    """A covariance of one plane's (q1, q2) in another's, ``t`` the map between them."""
    return t @ np.asarray(m, float) @ t.T


def bootstrap_band(waveform: xr.Dataset, basis: ShapeBasis | xr.Dataset, *, block: int,
                   fit_step: Callable[[np.ndarray, float, Callable[[np.ndarray], np.ndarray]],
                                      np.ndarray],
                   parts_at: Callable[..., np.ndarray], unit: float, kd: float,
                   s: np.ndarray, nu_hat: np.ndarray, dl: float, rng: np.random.Generator,
                   n_bootstrap: int = 40, progress: Callable[[int, int], None] | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Moduli of ``n_bootstrap`` moving-block resamples of the whole pipeline from the
    relative angles on (PCA basis, orbit scaling, fit, modulus), and their constants.

    Parameters
    ----------
    waveform : xarray.Dataset
        ``sigma`` on (``time``, ``s``), time in s.
    basis : xarray.Dataset
        The record's own basis (:func:`oddehd.data.shape_basis.basis_dataset`).
    block : int
        Block length in frames.
    fit_step : callable
        ``fit_step(x, dt, to_replicate)``: (ke, ko, kn, kno) of a resample ``x``
        (time, 2) with NaN rows at the joins
        (:func:`oddehd.stochastic.inference.fit_constants`, its noise held fixed);
        ``to_replicate(m)`` carries a covariance ``m`` of ``basis``'s (q1, q2) into the
        replicate's plane.
    parts_at : callable
        ``parts_at(radii, basis)``: the elastic parts on circles of a basis.
    unit, kd : float
        The modulus's unit in pN um^2 and ``kd`` in units of the fitted ``|ko|``.
    s, nu_hat, dl : numpy.ndarray, numpy.ndarray, float
        Arclengths of the joints, wavenumbers and the link length.
    rng : numpy.random.Generator
    n_bootstrap : int
    progress : callable, optional
        ``progress(done, total)`` after each replicate.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Moduli (replicate, nu_hat), NaN rows for replicates without a limit cycle, and
        the constants (replicate, 4).
    """
    sigma = waveform.sigma
    dt = float(np.diff(sigma.time.values).mean())
    constants_b = np.full((int(n_bootstrap), 4), np.nan)
    replicates = np.full((int(n_bootstrap), nu_hat.size), complex(np.nan, np.nan))
    for b in range(int(n_bootstrap)):
        check_stop()  # a safe point (JAX can swallow a signal's exception)
        frames, n_blocks = block_resample(sigma.sizes["time"], block, rng)
        resampled = waveform.isel(time=frames)
        resampled = resampled.assign_coords(time=("time", np.arange(frames.size) * dt,
                                                  dict(sigma.time.attrs)))
        basis_b = basis_dataset(resampled, scale_to_data_orbit=True)
        x = ShapeBasis.from_dataset(basis_b).project(sigma).isel(mode=[0, 1]).values[frames]
        x = np.insert(x, np.arange(1, n_blocks) * block, np.nan, axis=0)  # the joins
        t = np.linalg.solve(basis_b.W.values, basis.W.values)[:2, :2]
        constants = fit_step(x, dt, functools.partial(_carried, t))
        constants_b[b] = constants
        r_b, omega_b = limit_cycle_of(constants)
        if np.isfinite(r_b):
            kd_b = float(kd) * abs(constants[1])
            replicates[b] = unit * cycle_modulus(parts_at([r_b], basis_b)[0], omega_b, kd_b,
                                                 s, nu_hat, dl)
        if progress is not None:
            progress(b + 1, int(n_bootstrap))
    return replicates, constants_b


def band_variables(nu_hat: np.ndarray, central: np.ndarray, bands: Mapping[str, np.ndarray],
                   height: np.ndarray, position: np.ndarray, peak_sign: float,
                   smoothing: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                   ) -> tuple[dict[str, Any], dict[str, float]]:
    """The bands' variables of a modulus from data, in pN um^2: each source's band of
    each part and its interval of the odd peak's height and position, and their
    envelope (the bands ``_low``, ``_high``).

    Parameters
    ----------
    nu_hat : numpy.ndarray
    central : numpy.ndarray (complex)
        The modulus at the fitted constants.
    bands : dict
        ``{source: moduli (sample, nu_hat)}`` (the covariance and bootstrap bands).
    height, position : numpy.ndarray
        The central odd peak (:func:`oddehd.analysis.peaks.modulus_extremum`).
    peak_sign : {1, -1}
    smoothing : (numpy.ndarray, numpy.ndarray, numpy.ndarray), optional
        The modulus with the other smoothing and its peak's height and position: the
        smoothing band, the central value plus or minus the change.

    Returns
    -------
    (dict, dict)
        The variables (Dataset entries) and the median width of each source's band of
        the imaginary part.
    """
    pn = {"units": "pN um2"}
    data: dict[str, Any] = {}
    limits: dict[str, dict[str, np.ndarray]] = {}
    peaks: dict[str, tuple[np.ndarray, ...]] = {}
    for source, samples in bands.items():
        limits[source] = {"real": interval(samples.real), "imag": interval(samples.imag)}
        h, p = modulus_extremum(nu_hat, samples.imag, peak_sign)
        ok = np.all(np.isfinite(samples.imag), axis=1)
        peaks[source] = (interval(h[ok]), interval(p[ok]))
    if smoothing is not None:  # the central value +- the change
        shifted, alt_height, alt_position = smoothing
        limits["smoothing"] = {
            part: np.stack([c - abs(a - c), c + abs(a - c)])
            for part, c, a in (("real", central.real, shifted.real),
                               ("imag", central.imag, shifted.imag))}
        peaks["smoothing"] = tuple(
            np.array([c - abs(a - c), c + abs(a - c)])
            for c, a in ((height[0], alt_height[0]), (position[0], alt_position[0])))
    widths = {src: float(np.median(np.diff(lim["imag"], axis=0))) for src, lim in limits.items()}
    for source, lim in limits.items():
        for part in ("real", "imag"):
            for end, value in zip(("low", "high"), lim[part]):
                data[f"modulus_{part}_{source}_{end}"] = ("nu_hat", value, pn | {
                    "long_name": f"{BAND_LEVEL:.0%} band of the {part} part ({source})"})
    for part in ("real", "imag"):
        lows = [lim[part][0] for lim in limits.values()]
        highs = [lim[part][1] for lim in limits.values()]
        data[f"modulus_{part}_low"] = ("nu_hat", np.min(lows, axis=0), pn | {
            "long_name": f"{BAND_LEVEL:.0%} band of the {part} part (envelope of the sources)"})
        data[f"modulus_{part}_high"] = ("nu_hat", np.max(highs, axis=0), pn | {
            "long_name": f"{BAND_LEVEL:.0%} band of the {part} part (envelope of the sources)"})
    peak_attrs = {"odd_peak_height": pn | {"long_name": "height of the odd peak (the "
                                                        "extremum of Im, signed)"},
                  "odd_peak_position": {"units": "1",
                                        "long_name": "position of the odd peak, nu_hat / 2 pi"}}
    for k, (name, value) in enumerate((("odd_peak_height", height[0]),
                                       ("odd_peak_position", position[0]))):
        data[name] = ((), float(value), peak_attrs[name])
        for end, pick in (("low", np.min), ("high", np.max)):
            data[f"{name}_{end}"] = ((), float(pick([peaks[src][k][0 if end == "low" else 1]
                                                     for src in peaks])), peak_attrs[name])
        for src in peaks:
            for e, end in enumerate(("low", "high")):
                data[f"{name}_{src}_{end}"] = ((), float(peaks[src][k][e]), peak_attrs[name])
    return data, widths
