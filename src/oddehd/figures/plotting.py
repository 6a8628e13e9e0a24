"""Figures of the paper.  Each function takes Datasets and returns a Figure."""

from __future__ import annotations

import matplotlib
import matplotlib.ticker
import numpy as np
from matplotlib.figure import Figure


def subplots(*args, figsize, layout="constrained", **kwargs):
    """``pyplot.subplots`` without pyplot: a Figure of its own, drawn by whichever
    backend its file format needs (no process-wide backend, no figure manager)."""
    fig = Figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(*args, **kwargs)


def plot_waveforms(ax, swimming):
    """Superposed centreline snapshots of a swimming filament (panel (a) of Figs 6-8)."""
    # The base's path is drawn dotted; for a clamped base it is a single point.
    n = swimming.sizes["snapshot_time"]
    colours = matplotlib.colormaps["viridis"](np.linspace(0.0, 1.0, n))
    for k in range(n):
        ax.plot(swimming.x_node[k], swimming.y_node[k], color=colours[k], lw=0.8)
    ax.plot(swimming.x, swimming.y, color="k", lw=0.8, ls=":", label="base")
    ax.plot(swimming.x[0], swimming.y[0], "ko", ms=3)
    ax.set_aspect("equal")
    ax.set_xlabel("$x/\\ell$")
    ax.set_ylabel("$y/\\ell$")


def plot_modulus(ax, modulus, r):
    """Real (blue dashed) and imaginary (red dotted) odd-bending modulus at radius ``r``."""
    m = modulus.sel(r=r)
    x = modulus.nu_hat / (2 * np.pi)
    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.plot(x, m.modulus_real, "b--", label="Re $\\tilde\\kappa$")
    ax.plot(x, m.modulus_imag, "r:", lw=1.5, label="Im $\\tilde\\kappa$")
    ax.set_xlabel("$\\hat\\nu/2\\pi$")
    ax.set_title(f"$r={r:g}$")


def plot_model_figure(modulus, swimming, note=""):
    """Figs 6-8: (a) swimming waveforms, then the modulus on each circle of ``modulus.r``.

    ``note`` (e.g. the data source) is written above the panels.
    """
    radii = modulus.r.values
    fig, axes = subplots(1, 1 + radii.size, figsize=(3.0 * (1.6 + radii.size), 3.0),
                             width_ratios=[1.6] + [1] * radii.size, layout="constrained")
    plot_waveforms(axes[0], swimming)
    axes[0].set_title("(a)")
    for ax, r, tag in zip(axes[1:], radii, "bcdefgh"):
        plot_modulus(ax, modulus, r)
        ax.set_title(f"({tag}) $r={r:g}$")
    axes[1].set_ylabel("odd-bending modulus")
    axes[1].legend(fontsize="small")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig


def plot_fig2(basis, note=""):
    """Fig. 2 (a, b): two leading PCA modes against arclength, and every frame in (q1, q2)."""
    fig, (ax_a, ax_b) = subplots(1, 2, figsize=(7.0, 3.2), layout="constrained")
    for mode, style in ((1, "b-"), (2, "r--")):
        w = basis.W.sel(mode=mode)
        ax_a.plot(basis.s, w / np.sqrt((w**2).sum()), style, label=f"mode {mode}")
    ax_a.axhline(0.0, color="0.7", lw=0.5)
    ax_a.set_xlabel("normalised arclength $s/\\ell$")
    ax_a.set_ylabel("PCA mode (unit norm)")
    ax_a.legend(fontsize="small")
    ax_a.set_title("(a)")
    q = basis.q
    ax_b.plot(q.sel(mode=1), q.sel(mode=2), "o", ms=2.5, mfc="none", color="tab:blue")
    phi = np.linspace(0.0, 2.0 * np.pi, 400)
    ax_b.plot(np.cos(phi), np.sin(phi), color="0.4", lw=1.0, label="mean orbit")
    ax_b.set_aspect("equal")
    ax_b.set_xlabel("$q_1$")
    ax_b.set_ylabel("$q_2$")
    ax_b.legend(fontsize="small", loc="upper right")
    ax_b.set_title("(b)")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig


def plot_fig5(trajectory, limit_cycle_radius):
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


def plot_fig9(noise):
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


def plot_fig10(multiplicative, additive):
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


def plot_fig3(matrix):
    """Fig. 3 with a real K: K, its symmetric and antisymmetric parts, |2-D transform|."""
    fig, axes = subplots(1, 4, figsize=(13.0, 3.2), layout="constrained")
    lim = float(np.abs(matrix.K).max())
    for ax, name, title in zip(axes, ("K", "K_even", "K_odd"),
                               ("(a) $K$", "(b) $K_e$ (reciprocal)", "(c) $K_o$ (non-reciprocal)")):
        im = ax.imshow(matrix[name], cmap="RdBu_r", vmin=-lim, vmax=lim)
        ax.set_title(title)
        ax.set_xlabel("$\\beta$")
        ax.set_ylabel("$\\alpha$")
    fig.colorbar(im, ax=axes[:3], shrink=0.8)
    nu = matrix.nu_s / (2 * np.pi)
    ax = axes[3]
    ax.pcolormesh(nu, nu, matrix.K_spectrum.T, cmap="magma", shading="auto")
    top = float(nu.max())
    ax.annotate("", xy=(0.8 * top, 0.8 * top), xytext=(0, 0),
                arrowprops={"arrowstyle": "->", "color": "c"})
    ax.annotate("", xy=(0.8 * top, -0.8 * top), xytext=(0, 0),
                arrowprops={"arrowstyle": "->", "color": "w"})
    ax.text(0.82 * top, 0.82 * top, "$\\nu$", color="c")
    ax.text(0.82 * top, -0.95 * top, "$\\hat\\nu$", color="w")
    ax.set_aspect("equal")
    ax.set_xlabel("$\\nu_s/2\\pi$")
    ax.set_ylabel("$\\nu_{s'}/2\\pi$")
    ax.set_title("(d) $|\\tilde K(\\nu_s, \\nu_{s'})|$")
    return fig


def plot_fig11(formula):
    """Swimming formula: simulated mean velocity against F_12 J as the cycle shrinks."""
    fig, (ax_a, ax_b) = subplots(1, 2, figsize=(7.6, 3.2), layout="constrained")
    r = formula.r
    sim = formula.velocity_sim.sel(component="v_x")
    pred = formula.velocity_formula.sel(component="v_x")
    ax_a.loglog(r, np.abs(sim), "o", mfc="none", label="free swimming")
    ax_a.loglog(r, np.abs(pred), "k-", label="$F_{12} J$ (Eq. M05d)")
    ax_a.set_xlabel("limit-cycle radius $r$")
    ax_a.set_ylabel("$|\\bar v_x|$")
    ax_a.legend(fontsize="small")
    ax_a.set_title("(a)")
    ax_b.semilogx(r, sim / pred, "o-")
    ax_b.axhline(1.0, color="0.5", lw=0.8)
    ax_b.set_xlabel("limit-cycle radius $r$")
    ax_b.set_ylabel("simulation / formula")
    ax_b.set_title("(b)")
    for ax in (ax_a, ax_b):
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    return fig


def plot_fig12(convergence):
    """Convergence of the modulus with n_links (fixed physical waveform) and phase samples.

    ``convergence`` maps a title to a Dataset of
    :func:`oddehd.analysis.verification.convergence_dataset`.
    """
    fig, axes = subplots(2, len(convergence), figsize=(4.2 * len(convergence), 6.4),
                             layout="constrained", squeeze=False)
    for col, (title, ds) in enumerate(convergence.items()):
        ax = axes[0, col]
        x = ds.nu_hat / (2 * np.pi)
        colours = matplotlib.colormaps["viridis"](np.linspace(0, 0.9, ds.sizes["n_links"]))
        for c, n in zip(colours, ds.n_links.values):
            ax.plot(x, ds.modulus_imag.sel(n_links=n) / n, ":", color=c, label=f"N={n}")
            ax.plot(x, ds.modulus_real.sel(n_links=n) / n, "--", color=c)
        ax.set_xlabel("$\\hat\\nu/2\\pi$")
        ax.set_ylabel("modulus / $n_{links}$  (Im dotted, Re dashed)")
        ax.set_title(title)
        ax.legend(fontsize="x-small")
        ax = axes[1, col]
        floor = ds.change_n_links.attrs["rounding_floor"]
        loglog_above_floor(ax, ds.change_n_links.n_links_changed, ds.change_n_links, "o-",
                           "vs $n_{links}$ (successive)", floor)
        loglog_above_floor(ax, ds.change_n_phase.n_phase_coarse, ds.change_n_phase, "s-",
                           "vs phase samples (to the finest)", floor)
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("$n_{links}$ or phase samples")
        ax.set_ylabel("relative change")
        ax.legend(fontsize="x-small")
    return fig


def loglog_above_floor(ax, x, y, fmt, label, floor):
    """``ax.loglog(x, y, fmt)`` with the values below ``floor`` (rounding, not data)
    drawn at the floor with an open downward triangle, and the floor as a dotted line;
    the legend gets one entry "<= floor, rounding" per axes."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    (line,) = ax.loglog(x, np.maximum(y, floor), fmt, label=label)
    low = y < floor
    if not low.any():
        return
    first = not any(other.get_gid() == "rounding_floor" for other in ax.get_lines())
    ax.loglog(x[low], np.full(low.sum(), floor), "v", ms=7, mfc="white",
              color=line.get_color(), label=f"$\\leq$ {floor:.0e}, rounding" if first else None)
    if first:
        ax.axhline(floor, color="0.6", lw=0.6, ls=":", gid="rounding_floor")


#: Panels of the sweep summary at most (one per n_links, drag ratio and hydrodynamics).
MAX_SWEEP_PANELS = 6


def plot_sweep(sweep, title=""):
    """Summary of a parameter sweep: where the modulus peaks, and how high, against the
    input wavenumber.

    Top row: the odd peak (solid, filled) and the even peak (dashed, open) positions
    nu_hat / 2 pi against nu / 2 pi, one colour per radius r, with the line
    nu_hat = nu; bottom row: the peak heights divided by Sp^4 (the same at every
    sperm number, so one curve stands for the whole sperm-number axis).  One column
    per n_links, drag ratio and hydrodynamic model (the first
    :data:`MAX_SWEEP_PANELS`).  A grid point whose modulus is NaN (fewer than
    ``min_phase_fraction`` of its phase samples inside the model) is a cross at the
    panel's foot, in its radius's colour.
    """
    combos = [(n, g, h) for n in sweep.n_links.values for g in sweep.drag_ratio.values
              for h in sweep.hydrodynamics.values]
    shown = combos[:MAX_SWEEP_PANELS]
    fig, axes = subplots(2, len(shown), figsize=(1.0 + 3.3 * len(shown), 5.6),
                         sharex=True, squeeze=False)
    nu = sweep.wavenumber_over_2pi.values
    sp4 = sweep.sperm_number ** 4
    colours = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, sweep.sizes["r"]))
    for col, (n, g, h) in enumerate(shown):
        ds = sweep.sel(n_links=n, drag_ratio=g, hydrodynamics=h)
        top, bottom = axes[0, col], axes[1, col]
        top.plot(nu, nu, ":", color="0.6", lw=1, label="$\\hat\\nu = \\nu$")
        for c, r in zip(colours, ds.r.values):
            at = ds.sel(r=r)
            top.plot(nu, at.odd_position, "-o", ms=3, color=c, label=f"odd, r={r:g}")
            top.plot(nu, at.even_position, "--o", ms=3, mfc="none", color=c,
                     label=f"even, r={r:g}")
            bottom.plot(nu, (at.odd_height / sp4).isel(sperm_number=0), "-o", ms=3,
                        color=c, label=f"odd, r={r:g}")
            bottom.plot(nu, (at.even_height / sp4).isel(sperm_number=0), "--o", ms=3,
                        mfc="none", color=c, label=f"even, r={r:g}")
            out = np.isnan(at.odd_position.values)
            for ax in (top, bottom):
                if out.any():
                    ax.plot(nu[out], np.full(out.sum(), 0.03), "x", ms=6, color=c,
                            transform=ax.get_xaxis_transform(), clip_on=False,
                            label=f"left out, r={r:g}")
        top.set_title(f"n_links = {n}, $\\xi_\\parallel/\\xi_\\perp$ = {g:g}, {h}",
                      fontsize="small")
        bottom.axhline(0.0, color="0.7", lw=0.5)
        bottom.set_xlabel("input wavenumber $\\nu/2\\pi$")
    axes[0, 0].set_ylabel("peak position $\\hat\\nu/2\\pi$")
    axes[1, 0].set_ylabel("peak height / Sp$^4$")
    axes[0, 0].legend(fontsize="xx-small")
    note = f" (first {len(shown)} of {len(combos)} panels)" if len(shown) < len(combos) else ""
    if title or note:
        fig.suptitle(title + note, fontsize="small")
    return fig


def plot_fig13(fit, note=""):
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
    y = np.arange(len(entries))
    ax.barh(y, [e[1] for e in entries], xerr=[e[2] for e in entries],
            color=[e[3] for e in entries], alpha=0.6, capsize=2)
    ax.set_yticks(y, [e[0] for e in entries], fontsize="x-small")
    ax.set_xscale("log")
    ax.set_xlabel(f"{units}")
    ax.set_title("(d) noise and entropy production", fontsize="small")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig


def plot_fig14(sinusoidal, sperm):
    """Fig. 14: the odd-bending modulus under each hydrodynamic model.

    (a, b) the sinusoid at r = 0 and on its limit cycle; (c) the human sperm model
    waveform on its limit cycle.  Real part dashed, imaginary part solid, a colour
    per model.  Datasets on (``hydrodynamics``, ``r``, ``nu_hat``).
    """
    panels = [(sinusoidal, float(r), f"({'ab'[k]}) sinusoid, $r/r_{{lc}}$ = "
               f"{float(r) / sinusoidal.attrs['limit_cycle_radius']:g}")
              for k, r in enumerate(sinusoidal.r.values[:2])]
    panels.append((sperm, float(sperm.r.values[0]), "(c) human sperm model, limit cycle"))
    fig, axes = subplots(1, len(panels), figsize=(4.0 * len(panels), 3.2),
                             layout="constrained")
    colours = matplotlib.colormaps["tab10"](np.arange(10))
    for ax, (ds, r, title) in zip(axes, panels):
        k = ds.nu_hat / (2 * np.pi)
        for i, name in enumerate(ds.hydrodynamics.values):
            m = ds.sel(hydrodynamics=name, r=r)
            ax.plot(k, m.modulus_imag, "-", color=colours[i], lw=1.1, label=f"{name}: Im")
            ax.plot(k, m.modulus_real, "--", color=colours[i], lw=1.0, label=f"{name}: Re")
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_xlabel("$\\hat\\nu / 2\\pi$")
        ax.set_title(title, fontsize="small")
    axes[0].set_ylabel("odd-bending modulus")
    axes[-1].legend(fontsize="xx-small", ncol=2)
    return fig


def plot_fig15(ds, note="", bending_rigidity_pn_um2=None):
    """Fig. 15: the odd-bending modulus of a flagellum from its record alone.

    (a) Im and Re kappa(nu_hat) in pN um^2 with their 95 % bands; (b) the same
    against the paper's assumed constants (Fig. 8) in the same units; (c) the odd
    peak's height with its interval, as a ratio to a range of the flagellar bending
    rigidity (``bending_rigidity_pn_um2 = (low, high)``, default the dataset's
    ``bending_rigidity_low_pn_um2``/``_high_`` attributes; panel omitted without
    one).  ``ds`` is :func:`oddehd.analysis.modulus_from_data.modulus_from_data`.
    """
    if bending_rigidity_pn_um2 is None and "bending_rigidity_low_pn_um2" in ds.attrs:
        bending_rigidity_pn_um2 = (ds.attrs["bending_rigidity_low_pn_um2"],
                                   ds.attrs["bending_rigidity_high_pn_um2"])
    n = 3 if bending_rigidity_pn_um2 is not None else 2
    fig, axes = subplots(1, n, figsize=(4.6 * n, 3.6), layout="constrained")
    k = ds.nu_hat.values / (2 * np.pi)
    ax = axes[0]
    for part, colour, label in (("imag", "tab:red", "Im (odd)"), ("real", "tab:blue", "Re (even)")):
        ax.fill_between(k, ds[f"modulus_{part}_low"], ds[f"modulus_{part}_high"],
                        color=colour, alpha=0.25, lw=0)
        ax.plot(k, ds[f"modulus_{part}"], color=colour, label=label)
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel(r"$\hat\nu / 2\pi$")
    ax.set_ylabel(r"$\kappa(\hat\nu)$ (pN µm$^2$)")
    ax.set_title(f"(a) fitted constants ({ds.attrs['noise']}, {ds.attrs['estimator']}), "
                 f"{ds.attrs['band_level']:.0%} bands", fontsize="small")
    ax.legend(fontsize="small")
    ax = axes[1]
    ax.fill_between(k, ds.modulus_imag_low, ds.modulus_imag_high, color="tab:red", alpha=0.25,
                    lw=0)
    ax.plot(k, ds.modulus_imag, color="tab:red", label="Im, fitted")
    ax.plot(k, ds.modulus_imag_paper, color="k", ls="--", label="Im, paper's constants")
    ax.plot(k, ds.modulus_real, color="tab:blue", label="Re, fitted")
    ax.plot(k, ds.modulus_real_paper, color="0.4", ls=":", label="Re, paper's constants")
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel(r"$\hat\nu / 2\pi$")
    ax.set_title("(b) against the paper's assumed constants (Fig. 8)", fontsize="small")
    ax.legend(fontsize="x-small")
    if n == 3:
        ax = axes[2]
        low, high = sorted(bending_rigidity_pn_um2)  # the stiff end is the high one
        # The peak's size (a wave travelling the other way turns it negative).
        sign = np.sign(float(ds.odd_peak_height)) or 1.0
        h = sign * float(ds.odd_peak_height)
        h_lo, h_hi = sorted(sign * float(ds[f"odd_peak_height_{end}"]) for end in ("low", "high"))
        for i, b in enumerate((high, low)):  # the stiff end of the range, then the soft
            ax.errorbar([i], [h / b], yerr=[[(h - h_lo) / b], [(h_hi - h) / b]], fmt="o",
                        color="tab:red", capsize=4)
        ax.set_xticks([0, 1], [f"B = {high:,.0f} pN µm²\n(stiff end)",
                               f"B = {low:,.0f} pN µm²\n(soft end)"])
        ax.set_xlim(-0.6, 1.6)
        ax.axhline(1, color="0.6", lw=0.5)
        ax.set_yscale("log")
        ax.set_ylabel("odd peak height / bending rigidity B")
        ax.set_title(f"(c) odd peak {h:.3g} [{h_lo:.3g}, {h_hi:.3g}] pN µm$^2$",
                     fontsize="small")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig


def plot_fig16(ds, note=""):
    """Fig. 16: (a) Im kappa of every record with its 95 % band, (b) the odd peaks with
    their intervals against the reference's band, (c) one frame raw, denoised and as
    the reference has it, and the table below.  ``ds`` is
    :func:`oddehd.figures.one_cell.one_cell_dataset`."""
    fig = subplots(figsize=(13.0, 6.4), layout="constrained")[0]
    fig.clear()
    grid = fig.add_gridspec(2, 3, height_ratios=[2.2, 1])
    k = ds.nu_hat.values / (2 * np.pi)
    colours = ["k", "tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange"]
    ax = fig.add_subplot(grid[0, 0])
    for i, name in enumerate(ds.sample.values):
        colour = colours[i % len(colours)]
        ax.fill_between(k, ds.modulus_imag_low[i], ds.modulus_imag_high[i], color=colour,
                        alpha=0.15, lw=0)
        ax.plot(k, ds.modulus_imag[i], color=colour, label=name, lw=1.2 if i else 1.8)
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlim(0, k.max())
    positive = k >= 0
    low = min(0.0, float(np.nanmin(ds.modulus_imag_low.values[:, positive])))
    high = max(0.0, float(np.nanmax(ds.modulus_imag_high.values[:, positive])))
    ax.set_ylim(low - 0.05 * (high - low), high + 0.05 * (high - low))
    ax.set_xlabel(r"$\hat\nu / 2\pi$")
    ax.set_ylabel(r"Im $\kappa(\hat\nu)$ (pN µm$^2$)")
    ax.set_title(f"(a) the odd part, {ds.attrs['band_level']:.0%} bands", fontsize="small")
    ax.legend(fontsize="x-small")
    ax = fig.add_subplot(grid[0, 1])
    ref = list(ds.sample.values).index(ds.attrs["reference"])
    h = ds.odd_peak_height.values
    ax.axhspan(ds.odd_peak_height_low[ref], ds.odd_peak_height_high[ref], color="0.85",
               label=f"{ds.attrs['reference']}'s interval")
    for i in range(ds.sizes["sample"]):
        ax.errorbar([i], [h[i]], yerr=[[h[i] - ds.odd_peak_height_low[i]],
                                       [ds.odd_peak_height_high[i] - h[i]]], fmt="o",
                    color=colours[i % len(colours)], capsize=4)
    ax.set_xticks(range(ds.sizes["sample"]), list(ds.sample.values), rotation=20,
                  fontsize="x-small")
    ax.set_ylabel("odd peak height (pN µm$^2$)")
    ax.set_title("(b) the odd peak of each record", fontsize="small")
    ax.legend(fontsize="x-small")
    ax = fig.add_subplot(grid[0, 2])
    styles = [dict(ls="none", marker=".", ms=3, color="0.5"), dict(color="tab:red", lw=1.2),
              dict(color="k", ls="--", lw=1.0)]
    for c, label in enumerate(ds.curve.values):
        ax.plot(ds.frame_x[c], ds.frame_y[c], label=label, **styles[c])
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("in the beat's plane (µm)")
    ax.set_title(f"(c) frame {ds.attrs['frame']}", fontsize="small")
    ax.legend(fontsize="x-small")
    ax = fig.add_subplot(grid[1, :])
    ax.axis("off")
    rows = [[name, f"{ds.frame_kind.values[i]}", f"{ds.flagellum_length.values[i]:.2f}",
             f"{ds.beat_frequency.values[i]:.3f}", f"{ds.tracking_noise.values[i]:.2g}",
             f"{h[i]:,.0f} [{ds.odd_peak_height_low.values[i]:,.0f}, "
             f"{ds.odd_peak_height_high.values[i]:,.0f}]",
             f"{ds.odd_peak_position.values[i]:.3f}",
             "yes" if ds.in_reference_band.values[i] else "no"]
            for i, name in enumerate(ds.sample.values)]
    table = ax.table(cellText=rows, colLabels=[
        "record", "frame", "length (µm)", "beat (Hz)", "tracking noise (µm)",
        "odd peak (pN µm²) [95 %]", "at ν̂/2π", "in the reference's band"], loc="center",
        colWidths=[0.16, 0.07, 0.1, 0.09, 0.13, 0.21, 0.08, 0.16])
    table.auto_set_font_size(False)
    table.set_fontsize(7.5)
    table.scale(1.0, 1.3)
    if note:
        fig.suptitle(note, fontsize="small")
    return fig
