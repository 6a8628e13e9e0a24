"""Figures of the paper's checks: the elastic matrix (Fig. 3), the swimming formula
(Fig. 11) and the convergence study (Fig. 12).  Each function takes Datasets and
returns a Figure."""

from __future__ import annotations

import matplotlib
import matplotlib.ticker
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .axes import subplots, loglog_above_floor

__all__ = ["plot_fig3", "plot_fig11", "plot_fig12"]


def plot_fig3(matrix: xr.Dataset) -> Figure:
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


def plot_fig11(formula: xr.Dataset) -> Figure:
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


def plot_fig12(convergence: xr.Dataset) -> Figure:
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
