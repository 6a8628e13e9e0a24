"""Fig. 17: a cell's swimming in 3-D, predicted from its beat and measured from its path.
Takes the Dataset of :func:`oddehd.analysis.swimming_3d.swimming_3d_dataset` and returns
a Figure."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .axes import subplots

__all__ = ["plot_fig17", "aligned"]

_COLOURS = {"rft": "tab:blue", "rft_head": "tab:orange", "stokeslets_head": "tab:green"}


def aligned(path: np.ndarray) -> np.ndarray:
    """A path (time, 3) drawn in its own axes: from the origin, x along its net
    displacement, y along its largest spread across it (for comparing paths whose
    laboratory frames differ)."""
    p = np.asarray(path, dtype=float) - path[0]
    x = p[-1] / np.linalg.norm(p[-1])
    across = p - np.outer(p @ x, x)
    y = np.linalg.svd(across, full_matrices=False)[2][0]
    y -= (y @ x) * x
    y /= np.linalg.norm(y)
    return p @ np.stack([x, y, np.cross(x, y)], axis=1)


def plot_fig17(ds: xr.Dataset, note: str = "") -> Figure:
    """Fig. 17: (a, b) the measured and predicted junction paths, each in its own axes
    (:func:`aligned`), two projections; (c) net progress and beat-averaged path speed,
    (d) the roll rate about the head's axis, per model (bars: beat-to-beat band; thin
    lines: head size x0.8 to x1.2) against the measured (grey band, beat by beat)."""
    fig, axes = subplots(1, 4, figsize=(15.0, 3.6), layout="constrained")
    models = list(ds.model.values)
    measured = "measured_net_progress" in ds
    for ax, (c, label) in zip(axes[:2], ((1, "y"), (2, "z"))):
        if measured:
            path = aligned(ds.measured_position.values)
            ax.plot(path[:, 0], path[:, c], color="k", lw=1.2, label="measured")
        for m in models:
            path = aligned(ds.predicted_position.sel(model=m).values)
            ax.plot(path[:, 0], path[:, c], color=_COLOURS.get(m), lw=0.9, label=m)
        ax.set_xlabel("along the net displacement (µm)")
        ax.set_ylabel(f"across, {label} (µm)")
        ax.set_aspect("equal", adjustable="box")
    axes[0].set_title("(a) junction paths", fontsize="small")
    axes[1].set_title("(b) the other projection", fontsize="small")
    axes[0].legend(fontsize="x-small")
    scale = list(ds.head_scale.values)
    one = scale.index(1.0)
    x = np.arange(len(models))
    ax = axes[2]
    for k, (name, marker) in enumerate((("net_progress", "o"), ("path_speed", "s"))):
        values = ds[name].isel(head_scale=one).values
        err = np.array([values - ds[f"{name}_low"].values, ds[f"{name}_high"].values - values])
        ax.errorbar(x + 0.15 * (2 * k - 1), values, yerr=np.abs(err), fmt=marker, capsize=3,
                    color="C0" if k == 0 else "C3", label=name.replace("_", " "))
        ax.vlines(x + 0.15 * (2 * k - 1), ds[name].min("head_scale"),
                  ds[name].max("head_scale"), color="0.4", lw=0.6)
        if measured:
            ax.axhspan(float(ds[f"measured_{name}_low"]), float(ds[f"measured_{name}_high"]),
                       color="C0" if k == 0 else "C3", alpha=0.15, lw=0)
            ax.axhline(float(ds[f"measured_{name}"]), color="C0" if k == 0 else "C3", lw=0.8,
                       ls="--")
    ax.set_xticks(x, models, fontsize="small")
    ax.set_ylabel("µm/s")
    ax.set_title("(c) speeds (dashed, shaded: measured)", fontsize="small")
    ax.legend(fontsize="x-small")
    ax = axes[3]
    values = np.abs(ds.roll_rate.isel(head_scale=one).values)
    low, high = np.abs(ds.roll_rate_low.values), np.abs(ds.roll_rate_high.values)
    ax.errorbar(x, values, yerr=np.abs([values - np.minimum(low, high),
                                        np.maximum(low, high) - values]),
                fmt="o", capsize=3, color="C2")
    ax.vlines(x, np.abs(ds.roll_rate).min("head_scale"), np.abs(ds.roll_rate).max("head_scale"),
              color="0.4", lw=0.6)
    if measured:
        bounds = sorted(abs(float(ds[f"measured_roll_rate_{e}"])) for e in ("low", "high"))
        ax.axhspan(*bounds, color="C2", alpha=0.15, lw=0)
        ax.axhline(abs(float(ds.measured_roll_rate)), color="C2", lw=0.8, ls="--")
    ax.set_xticks(x, models, fontsize="small")
    ax.set_ylabel("|roll rate| (Hz)")
    ax.set_title("(d) roll about the head axis", fontsize="small")
    if note:
        fig.suptitle(note, fontsize="small")
    return fig
