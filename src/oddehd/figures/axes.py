"""Shared pieces of the figures: a Figure without pyplot, log-log curves above a floor."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

__all__ = ["subplots", "loglog_above_floor"]


def subplots(*args: int, figsize: tuple[float, float], layout: Any = "constrained",
             **kwargs: Any) -> tuple[Figure, Any]:
    """``pyplot.subplots`` without pyplot: a Figure of its own, drawn by whichever
    backend its file format needs (no process-wide backend, no figure manager)."""
    fig = Figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(*args, **kwargs)


def loglog_above_floor(ax: Axes, x: npt.ArrayLike, y: npt.ArrayLike, fmt: str, label: str,
                       floor: float) -> None:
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
