"""The readers of each waveform format (MATLAB, CSV, NetCDF), each returning the
record as an xarray.Dataset of centrelines or tangent angles, checked by
:func:`oddehd.data.waveform_checks.validate_waveform` afterwards
(:func:`oddehd.data.loaders.load_waveform` picks the reader).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..errors import WaveformError
from ..stochastic.trajectory import check_real
from ..stochastic.trajectory import fail as _fail
from .waveform_checks import HEAD_VECTORS

__all__ = ["NETCDF_SIGNATURES", "read_mat", "read_csv", "read_netcdf_waveform"]


def _centreline_dataset(arrays: Mapping[str, np.ndarray], time: npt.ArrayLike,
                        attrs: Mapping[str, Any]) -> xr.Dataset:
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


def _time_axis(n_frames: int, frame_rate: float | None) -> tuple[np.ndarray, dict[str, str]]:
    if frame_rate is None:
        return np.arange(n_frames, dtype=float), {"units": "1", "long_name": "frame index"}
    if not frame_rate > 0:
        raise WaveformError(f"frame_rate must be positive, got {frame_rate!r}")
    return np.arange(n_frames) / frame_rate, {"units": "s", "long_name": "time"}


def read_mat(path: str | os.PathLike[str], frame_rate: float | None,
             cell: int | None) -> xr.Dataset:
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


def _mat_field(mat: Mapping[str, Any], key: str, cell: int | None,
               path: str | os.PathLike[str]) -> np.ndarray | None:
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


def read_csv(path: str | os.PathLike[str]) -> xr.Dataset:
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


def read_netcdf_waveform(path: str | os.PathLike[str]) -> xr.Dataset:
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
