"""Figures of the normal form and its noise: the limit cycle (Fig. 5), the noisy limit
cycle's statistics (Figs 9, 10) and the fit to a record (Fig. 13).  Each function
takes Datasets and returns a Figure."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .axes import subplots

__all__ = ["plot_fig5", "plot_fig9", "plot_fig10", "plot_fig13"]


def plot_fig5(trajectory: xr.Dataset, limit_cycle_radius: float) -> Figure:
    """Fig. 5 inset: a q1-q2 trajectory spiralling onto the limit cycle."""
    fig, ax = subplots(figsize=(3.2, 3.2), layout="constrained")
    phi = np.linspace(0.0, 2.0 * np.pi, 400)
    ax.plot(limit_cycle_radius * np.cos(phi), limit_cycle_radius * np.sin(phi),
            color="0.6", lw=2.5, label="limit cycle")
    q = trajectory.q
    ax.plot(q.sel(mode=1), q.sel(mode=2), "k", lw=0.8, label="trajectory")
    ax.plot(q.sel(mode=1)[0], q.sel(mode=2)[0], "ro", ms=3, label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("$q_1$")
    ax.set_ylabel("$q_2$")
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3)
    return fig


def plot_fig9(noise: xr.Dataset) -> Figure:
    """Fig. 9: (a) steady areal density along a radius ('volcano') with the SDE histogram;
    (b) the density on the (q1, q2) plane with probability-current vectors."""
    fig, (ax_a, ax_b) = subplots(1, 2, figsize=(7.6, 3.4), layout="constrained")
    r = noise.r
    with np.errstate(divide="ignore", invalid="ignore"):
        sim_areal = noise.radial_density_sim / (2 * np.pi * r)
    r_fine = np.linspace(1e-3, float(r.max()), 400)
    ax_a.plot(r, noise.radial_density_theory / (2 * np.pi * r), "k-", lw=1.2, label="theory")
    ax_a.plot(r, sim_areal, "o", ms=3, mfc="none", color="tab:red", label="SDE")
    ax_a.set_xlim(0, float(r_fine[-1]))
    ax_a.set_xlabel("$r$")
    ax_a.set_ylabel("$P$ per $dq_1\\,dq_2$")
    ax_a.legend(fontsize="small")
    ax_a.set_title("(a)")
    q1, q2 = noise.q1.values, noise.q2.values
    mesh = ax_b.pcolormesh(q1, q2, noise.areal_density_theory.T, cmap="viridis", shading="auto")
    fig.colorbar(mesh, ax=ax_b, shrink=0.85, label="$P$")
    step = max(1, q1.size // 14)
    sl = (slice(step // 2, None, step), slice(step // 2, None, step))
    g1, g2 = np.meshgrid(q1[sl[0]], q2[sl[1]], indexing="ij")
    ax_b.quiver(g1, g2, noise.j1_theory.values[sl], noise.j2_theory.values[sl], color="w",
                scale_units="xy", angles="xy", label="theory")
    ax_b.quiver(g1, g2, noise.j1_sim.values[sl], noise.j2_sim.values[sl], color="tab:red",
                scale_units="xy", angles="xy", width=0.004, label="SDE")
    ax_b.set_aspect("equal")
    ax_b.set_xlabel("$q_1$")
    ax_b.set_ylabel("$q_2$")
    ax_b.set_title("(b) density and current")
    return fig


def plot_fig10(multiplicative: xr.Dataset, additive: xr.Dataset) -> Figure:
    """J and entropy production against the noise strength, theory and simulation."""
    fig, axes = subplots(1, 2, figsize=(7.6, 3.2), layout="constrained")
    series = [(multiplicative, "multiplicative", "multiplicative", "tab:blue", "o"),
              (multiplicative, "literal", "literal A02 tensor", "tab:green", "^"),
              (additive, "additive", "additive", "tab:red", "s")]
    for ax, quantity, label in ((axes[0], "J", "$J$"),
                                (axes[1], "entropy_production", "$\\dot e_p$")):
        for ds, noise, name, colour, marker in series:
            if noise != "literal":
                ax.plot(ds.D_fine, ds[f"{quantity}_theory_fine"], "-", color=colour,
                        label=f"{name} (theory)")
            ax.errorbar(ds.D, ds[f"{quantity}_sim_sweep_{noise}"],
                        yerr=ds[f"{quantity}_sim_sweep_{noise}_stderr"], fmt=marker,
                        color=colour, ms=4, mfc="none", capsize=2, label=f"{name} (SDE)")
        ax.set_xlabel("noise strength $D$")
        ax.set_ylabel(label)
    axes[1].set_yscale("log")
    axes[0].legend(fontsize="x-small")
    return fig


def plot_fig13(fit: xr.Dataset, note: str = "") -> Figure:
    """Fig. 13: the noisy limit cycle inferred from data.

    (a) the data's (q1, q2) with the inferred drift (streamlines) and limit cycle;
    (b) the data's radial density against the inferred models' closed forms and
    simulations; (c) the elastic constants with standard errors, by noise model and
    estimator; (d) the noise strengths and the entropy production, SFI's estimate and
    the normal form's closed form.  ``fit`` is
    :func:`oddehd.analysis.noise_fit.noise_fit_dataset`.
    """
    fig, axes = subplots(1, 4, figsize=(15.0, 3.6), layout="constrained")
    best = fit.attrs["figure_estimator"]
    units = fit.ke.attrs["units"]
    colours = {"additive": "tab:red", "multiplicative": "tab:blue"}
    ax = axes[0]
    model = fit.noise.values[-1]
    ax.streamplot(fit.q1.values, fit.q2.values, fit.f1.sel(noise=model).values.T,
                  fit.f2.sel(noise=model).values.T, color="0.7", density=0.8, linewidth=0.6)
    q = fit.q_data.values
    ax.plot(q[:, 0], q[:, 1], ".", ms=2, color="k", label="data")
    phi = np.linspace(0, 2 * np.pi, 200)
    for noise in fit.noise.values:
        radius = float(fit.limit_cycle_radius.sel(noise=noise))
        if np.isfinite(radius):
            ax.plot(radius * np.cos(phi), radius * np.sin(phi), color=colours[noise], lw=1.2,
                    label=f"limit cycle ({noise})")
    ax.set_aspect("equal")
    ax.set_xlim(float(fit.q1.min()), float(fit.q1.max()))
    ax.set_ylim(float(fit.q2.min()), float(fit.q2.max()))
    ax.set_xlabel("$q_1$")
    ax.set_ylabel("$q_2$")
    ax.legend(fontsize="x-small", loc="upper right")
    ax.set_title(f"(a) data, inferred drift ({model}, {best})", fontsize="small")
    ax = axes[1]
    r = fit.r.values
    ax.bar(r, fit.radial_density_data, width=float(r[1] - r[0]), color="0.85",
           edgecolor="0.6", label="data")
    for noise in fit.noise.values:
        ax.plot(r, fit.radial_density_theory.sel(noise=noise), "-", color=colours[noise],
                label=f"{noise}, closed form")
        ax.plot(r, fit.radial_density_sim.sel(noise=noise), "o", ms=3, mfc="none",
                color=colours[noise], label=f"{noise}, SDE")
    ax.set_xlabel("$r$")
    ax.set_ylabel("density per $dr$")
    ax.legend(fontsize="x-small")
    ax.set_title(f"(b) radial density ({best})", fontsize="small")
    ax = axes[2]
    names = ["ke", "ko", "kn", "kno"]
    labels = {"ke": "$k^e$", "ko": "$k^o$", "kn": "$k^n$", "kno": "$k^{no}$"}
    rows = [(noise, est) for noise in fit.noise.values for est in fit.estimator.values]
    for k, (noise, est) in enumerate(rows):
        y = np.arange(len(names)) + (k - (len(rows) - 1) / 2) * 0.18
        ax.errorbar([float(fit[n].sel(noise=noise, estimator=est)) for n in names], y,
                    xerr=[float(fit[f"{n}_stderr"].sel(noise=noise, estimator=est))
                          for n in names], fmt="o" if est == "linear" else "s", ms=3,
                    mfc="none" if est == "linear" else colours[noise], color=colours[noise],
                    capsize=2, label=f"{noise}, {est}")
    ax.axvline(0, color="0.7", lw=0.6)
    ax.set_yticks(range(len(names)), [labels[n] for n in names])
    ax.set_xlabel(f"value ({units})")
    ax.legend(fontsize="x-small")
    ax.set_title("(c) normal form, $\\pm$ 1 s.e.", fontsize="small")
    ax = axes[3]
    entries = []
    for name in ("D", "D_r", "D_theta"):
        if name in fit:
            for est in fit.estimator.values:
                entries.append((f"{name} ({est})", float(fit[name].sel(estimator=est)),
                                float(fit[f"{name}_stderr"].sel(estimator=est)), "0.5"))
    for noise, est in rows:
        entries.append((f"$\\dot e_p$ NF {noise[:4]}. ({est})",
                        float(fit.entropy_production_normal_form.sel(noise=noise, estimator=est)),
                        float(fit.entropy_production_normal_form_stderr.sel(noise=noise,
                                                                            estimator=est)),
                        colours[noise]))
    if "entropy_production_sfi" in fit:
        entries.append(("$\\dot e_p$ SFI (linear)", float(fit.entropy_production_sfi),
                        float(fit.entropy_production_sfi_stderr), "k"))
    rows_y = np.arange(len(entries))
    ax.barh(rows_y, [e[1] for e in entries], xerr=[e[2] for e in entries],
            color=[e[3] for e in entries], alpha=0.6, capsize=2)
    ax.set_yticks(rows_y, [e[0] for e in entries], fontsize="x-small")
    ax.set_xscale("log")
    ax.set_xlabel(f"{units}")
    ax.set_title("(d) noise and entropy production", fontsize="small")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig
