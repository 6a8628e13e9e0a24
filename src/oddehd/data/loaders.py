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

from pathlib import Path

import numpy as np
import xarray as xr

from ..stochastic.trajectory import check_real, check_time, check_trajectory
from ..errors import WaveformError
from ..stochastic.trajectory import fail as _fail
from ..errors import MissingVariableError

#: Fewest frames accepted: the PCA and the phase-speed estimate need several beats' samples.
MIN_FRAMES = 8
#: Fewest samples along the flagellum.
MIN_POINTS = 4
#: Rounding allowed on the normalised arclength's range [0, 1].
S_TOLERANCE = 1e-9
#: The head's orientation vectors a centreline record may carry (on time, component).
HEAD_VECTORS = ("head_tangent", "head_normal", "head_binormal")
#: Departure from unit length or orthogonality allowed of the head vectors.
HEAD_VECTOR_TOLERANCE = 1e-3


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
    if kind == "centreline":
        _validate_head(ds, path)
    if kind == "tangent_angle":
        s = check_real(ds["s"].values, "arclength s", path)
        if not np.all(np.diff(s) > 0):
            _fail(path, "arclength s is not strictly increasing")
        if not (s[0] >= -S_TOLERANCE and s[-1] <= 1 + S_TOLERANCE):
            _fail(path, f"arclength s runs over [{s[0]:.4g}, {s[-1]:.4g}]: it must be the "
                        "normalised arclength, within [0, 1] (divide by the flagellum length)")
    return kind


def _validate_head(ds, path):
    """The head's orientation variables, where present: their dims, finite values, unit
    and orthogonal vectors (a tangent without a normal cannot give the roll)."""
    vectors = [k for k in HEAD_VECTORS if k in ds]
    for name in vectors:
        if set(ds[name].dims) != {"time", "component"} or ds.sizes["component"] != 3:
            _fail(path, f"variable '{name}' must be on ('time', 'component') with 3 "
                        f"components, got dims {ds[name].dims}")
        v = check_real(ds[name].transpose("time", "component").values, f"variable '{name}'",
                       path)
        worst = float(np.abs(np.linalg.norm(v, axis=1) - 1).max())
        if worst > HEAD_VECTOR_TOLERANCE:
            _fail(path, f"variable '{name}' is not a unit vector in every frame (length off "
                        f"by up to {worst:.3g})")
    if vectors and "head_tangent" not in vectors:
        _fail(path, f"{vectors} without 'head_tangent': the head's axis is needed with them")
    if "head_normal" in vectors:
        t, n = (ds[k].transpose("time", "component").values for k in HEAD_VECTORS[:2])
        worst = float(np.abs(np.sum(t * n, axis=1)).max())
        if worst > HEAD_VECTOR_TOLERANCE:
            _fail(path, f"'head_tangent' and 'head_normal' are not orthogonal (cosine up to "
                        f"{worst:.3g})")
    if "head_roll_angle" in ds:
        if ds["head_roll_angle"].dims != ("time",):
            _fail(path, f"variable 'head_roll_angle' must be on ('time',), got "
                        f"{ds['head_roll_angle'].dims}")
        check_real(ds["head_roll_angle"].values, "variable 'head_roll_angle'", path)
        if ds["head_roll_angle"].attrs.get("units", "degree") not in ("degree", "degrees",
                                                                       "deg"):
            _fail(path, "variable 'head_roll_angle' must be in degrees (units 'degree')")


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
    n_frames = arrays["x"].shape[0]
    frames = _mat_field(mat, "sperm_timePointsAnalyzed", cell, path)
    time, time_attrs = _time_axis(n_frames, frame_rate)
    if frames is not None:
        frames = check_real(np.ravel(frames), "'sperm_timePointsAnalyzed'", path)
        if frames.size != n_frames:
            _fail(path, f"'sperm_timePointsAnalyzed' has {frames.size} frame numbers for "
                        f"{n_frames} frames")
        time = (frames - frames[0]) / frame_rate
    ds = _centreline_dataset(arrays, time, {"time": time_attrs})
    for name in HEAD_VECTORS:
        value = _mat_field(mat, name, cell, path)
        if value is not None:
            value = np.asarray(value, dtype=float)
            if value.shape != (3, n_frames):
                _fail(path, f"'{name}' must be 3 x {n_frames} (a unit vector per frame), got "
                            f"shape {value.shape}")
            ds[name] = (("time", "component"), value.T, {
                "units": "1", "long_name": name.replace("_", " ") + " (unit vector)"})
    spin = _mat_field(mat, "head_spin_angle", cell, path)
    if spin is not None:
        spin = np.asarray(spin, dtype=float)
        if spin.shape != (n_frames, 2):
            _fail(path, f"'head_spin_angle' must be {n_frames} x 2 (folded and unwrapped "
                        f"angles, degrees), got shape {spin.shape}")
        ds["head_roll_angle"] = ("time", 270.0 - spin[:, 1], {
            "units": "degree", "long_name": "roll of the head normal about the head tangent "
            "from the laboratory z axis (270 deg - upstream head_spin_angle[:, 1])"})
    if "component" in ds.dims:
        ds = ds.assign_coords(component=("component", ["x", "y", "z"]))
    return ds


def _mat_field(mat, key, cell, path):
    """An optional variable of a MATLAB file (the same cell as the centreline in a cell
    array), or None."""
    if key not in mat:
        return None
    value = mat[key]
    if value.dtype == object:
        filled = [i for i, v in enumerate(value.ravel()) if np.size(v)]
        index = cell if cell is not None else (filled[0] if len(filled) == 1 else None)
        if index is None:
            _fail(path, f"'{key}' has data in cells {filled}; choose one with cell=")
        if not 0 <= index < value.size or not np.size(value.ravel()[index]):
            return None
        value = value.ravel()[index]
    return np.asarray(value)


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


#: The first bytes of a NetCDF file: classic, 64-bit offset, 64-bit data, or HDF5.
NETCDF_SIGNATURES = (b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n")


def _read_netcdf(path):
    with open(path, "rb") as f:
        head = f.read(8)
    if not head:
        _fail(path, "the file is empty (0 bytes), not a NetCDF file")
    if not head.startswith(NETCDF_SIGNATURES):
        _fail(path, "not a NetCDF file (it begins with neither the NetCDF nor the HDF5 "
                    "signature)")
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
        ds = _read_mat(path, frame_rate, cell)
    elif suffix == ".nc":
        ds = _at_frame_rate(_read_netcdf(path), frame_rate, path)
    elif suffix == ".csv":
        ds = _at_frame_rate(_read_csv(path), frame_rate, path)
    else:
        _fail(path, f"unknown waveform format '{suffix}' (use .mat, .nc or .csv)")
    validate_waveform(ds, path)
    return ds


#: How to give the frame rate, in the command and in the library.
GIVE_FRAME_RATE = "give the frame rate (--frame-rate FPS; frame_rate= in the library)"


def _at_frame_rate(ds, frame_rate, path):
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
