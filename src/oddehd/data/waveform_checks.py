"""What a waveform record must satisfy before the pipeline reads it: enough frames and
points, finite values, a monotonic arclength, and (for a laboratory-frame record) an
orthonormal head frame.  Every failure is one :class:`oddehd.errors.WaveformError`
naming the file and the variable.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..errors import MissingVariableError
from ..stochastic.trajectory import check_real, check_time
from ..stochastic.trajectory import fail as _fail

__all__ = ["MIN_FRAMES", "MIN_POINTS", "S_TOLERANCE", "HEAD_VECTORS", "HEAD_VECTOR_TOLERANCE",
           "validate_waveform"]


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


def validate_waveform(ds: xr.Dataset, path: object = "waveform") -> str:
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
                                   f"{sorted(map(str, ds.data_vars))}")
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


def _validate_head(ds: xr.Dataset, path: object) -> None:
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
