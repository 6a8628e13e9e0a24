"""Reading users' flagellar waveform data into one labelled xarray Dataset.

Accepted inputs (see ``docs/waveform_formats.md``):

- MATLAB ``.mat`` with ``X``, ``Y`` and optionally ``Z``: numeric arrays of shape
  (n_points, n_frames), or 1xK cell arrays of them (the layout of the public
  human sperm data, where one cell holds data); ``frame_rate`` must be given.
- NetCDF ``.nc``: variables ``x``, ``y`` [, ``z``] on (``time``, ``point``), or
  ``tangent_angle`` on (``time``, ``s``) with ``s`` the normalised arclength.
- CSV ``.csv`` in long format: columns ``time, point, x, y[, z]`` or
  ``time, s, tangent_angle`` (one row per sample).

A centreline record may also carry the head's orientation in each frame, which
:mod:`oddehd.data.frames` uses to bring a laboratory-frame record into the cell's
frame: ``head_tangent``, ``head_normal`` [, ``head_binormal``] (unit vectors on
(``time``, ``component``), in the centreline's axes) and ``head_roll_angle`` (degrees
on ``time``: the angle of the head normal about the head tangent, right-handed, from
the laboratory z axis projected perpendicular to the tangent).  In MATLAB files the
vectors are (3, n_frames) arrays, and the upstream ``head_spin_angle`` (n_frames x 2,
its second column the unwrapped angle of the head binormal from z) is read as
``head_roll_angle = 270 - head_spin_angle[:, 1]`` (exact on every frame of the public
raw record, whose head vectors it was checked against).  ``sperm_timePointsAnalyzed``
(frame numbers) sets the time axis, so that lost frames are a gap.

Every reader returns a Dataset with a ``time`` coordinate (seconds when the
frame rate is known) and checks it with :func:`validate_waveform` before
returning, so that bad data fail before any computation.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from ..stochastic.trajectory import check_trajectory
from ..stochastic.trajectory import fail as _fail
from .formats import read_csv, read_mat, read_netcdf_waveform
from .waveform_checks import validate_waveform

__all__ = ["check_input_file", "load_waveform", "GIVE_FRAME_RATE", "is_trajectory_file",
           "load_trajectory"]


def check_input_file(path: str | os.PathLike[str]) -> Path:
    """Raise :class:`WaveformError` unless ``path`` is a regular file, saying what it is."""
    path = Path(path)
    if path.is_file():
        return path
    if path.is_dir():
        _fail(path, "is a directory, not a data file")
    if path.exists():
        _fail(path, "is not a regular file (a device, a pipe or a socket): give a data file")
    _fail(path, "no such file")


def load_waveform(path: str | os.PathLike[str], frame_rate: float | None = None,
                  cell: int | None = None) -> xr.Dataset:
    """Read a waveform file (MATLAB, NetCDF or CSV, by extension) and validate it.

    Parameters
    ----------
    path : str or pathlib.Path
    frame_rate : float, optional
        Frames per second; required for MATLAB files (which carry no time).  For
        NetCDF and CSV, whose ``time`` coordinate without a unit of seconds counts
        frames, it converts that to seconds (a time in seconds must agree with it).
    cell : int, optional
        Cell of a MATLAB cell array to use; needed only when several hold data.

    Returns
    -------
    xarray.Dataset
        ``x``, ``y`` [, ``z``] on (``time``, ``point``), or ``tangent_angle``
        on (``time``, ``s``).
    """
    path = check_input_file(path)
    suffix = path.suffix.lower()
    if suffix == ".mat":
        if frame_rate is None:
            _fail(path, f"MATLAB files carry no time axis: {GIVE_FRAME_RATE}")
        ds = read_mat(path, frame_rate, cell)
    elif suffix == ".nc":
        ds = _at_frame_rate(read_netcdf_waveform(path), frame_rate, path)
    elif suffix == ".csv":
        ds = _at_frame_rate(read_csv(path), frame_rate, path)
    else:
        _fail(path, f"unknown waveform format '{suffix}' (use .mat, .nc or .csv)")
    validate_waveform(ds, path)
    return ds


#: How to give the frame rate, in the command and in the library.
GIVE_FRAME_RATE = "give the frame rate (--frame-rate FPS; frame_rate= in the library)"


def _at_frame_rate(ds: xr.Dataset, frame_rate: float | None, path: object) -> xr.Dataset:
    """A time coordinate without a unit of seconds counts frames: ``frame_rate`` turns
    it into seconds.  One in seconds must agree with ``frame_rate`` (within 1 %)."""
    if frame_rate is None or "time" not in ds.coords or ds.sizes.get("time", 0) < 2:
        return ds
    if not (np.isfinite(frame_rate) and frame_rate > 0):
        _fail(path, f"the frame rate must be positive, got {frame_rate!r}")
    time = ds["time"]
    if time.attrs.get("units") == "s":
        step = float(np.median(np.diff(time.values)))
        if abs(step * frame_rate - 1) > 0.01:
            _fail(path, f"its time coordinate is in seconds with {1 / step:.6g} frames per "
                        f"second, and the frame rate given is {frame_rate:g}: leave the "
                        "frame rate out, or correct it")
        return ds
    seconds = np.asarray(time.values, dtype=float) / float(frame_rate)
    return ds.assign_coords(time=("time", seconds, {"units": "s", "long_name": "time"}))


def is_trajectory_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is a NetCDF file holding a ``q`` trajectory (such as the
    workflow's ``shape_basis.nc``) rather than a waveform."""
    path = Path(path)
    if path.suffix.lower() != ".nc" or not path.is_file():
        return False
    try:
        with xr.open_dataset(path) as ds:
            return "q" in ds.data_vars
    except Exception:  # unreadable: let the waveform reader name the problem
        return False


def load_trajectory(path: str | os.PathLike[str]) -> xr.DataArray:
    """Read the apparent coordinates ``q`` on (``time``, ``mode``) from a NetCDF file.

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    xarray.DataArray
        ``q`` with its ``time`` coordinate (uniform, increasing) and at least two
        modes, all values finite.

    Raises
    ------
    WaveformError
        Naming the file and what is wrong.
    """
    path = check_input_file(path)
    ds = read_netcdf_waveform(path)
    if "q" not in ds.data_vars:
        _fail(path, f"missing variable 'q' (found {sorted(map(str, ds.data_vars))})")
    q = ds["q"]
    if set(q.dims) != {"time", "mode"}:
        _fail(path, f"variable 'q' has dims {q.dims}, expected ('time', 'mode')")
    check_trajectory(q, path)
    return q.transpose("time", "mode")
