"""Beyond the paper's figures: the data of the verification figures (Figs 3, 11, 12).

Fig. 3 draws a real intrinsic elastic matrix, Fig. 11 checks the swimming formula
(Eqs. M05-M05d) against free swimming, Fig. 12 the convergence of the modulus.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..filament.gauge import curvature, mean_body_velocity
from ..data.shape_basis import basis_dataset
from ..filament.shape_basis import ShapeBasis
from .config import build_filament, filament_of, modulus_arguments, nu_hat_grid
from .models import modulus_dataset
from ..stochastic.normal_form import NormalForm
from ..filament.swimming import CircleGait, swim
from ..data.waveforms import travelling_wave

#: Relative changes of the modulus below this are rounding, not convergence: between
#: CPUs and BLAS kernels the modulus differs by up to ~1e-14 of its scale (and a change
#: with the phase samples on a circle where the modulus does not depend on the phase is
#: ~1e-15), so 1e-12 leaves two orders of margin and is far below any real convergence
#: step (1e-2 to 1e-6 here).  Values below it are drawn at it, marked as rounding.
ROUNDING_FLOOR = 1e-12


def swimming_formula_dataset(basis: ShapeBasis | xr.Dataset,
                             filament_settings: Mapping[str, Any],
                             elasticity: Mapping[str, Any], radii: npt.ArrayLike,
                             n_steps: int) -> xr.Dataset:
    """Swimming formula (Eqs. M05-M05d) against free swimming as the cycle shrinks.

    For each limit-cycle radius ``r`` (``kn = |ke| / r^2``) the filament swims one
    beat along the circle of radius r; its mean body velocity is compared with
    ``F_12 J``, ``J = ko r^2 / 2 + kno r^4 / 2``, ``F_12`` the curvature of the
    connection at the mean shape (:func:`oddehd.filament.gauge.curvature`).
    """
    fil = build_filament(filament_settings, elasticity)
    basis = ShapeBasis.from_dataset(basis)
    f12 = curvature(fil, basis)
    ko, kno = float(elasticity["ko"]), float(elasticity.get("kno", 0.0))
    phase_speed = NormalForm(ko=ko, kno=kno).angular_velocity  # kn differs from r to r
    radii = np.asarray(radii, dtype=float)
    sim, predicted = [], []
    for r in radii:
        gait = CircleGait(basis.sigma0.values, basis.W.values[:, :2], r, float(phase_speed(r)))
        run = swim(fil, gait, gait.period, int(n_steps))
        sim.append(mean_body_velocity(run, gait.period))
        predicted.append(f12 * (ko / 2 * r**2 + kno / 2 * r**4))
    return xr.Dataset(
        {
            "velocity_sim": (("r", "component"), np.array(sim),
                             {"long_name": "mean body velocity, free swimming", "units": "1"}),
            "velocity_formula": (("r", "component"), np.array(predicted),
                                 {"long_name": "F_12 J (Eq. M05d)", "units": "1"}),
            "curvature": ("component", f12,
                          {"long_name": "curvature F_12 of the connection at the mean shape",
                           "units": "1"}),
        },
        coords={"r": ("r", radii, {"long_name": "limit-cycle radius", "units": "1"}),
                "component": ("component", ["v_x", "v_y", "omega"],
                              {"long_name": "body-frame component"})},
    )


def convergence_dataset(model: Mapping[str, Any], n_links_values: Sequence[int],
                        n_phase_values: Sequence[int], nu_hat_max_over_2pi: float,
                        n_nu_hat: int) -> xr.Dataset:
    """The modulus on the limit cycle against n_links at a fixed physical waveform.

    ``model`` is a config section of a travelling-wave model.  The waveform of
    the paper (orthonormal W, limit cycle r = sqrt(|ke|/kn)) has a relative-angle
    amplitude r sqrt(2/(n-1)), whose curvature grows like sqrt(n); here the
    curvature amplitude is held at the value of the model's own ``n_links`` and
    the basis is scaled to that orbit (W not orthonormal), so that only the
    discretisation changes.  The modulus is also computed for each phase-sample
    count at the model's ``n_links``.

    Returns
    -------
    xarray.Dataset
        ``modulus_real``, ``modulus_imag`` on (``n_links``, ``nu_hat``) and on
        (``n_phase``, ``nu_hat``), and their :func:`convergence_measures`.
    """
    e = model["elasticity"]
    r_lc = NormalForm.from_mapping(e).limit_cycle_radius
    n_ref = int(model["n_links"])
    wave = model["waveform"]
    nu = 2 * np.pi * float(wave["wavenumber_over_2pi"])
    # Curvature amplitude and mean curvature of the reference discretisation.
    kappa1 = r_lc * np.sqrt(2.0 / (n_ref - 1)) * n_ref
    kappa0 = float(wave["mean"]) * n_ref
    unit_cycle = dict(e) | {"kn": -float(e["ke"])}  # r = 1 in the scaled basis
    nu_hat = nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat)

    def modulus(n: int, n_phase: int) -> xr.Dataset:
        sigma = travelling_wave(n, nu, kappa1 / n, mean=kappa0 / n).to_dataset()
        basis = basis_dataset(sigma, scale_to_data_orbit=True)
        settings = filament_of(model) | {"n_links": n}
        ds = modulus_dataset(basis, **modulus_arguments(
            settings, model["clamped"], unit_cycle,
            {"radii": [1.0], "n_phase": n_phase, "nu_hat_max_over_2pi": nu_hat_max_over_2pi,
             "n_nu_hat": n_nu_hat}))
        return ds.isel(r=0)

    by_n = [modulus(int(n), int(model["modulus"]["n_phase"])) for n in n_links_values]
    by_phase = [modulus(n_ref, int(p)) for p in n_phase_values]
    attrs = {"units": "1"}
    ds = xr.Dataset(
        {
            "modulus_real": (("n_links", "nu_hat"), [d.modulus_real.values for d in by_n],
                             attrs | {"long_name": "Re of the modulus on the limit cycle"}),
            "modulus_imag": (("n_links", "nu_hat"), [d.modulus_imag.values for d in by_n],
                             attrs | {"long_name": "Im of the modulus on the limit cycle"}),
            "modulus_real_phase": (("n_phase", "nu_hat"), [d.modulus_real.values for d in by_phase],
                                   attrs | {"long_name": "Re of the modulus, by phase samples"}),
            "modulus_imag_phase": (("n_phase", "nu_hat"), [d.modulus_imag.values for d in by_phase],
                                   attrs | {"long_name": "Im of the modulus, by phase samples"}),
        },
        coords={
            "n_links": ("n_links", np.asarray(n_links_values, int), {"long_name": "links"}),
            "n_phase": ("n_phase", np.asarray(n_phase_values, int),
                        {"long_name": "phase samples"}),
            "nu_hat": ("nu_hat", nu_hat, {"long_name": "wavenumber across the diagonal",
                                          "units": "rad"}),
        },
    )
    return ds.merge(convergence_measures(ds))


def convergence_measures(convergence: xr.Dataset) -> xr.Dataset:
    """Relative changes of the modulus with ``n_links`` and with the phase samples.

    Parameters
    ----------
    convergence : xarray.Dataset
        As :func:`convergence_dataset`.

    Returns
    -------
    xarray.Dataset
        ``change_n_links`` on ``n_links_changed`` (from the second): the largest change of
        ``modulus / n_links`` (both parts) from the previous ``n_links``, relative to
        the largest ``|modulus| / n_links``; ``change_n_phase`` on ``n_phase_coarse`` (all
        but the finest): the largest difference from the finest phase sampling, relative to
        its largest part.  Values below :data:`ROUNDING_FLOOR` are rounding.
    """
    ds = convergence
    n = ds.n_links.values[:, None]
    scaled = np.concatenate([ds.modulus_real, ds.modulus_imag], axis=1) / n
    ref = float((np.hypot(ds.modulus_real, ds.modulus_imag) / n).max())
    change = np.abs(np.diff(scaled, axis=0)).max(axis=1) / ref
    ph = np.concatenate([ds.modulus_real_phase, ds.modulus_imag_phase], axis=1)
    err = np.abs(ph - ph[-1]).max(axis=1)[:-1] / np.abs(ph[-1]).max()
    attrs = {"units": "1", "rounding_floor": ROUNDING_FLOOR}
    return xr.Dataset(
        {"change_n_links": ("n_links_changed", change, attrs | {
            "long_name": "relative change of the modulus from the previous n_links"}),
         "change_n_phase": ("n_phase_coarse", err, attrs | {
             "long_name": "relative difference of the modulus from the finest phase sampling"})},
        coords={"n_links_changed": ("n_links_changed", ds.n_links.values[1:],
                                    {"long_name": "links (the finer of two successive)"}),
                "n_phase_coarse": ("n_phase_coarse", ds.n_phase.values[:-1],
                                   {"long_name": "phase samples (all but the finest)"})},
    )


def elastic_matrix_dataset(basis: ShapeBasis | xr.Dataset,
                           filament_settings: Mapping[str, Any],
                           clamped: bool, elasticity: Mapping[str, Any], n_phase: int,
                           nu_hat_max_over_2pi: float, n_nu_hat: int) -> xr.Dataset:
    """Intrinsic elastic matrix on the limit cycle, its parts and 2-D transform (Fig. 3).

    ``K``, its symmetric and antisymmetric parts on (``s``, ``s_prime``), and
    ``|FFT2(K)|`` on (``nu_s``, ``nu_s_prime``) (fftshifted, radians per length).
    """
    ds = modulus_dataset(basis, **modulus_arguments(
        filament_settings, clamped, elasticity,
        {"radii": [1.0], "n_phase": n_phase, "nu_hat_max_over_2pi": nu_hat_max_over_2pi,
         "n_nu_hat": n_nu_hat}))
    k = ds.K.isel(r=0).values
    n = k.shape[0]
    freq = 2 * np.pi * np.fft.fftshift(np.fft.fftfreq(n, d=float(ds.s[1] - ds.s[0])))
    spectrum = np.abs(np.fft.fftshift(np.fft.fft2(k)))
    out = ds.isel(r=0).drop_vars("r")
    out["K_even"] = (("s", "s_prime"), (k + k.T) / 2,
                     {"long_name": "symmetric (reciprocal) part of K", "units": "1"})
    out["K_odd"] = (("s", "s_prime"), (k - k.T) / 2,
                    {"long_name": "antisymmetric (non-reciprocal) part of K", "units": "1"})
    out["K_spectrum"] = (("nu_s", "nu_s_prime"), spectrum,
                         {"long_name": "|2-D Fourier transform of K|", "units": "1"})
    out = out.assign_coords(nu_s=("nu_s", freq, {"long_name": "wavenumber along s",
                                                 "units": "rad"}),
                            nu_s_prime=("nu_s_prime", freq,
                                        {"long_name": "wavenumber along s'", "units": "rad"}))
    return out
