"""The data of Fig. 13: the stochastic normal form inferred from data
(:func:`oddehd.stochastic.inference.fit_normal_form`), beside its closed forms and a
simulation of the inferred SDE."""

from __future__ import annotations

import warnings

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..stochastic.inference import fit_normal_form
from ..errors import InferenceWarning
from ..stochastic.noise import NoisyLimitCycle
from ..stochastic.noise_models import NOISE_MODEL_REGISTRY
from ..stochastic.sde import simulate

__all__ = ["noise_fit_dataset"]


def _g(value: float) -> str:
    """A number for a message: three digits, and no "-0"."""
    return f"{value + 0.0:.3g}"


def noise_fit_dataset(q: xr.DataArray, noise: str | Sequence[str] = ("additive", "multiplicative"),
                      estimator: str | Sequence[str] = ("linear", "parametric"),
                      select_model: bool = True, simulation: Mapping[str, Any] | None = None,
                      histogram: Mapping[str, Any] | None = None,
                      measurement_noise: npt.ArrayLike | None = None) -> xr.Dataset:
    """The stochastic normal form inferred from data, beside its closed forms and a
    simulation of the inferred SDE (Fig. 13).

    Parameters
    ----------
    q : xarray.DataArray
        Apparent coordinates on (``time``, ``mode``), such as ``shape_basis.nc``'s
        ``q`` (scaled so that the data's mean orbit is the unit circle).
    noise, estimator, select_model, measurement_noise :
        See :func:`oddehd.stochastic.inference.fit_normal_form`.
    simulation : mapping, optional
        ``n_traj``, ``n_periods`` (after a burn-in of a tenth of them),
        ``steps_per_period`` and ``seed`` of the simulation of each inferred model
        (:func:`oddehd.stochastic.sde.simulate`; time in the unit of ``q``'s time).
    histogram : mapping, optional
        ``r_max``, ``n_r`` of the radial histograms, ``q_max``, ``n_q`` of the
        drift-field grid.

    Returns
    -------
    xarray.Dataset
        The fit (:func:`oddehd.stochastic.inference.fit_normal_form`), the data ``q_data`` on
        (``time``, ``component``), and for the recommended estimator, on ``noise``:
        ``limit_cycle_radius``, the drift field ``f1, f2`` on (``q1``, ``q2``),
        ``radial_density_theory`` and ``radial_density_sim`` on ``r``, beside the
        data's ``radial_density_data``; ``limit_cycle_found`` on ``noise`` and
        ``entropy_production_sfi_valid`` (with the linear estimator) flag the numbers
        that are NaN or unphysical, each also an :class:`InferenceWarning`.
    """
    simulation = {"n_traj": 256, "n_periods": 200, "steps_per_period": 200, "seed": 0} | (
        dict(simulation or {}))
    histogram = {"r_max": 2.0, "n_r": 25, "q_max": 1.8, "n_q": 25} | dict(histogram or {})
    fit = fit_normal_form(q, noise, estimator, select_model, measurement_noise)
    ds = fit.to_dataset()
    best = fit.recommended_estimator
    if best not in fit.estimator:
        best = fit.estimator[0]
    x = q.transpose("time", "mode").isel(mode=[0, 1]).values.astype(float)
    edges = np.linspace(0.0, float(histogram["r_max"]), int(histogram["n_r"]) + 1)
    r = 0.5 * (edges[1:] + edges[:-1])
    grid = np.linspace(-float(histogram["q_max"]), float(histogram["q_max"]),
                       int(histogram["n_q"]))
    g1, g2 = np.meshgrid(grid, grid, indexing="ij")
    n_noise = len(fit.noise)
    units = fit.rate_units
    theory = np.full((n_noise, r.size), np.nan)
    sim = np.full((n_noise, r.size), np.nan)
    drift = np.full((2, n_noise) + g1.shape, np.nan)
    radius = np.full(n_noise, np.nan)
    for i, each in enumerate(fit.noise):
        normal_form = fit.normal_form(each, best)
        d_r, d_t = NOISE_MODEL_REGISTRY[each].pair(fit.noise_strengths(each, best))
        drift[:, i] = normal_form.planar_drift(g1, g2)
        which = f"the {each}-noise fit ({best} estimator)"
        if not normal_form.has_limit_cycle:
            warnings.warn(f"{which} has no limit cycle (ke {_g(normal_form.ke)}, "
                          f"kn {_g(normal_form.kn)} "
                          f"{units}; a limit cycle needs ke < 0 < kn): its limit_cycle_radius, "
                          "J_normal_form, entropy_production_normal_form and densities are "
                          "NaN (limit_cycle_found = 0)", InferenceWarning, stacklevel=2)
            continue
        if not (d_r > 0 and d_t > 0):
            warnings.warn(f"{which} has noise strengths that are not positive ({_g(d_r)}, "
                          f"{_g(d_t)} {units}): no steady density nor simulation "
                          "(limit_cycle_found = 0)", InferenceWarning, stacklevel=2)
            continue
        radius[i] = normal_form.limit_cycle_radius
        limit_cycle = NoisyLimitCycle(normal_form, each, d_r, d_t)
        theory[i] = limit_cycle.radial_density(r)
        period = normal_form.limit_cycle_period
        dt = period / int(simulation["steps_per_period"])
        run = simulate(limit_cycle, n_traj=int(simulation["n_traj"]),
                       t_burn=0.1 * period * int(simulation["n_periods"]),
                       t_run=period * int(simulation["n_periods"]), dt=dt,
                       seed=int(simulation["seed"]), r_max=float(histogram["r_max"]),
                       n_r=int(histogram["n_r"]), q_max=float(histogram["q_max"]),
                       n_q=int(histogram["n_q"]))
        sim[i] = run.radial_density.values
    radii = np.hypot(x[:, 0], x[:, 1])
    radii = radii[np.isfinite(radii)]  # frames dropped as failed are NaN
    counts, _ = np.histogram(radii, bins=edges)
    density = {"units": "1"}
    ds["q_data"] = (("time", "component"), x, {"long_name": "data's (q1, q2)", "units": "1"})
    ds["radial_density_data"] = ("r", counts / (radii.size * np.diff(edges)),
                                 density | {"long_name": "data's density of r (per dr)"})
    ds["radial_density_theory"] = (("noise", "r"), theory, density | {
        "long_name": "steady density of r of the inferred model (closed form, per dr)"})
    ds["radial_density_sim"] = (("noise", "r"), sim, density | {
        "long_name": "density of r of the inferred model, simulated (per dr)"})
    rate = {"units": ds.ke.attrs["units"]}
    ds["f1"] = (("noise", "q1", "q2"), drift[0], rate | {"long_name": "inferred drift, q1"})
    ds["f2"] = (("noise", "q1", "q2"), drift[1], rate | {"long_name": "inferred drift, q2"})
    ds["limit_cycle_radius"] = ("noise", radius, {
        "long_name": "limit-cycle radius sqrt(-ke/kn) of the inferred model", "units": "1"})
    ds["limit_cycle_found"] = ("noise", np.isfinite(radius).astype(np.int8), {
        "long_name": "the inferred model (recommended estimator) has a limit cycle and "
                     "positive noise", "units": "1"})
    if "entropy_production_sfi" in ds:
        value = float(ds.entropy_production_sfi)
        valid = bool(np.isfinite(value) and value >= 0)
        ds["entropy_production_sfi_valid"] = ((), np.int8(valid), {
            "long_name": "SFI's entropy production is finite and not negative", "units": "1"})
        if not valid:
            error = float(ds.entropy_production_sfi_stderr)
            warnings.warn(f"SFI's entropy production is {_g(value)} +- {_g(error)} {units}"
                          f"{': negative, not a physical value' if value < 0 else ''}; "
                          "entropy_production_sfi_valid = 0", InferenceWarning, stacklevel=2)
    ds = ds.assign_coords(
        time=("time", q["time"].values, dict(q["time"].attrs)),
        component=("component", ["q1", "q2"]),
        r=("r", r, {"long_name": "radius (bin centre)", "units": "1"}),
        q1=("q1", grid, {"long_name": "apparent coordinate q1", "units": "1"}),
        q2=("q2", grid, {"long_name": "apparent coordinate q2", "units": "1"}))
    ds.attrs["figure_estimator"] = best
    ko = float(ds.ko.sel(noise=ds.noise.values[-1], estimator=best))
    ds.attrs["paper_time_unit"] = 1.0 / abs(ko)
    ds.attrs["paper_time_unit_note"] = (
        f"the paper's time unit 1/|ko| = {1 / abs(ko):.6g} {ds.attrs['time_units']} "
        f"({ds.noise.values[-1]} noise, {best} estimator); rates times it are in its units")
    return ds
