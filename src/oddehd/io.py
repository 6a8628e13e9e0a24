"""Reading and writing the project's NetCDF files (kept out of the physics)."""

from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

from .atomic import temporary_beside


def write_netcdf(ds, path):
    """Write ``ds`` to ``path`` atomically (temporary file in the same folder, then rename).

    An interrupted run leaves no truncated file under the final name, and the
    next write removes the temporary it left.  Variables are zlib-compressed.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_beside(path, ".tmp")
    encoding = {name: {"zlib": True, "complevel": 4} for name in ds.data_vars
                if ds[name].dtype.kind in "fiu" and ds[name].ndim}
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_netcdf(path):
    """Load a NetCDF file fully into memory and close it.

    Raises
    ------
    OSError
        Naming the file, when it is missing or not readable NetCDF.
    """
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, ValueError, RuntimeError) as err:
        raise OSError(f"{path}: not a readable NetCDF file ({err}); delete it and rerun "
                      "the workflow to regenerate it") from err


def save_figure(fig, paths, dpi=200):
    """Save a matplotlib figure to each path atomically, with reproducible metadata.

    The layout (constrained layout, in figure coordinates) is computed once, by the
    PNG's save, and reused by the other formats: every draw would compute it again
    (about 40 % of a save).
    """
    engine = fig.get_layout_engine()
    try:
        for i, path in enumerate(sorted(map(Path, paths), key=lambda p: p.suffix != ".png")):
            if i == 1:
                fig.set_layout_engine("none")
            path.parent.mkdir(parents=True, exist_ok=True)
            fmt = path.suffix.lstrip(".")
            tmp = temporary_beside(path, f".tmp.{fmt}")
            try:
                # No dates or software stamps, so that reruns give identical files.
                meta = {"CreationDate": None} if fmt == "pdf" else {"Software": None}
                fig.savefig(tmp, format=fmt, metadata=meta, dpi=dpi)
                os.replace(tmp, path)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
    finally:
        fig.set_layout_engine(engine)
