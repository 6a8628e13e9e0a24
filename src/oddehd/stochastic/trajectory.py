"""Checks of a trajectory q(t) and of a record's time axis: one error type, one limit each.

Every bad waveform or trajectory, from a file (:mod:`oddehd.data.loaders`) or handed to
the noise fit (:mod:`oddehd.stochastic.inference`), raises :class:`WaveformError` with
its source and the reason, in one line.
"""

from __future__ import annotations

from typing import NoReturn

import numpy as np
import numpy.typing as npt
import xarray as xr
from ..errors import WaveformError

__all__ = ["MIN_SAMPLES", "MAX_GAP", "UNIFORM_RTOL", "MAX_DROPPED", "fail", "check_real",
           "check_time", "check_trajectory"]

#: Fewest samples of a q(t) trajectory for the noise fit.
MIN_SAMPLES = 16
#: A frame interval longer than this many times the median one is a gap in the record.
MAX_GAP = 1.5
#: Relative spread of the frame intervals that still counts as uniform sampling.
UNIFORM_RTOL = 1e-6
#: Largest fraction of a trajectory's frames that may be NaN (dropped frames).
MAX_DROPPED = 0.2


def fail(source: object, message: str,
         error: type[Exception] = WaveformError) -> NoReturn:
    """Raise ``error`` with ``"<source>: <message>"`` on one line (the messages of the
    underlying readers can span several)."""
    raise error(" ".join(f"{source}: {message}".split()))


def check_real(values: npt.ArrayLike, what: str, source: object) -> np.ndarray:
    """``values`` if they are real numbers, all finite; else a :class:`WaveformError`."""
    values = np.asarray(values)
    if values.dtype.kind not in "iuf":
        fail(source, f"{what} is not real numbers (dtype {values.dtype})")
    if not np.all(np.isfinite(values)):
        bad = int(np.sum(~np.isfinite(values)))
        fail(source, f"{what} has {bad} NaN or infinite values")
    return values


def check_time(time: npt.ArrayLike, source: object, units: str = "",
               uniform: bool = False) -> np.ndarray:
    """Check a record's time axis: finite, strictly increasing, no gap (an interval over
    :data:`MAX_GAP` times the median one: lost frames, or two records joined; the phase
    speed and the noise fit assume an unbroken record) and, with ``uniform``, a fixed
    interval (:data:`UNIFORM_RTOL`; the noise fit needs one).  Returns ``time``."""
    time = check_real(time, "time", source).astype(float)
    steps = np.diff(time)
    if not np.all(steps > 0):
        fail(source, "time is not strictly increasing")
    median = float(np.median(steps))
    i = int(np.argmax(steps))
    unit = f" {units}" if units and units != "1" else ""
    if steps[i] > MAX_GAP * median:
        fail(source, f"the record has a gap in time: {steps[i]:.4g}{unit} between t = "
                     f"{time[i]:.6g} and {time[i + 1]:.6g}{unit}, {steps[i] / median:.3g} "
                     f"times the median frame interval {median:.4g}{unit}; split the record "
                     "at the gap, or give the part without it")
    if uniform and not np.allclose(steps, steps.mean(), rtol=UNIFORM_RTOL, atol=0):
        fail(source, f"time is not uniformly sampled: frame intervals from {steps.min():.6g} "
                     f"to {steps.max():.6g}{unit} (the noise fit needs a fixed interval; "
                     "resample the record)")
    return time


def check_trajectory(q: xr.DataArray, source: object = "q") -> tuple[np.ndarray, float]:
    """The (q1, q2) samples and the sampling interval of a trajectory.

    Parameters
    ----------
    q : xarray.DataArray
        Apparent coordinates on (``time``, ``mode``) with a ``time`` coordinate: at least
        two modes and :data:`MIN_SAMPLES` samples, finite but for whole frames that are
        NaN (frames a tracker failed on, :data:`MAX_DROPPED` of them at most: the fit
        leaves out the increments that touch them), uniformly sampled.
    source : str
        What ``q`` is (a file name), for the messages.

    Returns
    -------
    (numpy.ndarray, float)
        The samples of the first two modes, (time, 2), and the interval.

    Raises
    ------
    WaveformError
    """
    if not isinstance(q, xr.DataArray) or set(q.dims) != {"time", "mode"}:
        fail(source, f"q must have dims ('time', 'mode'), got {getattr(q, 'dims', type(q))}")
    if "time" not in q.coords:
        fail(source, "'q' has no 'time' coordinate")
    if q.sizes["mode"] < 2:
        fail(source, f"'q' has {q.sizes['mode']} mode; need the two modes of the (q1, q2) "
                     "plane")
    if q.sizes["time"] < MIN_SAMPLES:
        fail(source, f"too few samples: {q.sizes['time']} (need at least {MIN_SAMPLES})")
    x = q.transpose("time", "mode").isel(mode=[0, 1]).values.astype(float)
    dropped = np.all(np.isnan(x), axis=1)
    if dropped.mean() > MAX_DROPPED:
        fail(source, f"{int(dropped.sum())} of {x.shape[0]} frames are NaN (dropped): more "
                     f"than {MAX_DROPPED:.0%}")
    check_real(q.transpose("time", "mode").values[~dropped], "variable 'q'", source)
    time = check_time(q["time"].values, source, q["time"].attrs.get("units", ""), uniform=True)
    if not np.ptp(x[~dropped], axis=0).max() > 0:
        fail(source, "q does not change in time: no beat to fit")
    return x, float(np.diff(time).mean())
