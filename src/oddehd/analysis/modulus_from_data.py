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

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..data.shape_basis import basis_dataset
from ..errors import InferenceWarning
from ..filament.elasticity import elastic_parts_on_circles, passive_bending_modulus
from ..filament.hydrodynamics import Filament
from ..filament.shape_basis import ShapeBasis
from ..filament.units import drag_coefficients, modulus_unit_pn_um2
from ..stochastic.inference import ELASTIC, fit_constants, fit_normal_form
from .config import N_NU_HAT, NU_HAT_MAX_OVER_2PI, nu_hat_grid
from .bands import BAND_LEVEL, MIN_BLOCKS, band_variables, bootstrap_band, covariance_band
from .cycle_modulus import cycle_modulus, limit_cycle_of
from .peaks import modulus_extremum

__all__ = ["modulus_from_data", "true_modulus", "N_DRAWS"]

#: Parameter sets drawn from the fit's covariance (the covariance band), by default.
N_DRAWS = 400
#: Above this fraction of bootstrap refits without a root, a warning says so.
MAX_UNSOLVED_FRACTION = 0.1
#: What the odd peak per joint is.
PER_JOINT = ("odd peak per joint: the bending rigidity of a passive filament whose modulus "
             "on as many links is the odd peak (independent of the number of links)")


def modulus_from_data(sigma: xr.DataArray, *, viscosity_pa_s: float, flagellum_length_um: float,
                      flagellum_radius_um: float, noise: str = "multiplicative",
                      estimator: str = "parametric", kd: float = 0.1,
                      measurement_noise: npt.ArrayLike | None = None, n_phase: int = 64,
                      nu_hat: npt.ArrayLike | None = None, n_draws: int = N_DRAWS,
                      n_bootstrap: int = 40, block_beats: float = 2.0, seed: int = 0,
                      clamped: bool = False, alternative: xr.DataArray | None = None,
                      progress: Callable[[int, int], None] | None = None) -> xr.Dataset:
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
        as attributes, with ``passive_modulus_per_rigidity``: the modulus of a passive
        filament of unit bending rigidity on as many links, ``n_links - 1``
        (:func:`oddehd.filament.elasticity.passive_bending_modulus`; the modulus
        grows with the number of links, so an odd peak is set beside a rigidity ``B``
        as a multiple of this times ``B``), and the odd peak divided by it with its
        interval, ``odd_peak_height_per_joint``: a rigidity, which does not grow
        with the number of links.
    """
    nu_hat = (nu_hat_grid(NU_HAT_MAX_OVER_2PI, N_NU_HAT) if nu_hat is None
              else np.asarray(nu_hat, dtype=float))
    xi_perp, xi_par = drag_coefficients(viscosity_pa_s, flagellum_length_um,
                                        flagellum_radius_um)
    unit = modulus_unit_pn_um2(xi_perp, flagellum_length_um)
    waveform = sigma.to_dataset(name="sigma")
    basis = basis_dataset(waveform, scale_to_data_orbit=True)
    q = basis.q.isel(mode=[0, 1])
    fit = fit_normal_form(q, noise, estimator, select_model=False,
                          measurement_noise=measurement_noise)
    values, cov, strengths = fit.values(), fit.covariance(), fit.noise_strengths()
    radius, omega = limit_cycle_of(values)
    if not np.isfinite(radius):
        raise ValueError(f"the fitted constants (ke {values[0] + 0.0:.4g}, kn "
                         f"{values[2] + 0.0:.4g} s-1) "
                         "have no limit cycle (need ke < 0 < kn): no modulus on it")
    kd_per_s = float(kd) * abs(values[1])
    n_links = sigma.sizes["s"] + 1
    filament = Filament(n_links, 1.0, xi_par / xi_perp)
    s, dl = basis.s.values, filament.link_length

    def parts_at(radii: Sequence[float] | np.ndarray,
                 on: ShapeBasis | xr.Dataset = basis) -> np.ndarray:
        return elastic_parts_on_circles(filament, ShapeBasis.from_dataset(on), list(radii),
                                        n_phase, clamped)[0]

    central_parts, excluded = elastic_parts_on_circles(
        filament, ShapeBasis.from_dataset(basis), [radius], n_phase, clamped)
    central = unit * cycle_modulus(central_parts[0], omega, kd_per_s, s, nu_hat, dl)
    rng = np.random.default_rng(seed)
    draws, n_no_cycle, n_outside = covariance_band(values, cov, parts_at, n_draws, kd_per_s,
                                                   s, nu_hat, dl, rng)
    draws = unit * draws
    bands = {"covariance": draws}

    block = max(2, int(round(block_beats * fit.samples_per_period)))
    if n_bootstrap and sigma.sizes["time"] // block < MIN_BLOCKS:
        warnings.warn(f"the record ({sigma.sizes['time']} frames) holds fewer than {MIN_BLOCKS} "
                      f"blocks of {block_beats:g} beats ({block} frames): no block bootstrap, "
                      "its band is left out", InferenceWarning, stacklevel=2)
        n_bootstrap = 0
    boot_constants = np.full((0, 4), np.nan)
    if n_bootstrap:
        # Each replicate's drift is refitted at the full fit's own (D, Lambda), carried
        # into its plane: the same estimator as the central one (the refit of the
        # record itself is the central fit), its noise held fixed, the root of its
        # estimating equation reached from the full fit's drift.
        solved = fit.drift_noise_matrices()
        held = None if np.isnan(solved).any() else solved
        start = None if held is None else fit.drift_start()

        def fit_step(x: np.ndarray, dt: float,
                     to_replicate: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
            lam = None if measurement_noise is None else to_replicate(
                np.asarray(measurement_noise, float))
            drift_noise = None if held is None else np.stack([to_replicate(m) for m in held])
            return fit_constants(x, dt, noise, estimator, strengths, lam, drift_noise, start)

        bands["bootstrap"], boot_constants = bootstrap_band(
            waveform, basis, block=block, fit_step=fit_step, parts_at=parts_at, unit=unit,
            kd=kd, s=s, nu_hat=nu_hat, dl=dl, rng=rng, n_bootstrap=n_bootstrap,
            progress=progress)
    # Replicates whose estimating equation has no root within reach of the full fit's
    # drift are NaN, and left out of the band as those without a limit cycle are.
    n_no_root = int(np.isnan(boot_constants).any(axis=1).sum())
    if n_no_root > MAX_UNSOLVED_FRACTION * max(int(n_bootstrap), 1):
        warnings.warn(f"{n_no_root} of {n_bootstrap} bootstrap refits reach no root of the "
                      "drift's estimating equation: the bootstrap band rests on the others",
                      InferenceWarning, stacklevel=2)

    height, position = modulus_extremum(nu_hat, central.imag)
    peak_sign = int(np.sign(height[0])) or 1
    if alternative is not None:
        basis_alt = basis_dataset(alternative.to_dataset(name="sigma"), scale_to_data_orbit=True)
        shifted = unit * cycle_modulus(parts_at([radius], basis_alt)[0], omega, kd_per_s, s,
                                       nu_hat, dl)
        alt_height, alt_position = modulus_extremum(nu_hat, shifted.imag, peak_sign)

    # The paper's assumption (Fig. 8) in the same units: the limit cycle is the data's
    # mean orbit (r = 1) and ke = -ko = -kn, kno = 0, with ko the data's beat frequency.
    omega_data = 2 * np.pi * abs(float(basis.attrs["phase_frequency"]))
    paper = unit * cycle_modulus(parts_at([1.0])[0], omega_data, float(kd) * omega_data, s,
                                 nu_hat, dl)

    pn = {"units": "pN um2"}
    data: dict[str, Any] = {
        "modulus_real": ("nu_hat", central.real, pn | {
            "long_name": "real (reciprocal, even) part of the odd-bending modulus"}),
        "modulus_imag": ("nu_hat", central.imag, pn | {
            "long_name": "imaginary (non-reciprocal, odd) part of the odd-bending modulus"}),
        "modulus_real_paper": ("nu_hat", paper.real, pn | {
            "long_name": "real part with the paper's assumed constants (Fig. 8)"}),
        "modulus_imag_paper": ("nu_hat", paper.imag, pn | {
            "long_name": "imaginary part with the paper's assumed constants (Fig. 8)"}),
    }
    smoothing = None if alternative is None else (shifted, alt_height, alt_position)
    bands_data, widths = band_variables(nu_hat, central, bands, height, position, peak_sign,
                                        smoothing)
    data |= bands_data
    # Per joint: the rigidity of a passive filament whose modulus on these links is the
    # peak, a number that does not grow with the links as the modulus does.
    passive = passive_bending_modulus(1.0, n_links)
    for end in ("", "_low", "_high"):
        data[f"odd_peak_height_per_joint{end}"] = ((), data[f"odd_peak_height{end}"][1] / passive,
                                                   pn | {"long_name": PER_JOINT})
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
             "passive_modulus_per_rigidity": passive,
             "n_excluded_phase_samples": int(excluded[0]), "clamped": int(bool(clamped)),
             "n_draws": int(n_draws), "n_draws_without_limit_cycle": n_no_cycle,
             "n_draws_outside_model": n_outside,
             "n_bootstrap": int(n_bootstrap), "n_bootstrap_without_root": n_no_root,
             "block_beats": float(block_beats),
             "seed": int(seed), "band_level": BAND_LEVEL, "odd_peak_sign": peak_sign,
             "band_rule": "envelope of the covariance band (parameter draws), the "
                          "block-bootstrap band (pointwise percentiles) and the smoothing "
                          "band (central value +- the change with the other smoothing)",
             "band_sources": " ".join(widths),
             "median_band_width_imag": ", ".join(f"{k} {v:.4g}" for k, v in widths.items()),
             "dominant_uncertainty": max(widths, key=widths.__getitem__),
             "measurement_noise_variance": fit.measurement_noise_variance,
             "measurement_noise_ratio": fit.measurement_noise_ratio,
             "samples_per_period": fit.samples_per_period}
    for k, name in enumerate(ELASTIC):
        attrs[f"{name}_per_s"] = float(values[k])
        attrs[f"{name}_stderr_per_s"] = float(np.sqrt(cov[k, k]))
    ds["elastic_cov"] = (("parameter", "parameter_prime"), cov,
                         {"long_name": "covariance of the fitted (ke, ko, kn, kno)",
                          "units": "s-2"})
    ds = ds.assign_coords(parameter_prime=("parameter_prime", list(ELASTIC)))
    for name in ("D", "D_r", "D_theta"):
        if name in fit.strengths:
            attrs[f"{name}_per_s"] = float(fit.strengths[name][0][0])
    ds.attrs = attrs
    return ds


def true_modulus(record: xr.Dataset, *, n_links: int, viscosity_pa_s: float,
                 flagellum_radius_um: float, kd: float = 0.1, n_phase: int = 64,
                 nu_hat: npt.ArrayLike | None = None) -> np.ndarray:
    """The exact modulus of a :func:`oddehd.data.synthetic.microscopy_record` in pN um^2,
    from its known constants and shape basis (:func:`oddehd.data.synthetic.true_basis`),
    with the conventions of :func:`modulus_from_data`.

    Returns
    -------
    numpy.ndarray (complex), shape (len(nu_hat),)
    """
    from ..data.synthetic import true_basis

    a = record.attrs
    nu_hat = (nu_hat_grid(NU_HAT_MAX_OVER_2PI, N_NU_HAT) if nu_hat is None
              else np.asarray(nu_hat, dtype=float))
    xi_perp, xi_par = drag_coefficients(viscosity_pa_s, a["length_um"], flagellum_radius_um)
    filament = Filament(int(n_links), 1.0, xi_par / xi_perp)
    basis = true_basis(record, int(n_links))
    radius, omega = limit_cycle_of([a["ke"], a["ko"], a["kn"], a["kno"]])
    parts = elastic_parts_on_circles(filament, ShapeBasis.from_dataset(basis), [radius],
                                     n_phase)[0][0]
    return modulus_unit_pn_um2(xi_perp, a["length_um"]) * cycle_modulus(
        parts, omega, float(kd) * abs(a["ko"]), basis.s.values, nu_hat, filament.link_length)
