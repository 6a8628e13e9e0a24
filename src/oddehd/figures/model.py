"""Figures of the model: waveforms and the modulus (Figs 2, 4, 6-8), the hydrodynamic
models' moduli (Fig. 14) and the parameter sweeps.  Each function takes Datasets and
returns a Figure."""

from __future__ import annotations

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .axes import subplots

__all__ = ["plot_waveforms", "plot_modulus", "plot_model_figure", "plot_fig2", "plot_fig14",
           "MAX_SWEEP_PANELS", "plot_sweep"]


def plot_waveforms(ax: Axes, swimming: xr.Dataset) -> None:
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


def plot_modulus(ax: Axes, modulus: xr.Dataset, r: float) -> None:
    """Real (blue dashed) and imaginary (red dotted) odd-bending modulus at radius ``r``."""
    m = modulus.sel(r=r)
    x = modulus.nu_hat / (2 * np.pi)
    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.plot(x, m.modulus_real, "b--", label="Re $\\tilde\\kappa$")
    ax.plot(x, m.modulus_imag, "r:", lw=1.5, label="Im $\\tilde\\kappa$")
    ax.set_xlabel("$\\hat\\nu/2\\pi$")
    ax.set_title(f"$r={r:g}$")


def plot_model_figure(modulus: xr.Dataset, swimming: xr.Dataset, note: str = "") -> Figure:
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


def plot_fig2(basis: xr.Dataset, note: str = "") -> Figure:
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


def plot_fig14(sinusoidal: xr.Dataset, sperm: xr.Dataset) -> Figure:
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


#: Panels of the sweep summary at most (one per n_links, drag ratio and hydrodynamics).
MAX_SWEEP_PANELS = 6


def plot_sweep(sweep: xr.Dataset, title: str = "") -> Figure:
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
