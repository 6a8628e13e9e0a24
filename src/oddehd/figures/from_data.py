"""Figures of the modulus from a record alone: the public cell (Fig. 15) and one cell's
four records side by side (Fig. 16).  Each function takes Datasets and returns a
Figure."""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .axes import subplots

__all__ = ["plot_fig15", "plot_fig16"]


def plot_fig15(ds: xr.Dataset, note: str = "",
               bending_rigidity_pn_um2: tuple[float, float] | None = None) -> Figure:
    """Fig. 15: the odd-bending modulus of a flagellum from its record alone.

    (a) Im and Re kappa(nu_hat) in pN um^2 with their 95 % bands; (b) the same
    against the paper's assumed constants (Fig. 8) in the same units; (c) the odd
    peak's height with its interval, as a ratio to the modulus that a passive filament
    of a range of the flagellar bending rigidity has on as many links
    (its ``passive_modulus_per_rigidity``,
    :func:`oddehd.filament.elasticity.passive_bending_modulus`;
    ``bending_rigidity_pn_um2 = (low, high)``, default the dataset's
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
        low, high = sorted(bending_rigidity_pn_um2 or ())  # the stiff end is the high one
        # The peak's size (a wave travelling the other way turns it negative).
        sign = np.sign(float(ds.odd_peak_height)) or 1.0
        h = sign * float(ds.odd_peak_height)
        h_lo, h_hi = sorted(sign * float(ds[f"odd_peak_height_{end}"]) for end in ("low", "high"))
        # A rigidity B reads (n_links - 1) B as a modulus at the same discretisation: the
        # modulus of joint torques grows with n_links.
        n_links, passive = int(ds.attrs["n_links"]), ds.attrs["passive_modulus_per_rigidity"]
        for i, b in enumerate((passive * high, passive * low)):  # stiff end, then soft
            ax.errorbar([i], [h / b], yerr=[[(h - h_lo) / b], [(h_hi - h) / b]], fmt="o",
                        color="tab:red", capsize=4)
        ax.set_xticks([0, 1], [f"B = {high:,.0f} pN µm²\n(stiff end)",
                               f"B = {low:,.0f} pN µm²\n(soft end)"])
        ax.set_xlim(-0.6, 1.6)
        ax.axhline(1, color="0.6", lw=0.5)
        ax.set_yscale("log")
        ax.set_ylabel(f"odd peak / modulus of a passive filament\n"
                      f"of rigidity B ({passive:g} B at {n_links} links)")
        ax.set_title(f"(c) odd peak {h:.3g} [{h_lo:.3g}, {h_hi:.3g}] pN µm$^2$",
                     fontsize="small")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig


def plot_fig16(ds: xr.Dataset, note: str = "") -> Figure:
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
    styles: list[dict[str, Any]] = [dict(ls="none", marker=".", ms=3, color="0.5"),
                                    dict(color="tab:red", lw=1.2),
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
             f"{ds.odd_peak_per_joint.values[i]:.3g}",
             f"{ds.odd_peak_position.values[i]:.3f}",
             "yes" if ds.in_reference_band.values[i] else "no"]
            for i, name in enumerate(ds.sample.values)]
    table = ax.table(cellText=rows, colLabels=[
        "record", "frame", "length (µm)", "beat (Hz)", "tracking noise (µm)",
        "odd peak (pN µm²) [95 %]", "per joint", "at ν̂/2π", "in the reference's band"],
        loc="center", colWidths=[0.15, 0.07, 0.09, 0.08, 0.12, 0.2, 0.08, 0.07, 0.14])
    table.auto_set_font_size(False)
    table.set_fontsize(7.5)
    table.scale(1.0, 1.3)
    if note:
        fig.suptitle(note, fontsize="small")
    return fig
