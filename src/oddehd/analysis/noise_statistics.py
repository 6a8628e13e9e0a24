"""The data of Figs 9 and 10: closed forms of the noisy limit cycle beside SDE simulations.

Appendices A and B of the paper; the closed forms are :mod:`oddehd.stochastic.noise`, the
simulations :mod:`oddehd.stochastic.sde`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from ..stochastic.noise import NoisyLimitCycle
from ..stochastic.normal_form import NormalForm
from ..stochastic.sde import simulate


def noise_dataset(noise: str, elasticity: Mapping[str, Any], D_r: float, D_theta: float,
                  sweep: Mapping[str, Any], simulation: Mapping[str, Any],
                  histogram: Mapping[str, Any]) -> xr.Dataset:
    """Theory and simulation of the noisy limit cycle for Figs 9 and 10.

    Parameters
    ----------
    noise : {"multiplicative", "additive"}
    elasticity : mapping
        ``ke, ko, kn, kno``.
    D_r, D_theta : float
        Noise strengths of the main case (additive: ``D = D_r``).
    sweep : sequence of float
        Noise strengths ``D`` for Fig. 10 (multiplicative: ``D_r = D_theta = D``).
    simulation : mapping
        ``n_traj, t_burn, t_run, dt, seed, sample_every`` of
        :func:`oddehd.stochastic.sde.simulate` (the sweep uses an eighth of ``n_traj``).
    histogram : mapping
        ``r_max, n_r, q_max, n_q``.

    Returns
    -------
    xarray.Dataset
    """
    normal_form = NormalForm(**{k: float(elasticity[k]) for k in ("ke", "ko", "kn", "kno")})
    if noise == "additive":
        D_theta = D_r
    theory = NoisyLimitCycle(normal_form, noise, float(D_r), float(D_theta))
    sim_kw = dict(simulation) | dict(histogram)
    sim = simulate(theory, **sim_kw)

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
    ep_name, ep_div = (("f_theta2", D_theta) if noise == "multiplicative"
                       else ("r2_f_theta2", D_r))
    ds["entropy_production_sim"] = ((), float(ds[f"{ep_name}_sim"]) / ep_div,
                                    {"long_name": "entropy production, simulated", "units": "1"})
    ds["entropy_production_sim_stderr"] = ((), float(ds[f"{ep_name}_stderr_sim"]) / ep_div,
                                           {"long_name": "its standard error", "units": "1"})
    ds = ds.rename({f"{n}_stderr_sim": f"{n}_sim_stderr" for n in sim.data_vars
                    if not str(n).endswith("_stderr") and f"{n}_stderr" in sim.data_vars})
    simulated = [noise] + (["literal"] if noise == "multiplicative" else [])
    ds = ds.merge(_noise_sweep(simulated, normal_form, sweep, sim_kw))
    ds.attrs = {"noise": noise}
    return ds


def _noise_sweep(simulated: Sequence[str], normal_form: NormalForm, sweep: Mapping[str, Any],
                 sim_kw: Mapping[str, Any]) -> xr.Dataset:
    """J and entropy production against the noise strength, theory (for the first of the
    ``simulated`` noise models) and simulation (each of them)."""
    kw = dict(sim_kw) | {"n_traj": max(64, int(sim_kw["n_traj"]) // 8)}
    noise = simulated[0]
    out = {}
    d = np.asarray(sweep, dtype=float)
    th = [NoisyLimitCycle(normal_form, noise, x, x) for x in d]
    out["J_theory_sweep"] = ("D", [t.areal_velocity for t in th])
    out["entropy_production_theory_sweep"] = ("D", [t.entropy_production for t in th])
    for each in simulated:
        sims = [simulate(NoisyLimitCycle(normal_form, each, x, x), **kw) for x in d]
        ep = "f_theta2" if each != "additive" else "r2_f_theta2"
        out[f"J_sim_sweep_{each}"] = ("D", [float(s.J) for s in sims])
        out[f"J_sim_sweep_{each}_stderr"] = ("D", [float(s.J_stderr) for s in sims])
        out[f"entropy_production_sim_sweep_{each}"] = ("D", [float(s[ep]) / x
                                                              for s, x in zip(sims, d)])
        out[f"entropy_production_sim_sweep_{each}_stderr"] = (
            "D", [float(s[f"{ep}_stderr"]) / x for s, x in zip(sims, d)])
    # Closed forms on a fine grid too, for smooth curves.
    fine = np.geomspace(d.min(), d.max(), 60)
    th_fine = [NoisyLimitCycle(normal_form, noise, x, x) for x in fine]
    out["J_theory_fine"] = ("D_fine", [t.areal_velocity for t in th_fine])
    out["entropy_production_theory_fine"] = ("D_fine",
                                             [t.entropy_production for t in th_fine])
    ds = xr.Dataset(out, coords={
        "D": ("D", d, {"long_name": "noise strength", "units": "1"}),
        "D_fine": ("D_fine", fine, {"long_name": "noise strength (fine grid)", "units": "1"}),
    })
    for name in ds.data_vars:
        ds[name].attrs = {"long_name": str(name).replace("_", " "), "units": "1"}
    return ds
