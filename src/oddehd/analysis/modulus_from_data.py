"""The odd-bending modulus of a flagellum from its record alone (Fig. 15): the normal
form's constants fitted to the record's (q1, q2), the inverse problem in physical
units, and 95 % bands from the fit's covariance and from a block bootstrap.

No I/O: the record arrives as relative angles (and, for the tracking-noise
correction, the covariance of that noise in (q1, q2)); see
:func:`oddehd.analysis.records.modulus_from_data_file` for a file and docs/odd_modulus_from_data.md
for the method.
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

from ..data.shape_basis import basis_dataset, project
from ..filament.elasticity import elastic_parts_on_circles, odd_elastic_modulus
from ..filament.hydrodynamics import Filament
from ..filament.units import drag_coefficients, modulus_unit_pn_um2
from ..stochastic.inference import ELASTIC, NOISE_PARAMETERS, fit_constants, fit_normal_form
from ..errors import InferenceWarning
from ..stopping import check_stop

__all__ = ["modulus_from_data", "true_modulus", "odd_peak", "BAND_LEVEL", "N_DRAWS"]

#: Level of the bands and intervals.
BAND_LEVEL = 0.95
#: Parameter sets drawn from the fit's covariance (the covariance band), by default.
N_DRAWS = 400
#: Fewest blocks a record must hold for a block bootstrap (resampling fewer hardly varies).
MIN_BLOCKS = 4
#: Radii of the interpolation grid of the parts for the covariance draws.
N_RADIUS_GRID = 9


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


def _limit_cycle(values):
    """Radius and angular frequency of the limit cycle of (ke, ko, kn, kno), or NaN."""
    ke, ko, kn, kno = values
    if not (ke < 0 < kn):
        return np.nan, np.nan
    r2 = -ke / kn
    return float(np.sqrt(r2)), float(ko + kno * r2)


def _modulus(parts, omega, kd, s, nu_hat, dl):
    """Complex modulus of ``omega O + kd D`` (the even part vanishes on the limit cycle)."""
    return odd_elastic_modulus(omega * parts[1] + kd * parts[2], s, nu_hat, dl)


def _interval(samples, axis=0):
    tail = 100 * (1 - BAND_LEVEL) / 2
    return np.nanpercentile(samples, [tail, 100 - tail], axis=axis)


def _covariance_draws(values, cov, parts_at, n_draws, kd, s, nu_hat, dl, rng):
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
    cycles = np.array([_limit_cycle(d) for d in draws])
    ok = np.isfinite(cycles[:, 0])
    radius, omega = cycles[ok, 0], cycles[ok, 1]
    grid = np.linspace(radius.min(), radius.max(), N_RADIUS_GRID)
    per_part = np.stack([[odd_elastic_modulus(p, s, nu_hat, dl) for p in parts[1:]]
                         for parts in parts_at(grid)])  # (radius, part, nu_hat)
    finite = np.all(np.isfinite(per_part.reshape(grid.size, -1)), axis=1)
    kappa = np.full((radius.size,) + per_part.shape[1:], np.nan + 0j)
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


def _block_resample(n_frames, block, rng):
    """Frame indices of a moving-block resample (blocks of ``block`` frames starting
    anywhere, as many as fit in the record) and the number of blocks."""
    n_blocks = n_frames // block
    starts = rng.integers(0, n_frames - block + 1, size=n_blocks)
    return np.concatenate([np.arange(a, a + block) for a in starts]), n_blocks


def modulus_from_data(sigma, *, viscosity_pa_s, flagellum_length_um, flagellum_radius_um,
                      noise="multiplicative", estimator="parametric", kd=0.1,
                      measurement_noise=None, n_phase=64, nu_hat=None, n_draws=N_DRAWS,
                      n_bootstrap=40, block_beats=2.0, seed=0, clamped=False,
                      alternative=None, progress=None):
    """The odd-bending modulus of a flagellum in pN um^2, from its record alone.

    Parameters
    ----------
    sigma : xarray.DataArray
        Relative angles on (``time``, ``s``), time in s
        (:func:`oddehd.data.centreline.data_waveform`).
    viscosity_pa_s : float
        Viscosity of the medium (an input, not a fit: the modulus is linear in it).
    flagellum_length_um, flagellum_radius_um : float
        For the drag coefficients (:func:`oddehd.filament.units.drag_coefficients`).
    noise : {"additive", "multiplicative"}
    estimator : {"linear", "parametric"}
    kd : float
        Damping of the modes outside the (q1, q2) plane in units of the fitted
        ``|ko|`` (the paper's time unit): ``kd_per_s = kd |ko|``.
    measurement_noise : array_like, shape (2, 2), optional
        Covariance of the tracking noise in (q1, q2) of ``sigma``'s own basis
        (:func:`oddehd.data.tracking.measurement_noise`).
    n_phase : int
        Phase samples on the limit cycle.
    nu_hat : array_like, optional
        Wavenumbers (radians per flagellum length); default 321 on
        ``[-8 pi, 8 pi]``.
    n_draws : int
        Parameter sets drawn from the fit's covariance.
    n_bootstrap : int
        Block-bootstrap replicates of the whole pipeline from ``sigma`` on (PCA
        basis, orbit scaling, fit, modulus); 0 for none.
    block_beats : float
        Block length in beats.
    seed : int
    clamped : bool
    alternative : xarray.DataArray, optional
        The same record's relative angles through another smoothing (an analysis
        choice, whose effect is a systematic error that neither the fit nor the
        bootstrap sees): the modulus with the fitted constants on its basis gives a
        third band, the central value plus or minus the change.
    progress : callable, optional
        ``progress(done, total)`` after each bootstrap replicate.

    Returns
    -------
    xarray.Dataset
        ``modulus_real``, ``modulus_imag`` on ``nu_hat`` in pN um^2 with their 95 %
        bands ``_low``, ``_high`` (the envelope of the covariance, bootstrap and
        smoothing bands, each also kept: ``_covariance_low`` ...), ``odd_peak_height`` and
        ``odd_peak_position`` (``nu_hat / 2 pi``) with intervals, the paper's
        assumed constants in the same units (``modulus_*_paper``) and every input
        as attributes.
    """
    nu_hat = (2 * np.pi * np.linspace(-4, 4, 321) if nu_hat is None
              else np.asarray(nu_hat, dtype=float))
    xi_perp, xi_par = drag_coefficients(viscosity_pa_s, flagellum_length_um,
                                        flagellum_radius_um)
    unit = modulus_unit_pn_um2(xi_perp, flagellum_length_um)
    waveform = sigma.to_dataset(name="sigma")
    basis = basis_dataset(waveform, scale_to_data_orbit=True)
    q = basis.q.isel(mode=[0, 1])
    fit = fit_normal_form(q, noise, estimator, select_model=False,
                          measurement_noise=measurement_noise)
    values = np.array([float(fit[k].isel(noise=0, estimator=0)) for k in ELASTIC])
    cov = fit.elastic_cov.isel(noise=0, estimator=0).values
    strengths = [float(fit[name].isel(estimator=0)) for name in NOISE_PARAMETERS[noise]]
    radius, omega = _limit_cycle(values)
    if not np.isfinite(radius):
        raise ValueError(f"the fitted constants (ke {values[0] + 0.0:.4g}, kn "
                         f"{values[2] + 0.0:.4g} s-1) "
                         "have no limit cycle (need ke < 0 < kn): no modulus on it")
    kd_per_s = float(kd) * abs(values[1])
    n_links = sigma.sizes["s"] + 1
    filament = Filament(n_links, 1.0, xi_par / xi_perp)
    s, dl = basis.s.values, filament.link_length

    def parts_at(radii, on=basis):
        return elastic_parts_on_circles(filament, on, list(radii), n_phase, clamped)[0]

    central_parts, excluded = elastic_parts_on_circles(filament, basis, [radius], n_phase,
                                                       clamped)
    central = unit * _modulus(central_parts[0], omega, kd_per_s, s, nu_hat, dl)
    rng = np.random.default_rng(seed)
    draws, n_no_cycle, n_outside = _covariance_draws(values, cov, parts_at, n_draws, kd_per_s,
                                                     s, nu_hat, dl, rng)
    draws = unit * draws
    bands = {"covariance": draws}

    block = max(2, int(round(block_beats * fit.attrs["samples_per_period"])))
    if n_bootstrap and sigma.sizes["time"] // block < MIN_BLOCKS:
        warnings.warn(f"the record ({sigma.sizes['time']} frames) holds fewer than {MIN_BLOCKS} "
                      f"blocks of {block_beats:g} beats ({block} frames): no block bootstrap, "
                      "its band is left out", InferenceWarning, stacklevel=2)
        n_bootstrap = 0
    boot_constants = np.full((int(n_bootstrap), 4), np.nan)
    if n_bootstrap:
        dt = float(np.diff(sigma.time.values).mean())
        replicates = np.full((int(n_bootstrap), nu_hat.size), np.nan + 0j)
        for b in range(int(n_bootstrap)):
            check_stop()  # a safe point (JAX can swallow a signal's exception)
            frames, n_blocks = _block_resample(sigma.sizes["time"], block, rng)
            resampled = waveform.isel(time=frames)
            resampled = resampled.assign_coords(time=("time", np.arange(frames.size) * dt,
                                                      dict(sigma.time.attrs)))
            basis_b = basis_dataset(resampled, scale_to_data_orbit=True)
            x = project(waveform.sigma, basis_b).isel(mode=[0, 1]).values[frames]
            x = np.insert(x, np.arange(1, n_blocks) * block, np.nan, axis=0)  # the joins
            lam = None
            if measurement_noise is not None:  # the same noise in the replicate's plane
                t = np.linalg.solve(basis_b.W.values, basis.W.values)[:2, :2]
                lam = t @ np.asarray(measurement_noise, float) @ t.T
            constants = fit_constants(x, dt, noise, estimator, strengths, lam)
            boot_constants[b] = constants
            r_b, omega_b = _limit_cycle(constants)
            if np.isfinite(r_b):
                kd_b = float(kd) * abs(constants[1])
                replicates[b] = unit * _modulus(parts_at([r_b], basis_b)[0], omega_b, kd_b,
                                                s, nu_hat, dl)
            if progress is not None:
                progress(b + 1, int(n_bootstrap))
        bands["bootstrap"] = replicates

    height, position = odd_peak(nu_hat, central.imag)
    peak_sign = int(np.sign(height[0])) or 1
    if alternative is not None:
        basis_alt = basis_dataset(alternative.to_dataset(name="sigma"), scale_to_data_orbit=True)
        shifted = unit * _modulus(parts_at([radius], basis_alt)[0], omega, kd_per_s, s, nu_hat,
                                  dl)
        alt_height, alt_position = odd_peak(nu_hat, shifted.imag, peak_sign)

    # The paper's assumption (Fig. 8) in the same units: the limit cycle is the data's
    # mean orbit (r = 1) and ke = -ko = -kn, kno = 0, with ko the data's beat frequency.
    omega_data = 2 * np.pi * abs(float(basis.attrs["phase_frequency"]))
    paper = unit * _modulus(parts_at([1.0])[0], omega_data, float(kd) * omega_data, s, nu_hat,
                            dl)

    pn = {"units": "pN um2"}
    data = {
        "modulus_real": ("nu_hat", central.real, pn | {
            "long_name": "real (reciprocal, even) part of the odd-bending modulus"}),
        "modulus_imag": ("nu_hat", central.imag, pn | {
            "long_name": "imaginary (non-reciprocal, odd) part of the odd-bending modulus"}),
        "modulus_real_paper": ("nu_hat", paper.real, pn | {
            "long_name": "real part with the paper's assumed constants (Fig. 8)"}),
        "modulus_imag_paper": ("nu_hat", paper.imag, pn | {
            "long_name": "imaginary part with the paper's assumed constants (Fig. 8)"}),
    }
    # Each source's band of each part, and its interval of the peak's height, position.
    limits, peaks = {}, {}
    for source, samples in bands.items():
        limits[source] = {"real": _interval(samples.real), "imag": _interval(samples.imag)}
        h, p = odd_peak(nu_hat, samples.imag, peak_sign)
        ok = np.all(np.isfinite(samples.imag), axis=1)
        peaks[source] = (_interval(h[ok]), _interval(p[ok]))
    if alternative is not None:  # the central value +- the change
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
    if n_bootstrap:
        data["bootstrap_constants"] = (("replicate", "parameter"), boot_constants, {
            "long_name": "fitted (ke, ko, kn, kno) of each bootstrap replicate",
            "units": "s-1"})
    ds = xr.Dataset(data, coords={
        "nu_hat": ("nu_hat", nu_hat, {"long_name": "wavenumber across the diagonal "
                                      "(radians per flagellum length)", "units": "rad"}),
        "parameter": ("parameter", list(ELASTIC))})
    attrs = {"viscosity_pa_s": float(viscosity_pa_s),
             "flagellum_length_um": float(flagellum_length_um),
             "flagellum_radius_um": float(flagellum_radius_um),
             "xi_perp_n_s_per_m2": xi_perp, "xi_par_n_s_per_m2": xi_par,
             "modulus_unit_pn_um2": unit, "noise": noise, "estimator": estimator,
             "kd": float(kd), "kd_per_s": kd_per_s,
             "kd_convention": "kd_per_s = kd |ko| (kd in the paper's time unit 1/|ko|)",
             "limit_cycle_radius": radius, "beat_angular_frequency_per_s": omega,
             "data_beat_angular_frequency_per_s": omega_data,
             "n_links": int(n_links), "n_phase": int(n_phase),
             "n_excluded_phase_samples": int(excluded[0]), "clamped": int(bool(clamped)),
             "n_draws": int(n_draws), "n_draws_without_limit_cycle": n_no_cycle,
             "n_draws_outside_model": n_outside,
             "n_bootstrap": int(n_bootstrap), "block_beats": float(block_beats),
             "seed": int(seed), "band_level": BAND_LEVEL, "odd_peak_sign": peak_sign,
             "band_rule": "envelope of the covariance band (parameter draws), the "
                          "block-bootstrap band (pointwise percentiles) and the smoothing "
                          "band (central value +- the change with the other smoothing)",
             "band_sources": " ".join(limits),
             "median_band_width_imag": ", ".join(f"{k} {v:.4g}" for k, v in widths.items()),
             "dominant_uncertainty": max(widths, key=widths.get),
             "measurement_noise_variance": fit.attrs["measurement_noise_variance"],
             "measurement_noise_ratio": fit.attrs["measurement_noise_ratio"],
             "samples_per_period": fit.attrs["samples_per_period"]}
    for k, name in enumerate(ELASTIC):
        attrs[f"{name}_per_s"] = float(values[k])
        attrs[f"{name}_stderr_per_s"] = float(np.sqrt(cov[k, k]))
    ds["elastic_cov"] = (("parameter", "parameter_prime"), cov,
                         {"long_name": "covariance of the fitted (ke, ko, kn, kno)",
                          "units": "s-2"})
    ds = ds.assign_coords(parameter_prime=("parameter_prime", list(ELASTIC)))
    for name in ("D", "D_r", "D_theta"):
        if name in fit:
            attrs[f"{name}_per_s"] = float(fit[name].isel(estimator=0))
    ds.attrs = attrs
    return ds


def true_modulus(record, *, n_links, viscosity_pa_s, flagellum_radius_um, kd=0.1, n_phase=64,
                 nu_hat=None):
    """The exact modulus of a :func:`oddehd.data.synthetic.microscopy_record` in pN um^2,
    from its known constants and shape basis (:func:`oddehd.data.synthetic.true_basis`),
    with the conventions of :func:`modulus_from_data`.

    Returns
    -------
    numpy.ndarray (complex), shape (len(nu_hat),)
    """
    from ..data.synthetic import true_basis

    a = record.attrs
    nu_hat = (2 * np.pi * np.linspace(-4, 4, 321) if nu_hat is None
              else np.asarray(nu_hat, dtype=float))
    xi_perp, xi_par = drag_coefficients(viscosity_pa_s, a["length_um"], flagellum_radius_um)
    filament = Filament(int(n_links), 1.0, xi_par / xi_perp)
    basis = true_basis(record, int(n_links))
    radius, omega = _limit_cycle([a["ke"], a["ko"], a["kn"], a["kno"]])
    parts = elastic_parts_on_circles(filament, basis, [radius], n_phase)[0][0]
    return modulus_unit_pn_um2(xi_perp, a["length_um"]) * _modulus(
        parts, omega, float(kd) * abs(a["ko"]), basis.s.values, nu_hat, filament.link_length)
