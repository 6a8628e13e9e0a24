"""The data of Figs 9 and 10: closed forms of the noisy limit cycle beside SDE simulations.

Appendices A and B of the paper; the closed forms are :mod:`oddehd.noise`, the
simulations :mod:`oddehd.sde`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .noise import NoisyLimitCycle
from .sde import simulate


def noise_dataset(kind, elasticity, D_r, D_theta, sweep, simulation, histogram):
    """Theory and simulation of the noisy limit cycle for Figs 9 and 10.

    Parameters
    ----------
    kind : {"multiplicative", "additive"}
    elasticity : mapping
        ``ke, ko, kn, kno``.
    D_r, D_theta : float
        Noise strengths of the main case (additive: ``D = D_r``).
    sweep : sequence of float
        Noise strengths ``D`` for Fig. 10 (multiplicative: ``D_r = D_theta = D``).
    simulation : mapping
        ``n_traj, t_burn, t_run, dt, seed, sample_every`` of
        :func:`oddehd.sde.simulate` (the sweep uses an eighth of ``n_traj``).
    histogram : mapping
        ``r_max, n_r, q_max, n_q``.

    Returns
    -------
    xarray.Dataset
    """
    e = {k: float(elasticity[k]) for k in ("ke", "ko", "kn", "kno")}
    if kind == "additive":
        D_theta = D_r
    theory = NoisyLimitCycle(kind=kind, D_r=float(D_r), D_theta=float(D_theta), **e)
    sim_kw = dict(simulation) | dict(histogram)
    sim = simulate(kind, D_r=D_r, D_theta=D_theta, **e, **sim_kw)

    ds = sim.rename({name: f"{name}_sim" for name in sim.data_vars})
    r = ds.r.values
    q1, q2 = np.meshgrid(ds.q1.values, ds.q2.values, indexing="ij")
    rq = np.hypot(q1, q2)
    j1, j2 = theory.current(q1, q2)
    ds["radial_density_theory"] = ("r", theory.radial_density(r),
                                   {"long_name": "steady density of r (per dr)", "units": "1"})
    ds["areal_density_theory"] = (("q1", "q2"), theory.areal_density(rq),
                                  {"long_name": "steady density per dq1 dq2", "units": "1"})
    ds["j1_theory"] = (("q1", "q2"), j1, {"long_name": "probability current, q1", "units": "1"})
    ds["j2_theory"] = (("q1", "q2"), j2, {"long_name": "probability current, q2", "units": "1"})
    scalars = {"r2": theory.moment(2), "r4": theory.moment(4), "J": theory.areal_velocity,
               "entropy_production": theory.entropy_production, "work_rate": theory.work_rate}
    for name, value in scalars.items():
        ds[f"{name}_theory"] = ((), value, {"long_name": f"{name}, closed form", "units": "1"})
    # Entropy production from the simulation: <v D^-1 v> with the sampled radii.
    ep_name, ep_div = (("f_theta2", D_theta) if kind == "multiplicative"
                       else ("r2_f_theta2", D_r))
    ds["entropy_production_sim"] = ((), float(ds[f"{ep_name}_sim"]) / ep_div,
                                    {"long_name": "entropy production, simulated", "units": "1"})
    ds["entropy_production_sim_stderr"] = ((), float(ds[f"{ep_name}_stderr_sim"]) / ep_div,
                                           {"long_name": "its standard error", "units": "1"})
    ds = ds.rename({f"{n}_stderr_sim": f"{n}_sim_stderr" for n in sim.data_vars
                    if not n.endswith("_stderr") and f"{n}_stderr" in sim.data_vars})
    models = [kind] + (["literal"] if kind == "multiplicative" else [])
    ds = ds.merge(_noise_sweep(models, e, sweep, sim_kw))
    ds.attrs = {"kind": kind}
    return ds


def _noise_sweep(models, elasticity, sweep, sim_kw):
    """J and entropy production against the noise strength, theory and simulation."""
    kw = dict(sim_kw) | {"n_traj": max(64, int(sim_kw["n_traj"]) // 8)}
    kind = models[0]
    out = {}
    d = np.asarray(sweep, dtype=float)
    th = [NoisyLimitCycle(kind=kind, D_r=x, D_theta=x, **elasticity) for x in d]
    out["J_theory_sweep"] = ("D", [t.areal_velocity for t in th])
    out["entropy_production_theory_sweep"] = ("D", [t.entropy_production for t in th])
    for model in models:
        sims = [simulate(model, D_r=x, D_theta=x, **elasticity, **kw) for x in d]
        ep = "f_theta2" if model != "additive" else "r2_f_theta2"
        out[f"J_sim_sweep_{model}"] = ("D", [float(s.J) for s in sims])
        out[f"J_sim_sweep_{model}_stderr"] = ("D", [float(s.J_stderr) for s in sims])
        out[f"entropy_production_sim_sweep_{model}"] = ("D", [float(s[ep]) / x
                                                              for s, x in zip(sims, d)])
        out[f"entropy_production_sim_sweep_{model}_stderr"] = (
            "D", [float(s[f"{ep}_stderr"]) / x for s, x in zip(sims, d)])
    # Closed forms on a fine grid too, for smooth curves.
    fine = np.geomspace(d.min(), d.max(), 60)
    th_fine = [NoisyLimitCycle(kind=kind, D_r=x, D_theta=x, **elasticity) for x in fine]
    out["J_theory_fine"] = ("D_fine", [t.areal_velocity for t in th_fine])
    out["entropy_production_theory_fine"] = ("D_fine",
                                             [t.entropy_production for t in th_fine])
    ds = xr.Dataset(out, coords={
        "D": ("D", d, {"long_name": "noise strength", "units": "1"}),
        "D_fine": ("D_fine", fine, {"long_name": "noise strength (fine grid)", "units": "1"}),
    })
    for name in ds.data_vars:
        ds[name].attrs = {"long_name": name.replace("_", " "), "units": "1"}
    return ds


def _stable(p):
    """Whether normal-form parameters have a steady limit cycle (ke < 0 < kn)."""
    return bool(np.isfinite(p["ke"]) and np.isfinite(p["kn"]) and p["ke"] < 0 < p["kn"])


def noise_fit_dataset(q, noise=("additive", "multiplicative"),
                      estimator=("linear", "parametric"), select_model=True,
                      simulation=None, histogram=None):
    """The stochastic normal form inferred from data, beside its closed forms and a
    simulation of the inferred SDE (Fig. 13).

    Parameters
    ----------
    q : xarray.DataArray
        Apparent coordinates on (``time``, ``mode``), such as ``shape_basis.nc``'s
        ``q`` (scaled so that the data's mean orbit is the unit circle).
    noise, estimator, select_model :
        See :func:`oddehd.inference.fit_normal_form`.
    simulation : mapping, optional
        ``n_traj``, ``n_periods`` (after a burn-in of a tenth of them),
        ``steps_per_period`` and ``seed`` of the simulation of each inferred model
        (:func:`oddehd.sde.simulate`; time in the unit of ``q``'s time).
    histogram : mapping, optional
        ``r_max``, ``n_r`` of the radial histograms, ``q_max``, ``n_q`` of the
        drift-field grid.

    Returns
    -------
    xarray.Dataset
        The fit (:func:`oddehd.inference.fit_normal_form`), the data ``q_data`` on
        (``time``, ``component``), and for the recommended estimator, on ``noise``:
        ``limit_cycle_radius``, the drift field ``f1, f2`` on (``q1``, ``q2``),
        ``radial_density_theory`` and ``radial_density_sim`` on ``r``, beside the
        data's ``radial_density_data``.
    """
    from .inference import fit_normal_form

    simulation = {"n_traj": 256, "n_periods": 200, "steps_per_period": 200, "seed": 0} | (
        dict(simulation or {}))
    histogram = {"r_max": 2.0, "n_r": 25, "q_max": 1.8, "n_q": 25} | dict(histogram or {})
    ds = fit_normal_form(q, noise, estimator, select_model)
    best = ds.attrs["recommended_estimator"]
    if best not in ds.estimator.values:
        best = str(ds.estimator.values[0])
    x = q.transpose("time", "mode").isel(mode=[0, 1]).values.astype(float)
    edges = np.linspace(0.0, float(histogram["r_max"]), int(histogram["n_r"]) + 1)
    r = 0.5 * (edges[1:] + edges[:-1])
    grid = np.linspace(-float(histogram["q_max"]), float(histogram["q_max"]),
                       int(histogram["n_q"]))
    g1, g2 = np.meshgrid(grid, grid, indexing="ij")
    n_noise = ds.sizes["noise"]
    theory = np.full((n_noise, r.size), np.nan)
    sim = np.full((n_noise, r.size), np.nan)
    drift = np.full((2, n_noise) + g1.shape, np.nan)
    radius = np.full(n_noise, np.nan)
    for i, model in enumerate(ds.noise.values):
        p = {k: float(ds[k].sel(noise=model, estimator=best)) for k in ("ke", "ko", "kn", "kno")}
        d_r, d_t = ((float(ds.D.sel(estimator=best)),) * 2 if model == "additive" else
                    (float(ds.D_r.sel(estimator=best)), float(ds.D_theta.sel(estimator=best))))
        a, w = p["ke"] + p["kn"] * (g1**2 + g2**2), p["ko"] + p["kno"] * (g1**2 + g2**2)
        drift[:, i] = -a * g1 - w * g2, -a * g2 + w * g1
        if not _stable(p) or not (d_r > 0 and d_t > 0):
            continue
        radius[i] = np.sqrt(-p["ke"] / p["kn"])
        theory[i] = NoisyLimitCycle(kind=model, D_r=d_r, D_theta=d_t, **p).radial_density(r)
        period = 2 * np.pi / abs(p["ko"] + p["kno"] * radius[i] ** 2)
        dt = period / int(simulation["steps_per_period"])
        run = simulate(model, D_r=d_r, D_theta=d_t, **p, n_traj=int(simulation["n_traj"]),
                       t_burn=0.1 * period * int(simulation["n_periods"]),
                       t_run=period * int(simulation["n_periods"]), dt=dt,
                       seed=int(simulation["seed"]), r_max=float(histogram["r_max"]),
                       n_r=int(histogram["n_r"]), q_max=float(histogram["q_max"]),
                       n_q=int(histogram["n_q"]))
        sim[i] = run.radial_density.values
    counts, _ = np.histogram(np.hypot(x[:, 0], x[:, 1]), bins=edges)
    density = {"units": "1"}
    ds["q_data"] = (("time", "component"), x, {"long_name": "data's (q1, q2)", "units": "1"})
    ds["radial_density_data"] = ("r", counts / (x.shape[0] * np.diff(edges)),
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
