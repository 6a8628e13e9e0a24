"""Reading users' flagellar waveform data into one labelled xarray Dataset.

Accepted inputs (see ``docs/waveform_formats.md``):

- MATLAB ``.mat`` with ``X``, ``Y`` and optionally ``Z``: numeric arrays of shape
  (n_points, n_frames), or 1xK cell arrays of them (the layout of the public
  human sperm data, where one cell holds data); ``frame_rate`` must be given.
- NetCDF ``.nc``: variables ``x``, ``y`` [, ``z``] on (``time``, ``point``), or
  ``tangent_angle`` on (``time``, ``s``) with ``s`` the normalised arclength.
- CSV ``.csv`` in long format: columns ``time, point, x, y[, z]`` or
  ``time, s, tangent_angle`` (one row per sample).

Every reader returns a Dataset with a ``time`` coordinate (seconds when the
frame rate is known) and checks it with :func:`validate_waveform` before
returning, so that bad data fail before any computation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..stochastic.trajectory import WaveformError, check_real, check_time, check_trajectory
from ..stochastic.trajectory import fail as _fail

#: Fewest frames accepted: the PCA and the phase-speed estimate need several beats' samples.
MIN_FRAMES = 8
#: Fewest samples along the flagellum.
MIN_POINTS = 4
#: Rounding allowed on the normalised arclength's range [0, 1].
S_TOLERANCE = 1e-9


class MissingVariableError(WaveformError):
    """A file without the variables a waveform needs."""


class WaveformWarning(UserWarning):
    """A waveform that can be used, but whose results need care (the reason says why)."""


def check_input_file(path):
    """Raise :class:`WaveformError` unless ``path`` is a regular file, saying what it is."""
    path = Path(path)
    if path.is_file():
        return path
    if path.is_dir():
        _fail(path, "is a directory, not a data file")
    if path.exists():
        _fail(path, "is not a regular file (a device, a pipe or a socket): give a data file")
    _fail(path, "no such file")


def validate_waveform(ds, path="waveform"):
    """Check a waveform Dataset; raise :class:`WaveformError` naming the problem.

    Returns
    -------
    str
        ``"centreline"`` or ``"tangent_angle"``.
    """
    if "tangent_angle" in ds:
        kind, names, dims = "tangent_angle", ["tangent_angle"], ("time", "s")
    elif "x" in ds and "y" in ds:
        kind, dims = "centreline", ("time", "point")
        names = [n for n in ("x", "y", "z") if n in ds]
    else:
        missing = "'tangent_angle', or 'x' and 'y'"
        raise MissingVariableError(f"{path}: missing variable: need {missing}; found "
                                   f"{sorted(ds.data_vars)}")
    for name in names:
        if set(ds[name].dims) != set(dims):
            _fail(path, f"variable '{name}' has dims {ds[name].dims}, expected {dims}")
        check_real(ds[name].values, f"variable '{name}'", path)
    n_time, n_along = ds.sizes["time"], ds.sizes[dims[1]]
    if n_time < MIN_FRAMES:
        _fail(path, f"too few frames: {n_time} (need at least {MIN_FRAMES})")
    if n_along < MIN_POINTS:
        _fail(path, f"too few points along the flagellum: {n_along} (need {MIN_POINTS})")
    check_time(ds["time"].values, path, ds["time"].attrs.get("units", ""))
    if kind == "tangent_angle":
        s = check_real(ds["s"].values, "arclength s", path)
        if not np.all(np.diff(s) > 0):
            _fail(path, "arclength s is not strictly increasing")
        if not (s[0] >= -S_TOLERANCE and s[-1] <= 1 + S_TOLERANCE):
            _fail(path, f"arclength s runs over [{s[0]:.4g}, {s[-1]:.4g}]: it must be the "
                        "normalised arclength, within [0, 1] (divide by the flagellum length)")
    return kind


def _centreline_dataset(arrays, time, attrs):
    length = {"units": "1", "long_name": "centreline coordinate"} | attrs.get("length", {})
    data = {k: (("time", "point"), np.asarray(v, float), dict(length)) for k, v in arrays.items()}
    n_points = next(iter(arrays.values())).shape[1]
    return xr.Dataset(
        data,
        coords={
            "time": ("time", np.asarray(time, float), attrs.get("time", {"units": "1"})),
            "point": ("point", np.arange(n_points), {"long_name": "index along the flagellum"}),
        },
    )


def _time_axis(n_frames, frame_rate):
    if frame_rate is None:
        return np.arange(n_frames, dtype=float), {"units": "1", "long_name": "frame index"}
    if not frame_rate > 0:
        raise WaveformError(f"frame_rate must be positive, got {frame_rate!r}")
    return np.arange(n_frames) / frame_rate, {"units": "s", "long_name": "time"}


def _read_mat(path, frame_rate, cell):
    from scipy.io import loadmat

    with open(path, "rb") as file:
        header = file.read(520)
    if header.startswith(b"MATLAB 7.3") or header[512:520] == b"\x89HDF\r\n\x1a\n":
        _fail(path, "a MATLAB v7.3 (HDF5) file, which is not supported: save it as v7 in "
                    "MATLAB (save(filename, 'X', 'Y', 'Z', '-v7')), or write the centreline "
                    "as NetCDF or CSV (docs/waveform_formats.md)")
    try:
        mat = loadmat(path)
    except Exception as err:  # scipy raises several types for corrupt files
        _fail(path, f"not a readable MATLAB file ({err})")
    arrays = {}
    for key in ("X", "Y", "Z"):
        if key not in mat:
            if key == "Z":
                continue
            _fail(path, f"missing variable '{key}' (found {sorted(k for k in mat if k[0] != '_')})")
        value = mat[key]
        if value.dtype == object:
            filled = [i for i, v in enumerate(value.ravel()) if np.size(v)]
            if cell is None:
                if len(filled) != 1:
                    _fail(path, f"'{key}' has data in cells {filled}; choose one with cell=")
                index = filled[0]
            else:
                index = cell
                if not 0 <= index < value.size or not np.size(value.ravel()[index]):
                    _fail(path, f"cell {index} of '{key}' is empty or out of range")
            value = value.ravel()[index]
        value = np.asarray(value)
        if value.ndim != 2:
            _fail(path, f"'{key}' must be 2-D (points x frames), got shape {value.shape}")
        arrays[key.lower()] = check_real(value, f"'{key}'", path).T.astype(float)
    shapes = {k: v.shape for k, v in arrays.items()}
    if len(set(shapes.values())) != 1:
        _fail(path, f"X, Y, Z shapes differ: {shapes}")
    time, time_attrs = _time_axis(arrays["x"].shape[0], frame_rate)
    return _centreline_dataset(arrays, time, {"time": time_attrs})


def _read_csv(path):
    import pandas as pd

    try:
        table = pd.read_csv(path)
    except Exception as err:
        _fail(path, f"not a readable CSV file ({err})")
    table.columns = [c.strip() for c in table.columns]
    if "tangent_angle" in table:
        index, names = "s", ["tangent_angle"]
    else:
        index, names = "point", [c for c in ("x", "y", "z") if c in table]
    required = {"time", index, *names} | ({"x", "y"} if index == "point" else set())
    if not required <= set(table.columns):
        _fail(path, f"missing columns {sorted(required - set(table.columns))} "
                    f"(found {list(table.columns)})")
    if table.duplicated(["time", index]).any():
        _fail(path, f"duplicate (time, {index}) rows")
    try:
        ds = table.set_index(["time", index])[names].to_xarray()
    except Exception as err:
        _fail(path, f"cannot arrange rows into a (time, {index}) grid ({err})")
    if ds.sizes["time"] * ds.sizes[index] != len(table):
        _fail(path, f"rows do not form a full (time, {index}) grid")
    return ds


def _read_netcdf(path):
    try:
        with xr.open_dataset(path, decode_timedelta=True) as ds:
            ds = ds.load()
    except Exception as err:
        _fail(path, f"not a readable NetCDF file ({err})")
    # CF times ("seconds since ...", or durations) -> seconds from the first frame.
    if "time" in ds.coords and ds["time"].dtype.kind in "mM" and ds.sizes["time"]:
        seconds = (ds["time"] - ds["time"][0]).values / np.timedelta64(1, "s")
        ds = ds.assign_coords(time=("time", seconds, {"units": "s", "long_name": "time"}))
    return ds


def load_waveform(path, frame_rate=None, cell=None):
    """Read a waveform file (MATLAB, NetCDF or CSV, by extension) and validate it.

    Parameters
    ----------
    path : str or pathlib.Path
    frame_rate : float, optional
        Frames per second; required for MATLAB files (which carry no time),
        ignored for NetCDF and CSV, which have a ``time`` coordinate.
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
            _fail(path, "MATLAB files carry no time axis: give frame_rate")
        ds = _read_mat(path, frame_rate, cell)
    elif suffix == ".nc":
        ds = _read_netcdf(path)
    elif suffix == ".csv":
        ds = _read_csv(path)
    else:
        _fail(path, f"unknown waveform format '{suffix}' (use .mat, .nc or .csv)")
    validate_waveform(ds, path)
    return ds


def is_trajectory_file(path):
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


def load_trajectory(path):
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
    ds = _read_netcdf(path)
    if "q" not in ds.data_vars:
        _fail(path, f"missing variable 'q' (found {sorted(ds.data_vars)})")
    q = ds["q"]
    if set(q.dims) != {"time", "mode"}:
        _fail(path, f"variable 'q' has dims {q.dims}, expected ('time', 'mode')")
    check_trajectory(q, path)
    return q.transpose("time", "mode")
