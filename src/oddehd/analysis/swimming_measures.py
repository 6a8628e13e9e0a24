"""The measures of a swim, the same for a prediction and for a record's path: the net
progress (the distance from the first to the last position over the time), the
beat-averaged path speed (the path's moving mean over one beat's frames, its length
over its time) and the roll rate about the head's axis (the slope of the roll angle),
each also beat by beat; and the path and roll of a laboratory-frame record."""

from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["BAND_LEVEL", "MEASURES", "path_measures", "beat_measures", "measured_swimming",
           "measures", "band_half_width"]

#: The bands' level.
BAND_LEVEL = 0.95

def path_measures(times: np.ndarray, positions: np.ndarray,
                  window: int) -> tuple[float, float]:
    """(net progress, beat-averaged path speed) of a path sampled at frames."""
    t, p = np.asarray(times, float), np.asarray(positions, float)
    net = float(np.linalg.norm(p[-1] - p[0]) / (t[-1] - t[0]))
    kernel = np.ones(window) / window
    mean = np.stack([np.convolve(p[:, c], kernel, mode="valid") for c in range(3)], axis=1)
    tm = np.convolve(t, kernel, mode="valid")
    speed = float(np.linalg.norm(np.diff(mean, axis=0), axis=1).sum() / (tm[-1] - tm[0]))
    return net, speed


def beat_measures(times: np.ndarray, positions: np.ndarray, roll_angle: np.ndarray,
                  beat_frequency_hz: float, window: int) -> dict[str, np.ndarray]:
    """Net progress, path speed and roll rate of each whole beat (beats from the first
    frame, at the beat frequency; positions and angles interpolated linearly between
    frames).  ``roll_angle`` in radians, unwrapped."""
    t = np.asarray(times, float)
    period = 1.0 / abs(beat_frequency_hz)
    edges = t[0] + period * np.arange(int((t[-1] - t[0]) / period) + 1)
    at = np.stack([np.interp(edges, t, positions[:, c]) for c in range(3)], axis=1)
    kernel = np.ones(window) / window
    mean = np.stack([np.convolve(positions[:, c], kernel, mode="valid") for c in range(3)],
                    axis=1)
    tm = np.convolve(t, kernel, mode="valid")
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(mean, axis=0), axis=1))])
    arc_at = np.interp(edges, tm, arc, left=np.nan, right=np.nan)
    roll_at = np.interp(edges, t, roll_angle)
    return {"net_progress": np.linalg.norm(np.diff(at, axis=0), axis=1) / period,
            "path_speed": np.diff(arc_at) / period,
            "roll_rate": np.diff(roll_at) / period / (2 * np.pi)}


def measured_swimming(lab: xr.Dataset) -> xr.Dataset:
    """The junction's path and the head's roll of a laboratory-frame record.

    The roll is the record's ``head_roll_angle`` (degrees, unwrapped), or, for a record
    with head vectors, the rotation of ``head_normal`` about ``head_tangent``.
    """
    t = np.asarray(lab.time.values, dtype=float)
    position = np.stack([lab[k].isel(point=0).values for k in "xyz"], axis=1)
    if "head_roll_angle" in lab:
        roll = np.unwrap(np.radians(lab.head_roll_angle.values))
    elif "head_normal" in lab and "head_tangent" in lab:
        tangent = lab.head_tangent.transpose("time", "component").values
        normal = lab.head_normal.transpose("time", "component").values
        steps = [np.arctan2(np.dot(np.cross(a, b), axis), np.dot(a, b))
                 for a, b, axis in zip(normal[:-1], normal[1:], tangent[:-1])]
        roll = np.concatenate([[0.0], np.cumsum(steps)])
    else:
        roll = np.full(t.size, np.nan)
    return xr.Dataset(
        {"position": (("time", "space"), position,
                      {"long_name": "measured position of the junction", "units": "um"}),
         "roll_angle": ("time", roll, {"long_name": "measured roll about the head axis",
                                       "units": "rad"})},
        coords={"time": ("time", t, {"units": "s", "long_name": "time"}),
                "space": ("space", ["x", "y", "z"])})


MEASURES = {"net_progress": ("net progress (first to last position over the time)",
                             "um s-1"),
            "path_speed": ("beat-averaged path speed", "um s-1"),
            "roll_rate": ("roll rate about the head axis", "Hz")}


def measures(path: xr.Dataset, window: int) -> dict[str, float]:
    """Net progress, path speed and roll rate of a path (``position`` and ``roll_angle`` on
    ``time``), the moving mean over ``window`` frames."""
    t, p, roll = path.time.values, path.position.values, path.roll_angle.values
    net, speed = path_measures(t, p, window)
    rate = (float(np.polyfit(t, roll, 1)[0] / (2 * np.pi)) if np.isfinite(roll).all()
            else np.nan)
    return {"net_progress": net, "path_speed": speed, "roll_rate": rate}


def band_half_width(values: np.ndarray) -> float:
    """Half-width of the 95 % band of a mean of ``values`` (NaN left out): Student's t
    with ``n - 1`` degrees of freedom times the standard error (a few blocks of a record
    are few samples: t = 3.18 for four)."""
    from scipy.stats import t as student

    values = values[np.isfinite(values)]
    if values.size < 2:
        return np.nan
    quantile = float(student.ppf(0.5 + BAND_LEVEL / 2, values.size - 1))
    return quantile * float(np.std(values, ddof=1)) / np.sqrt(values.size)
