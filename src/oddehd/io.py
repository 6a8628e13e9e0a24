"""Reading and writing the project's NetCDF files (kept out of the physics)."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import xarray as xr

from .atomic import atomic_write
from .errors import UnreadableFileError

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike[str]) -> None:
    """Write ``ds`` to ``path`` atomically (temporary file in the same folder, then rename).

    An interrupted run leaves no truncated file under the final name, and the
    next write removes the temporary it left.  Variables are zlib-compressed.
    """
    encoding = {name: {"zlib": True, "complevel": 4} for name in ds.data_vars
                if ds[name].dtype.kind in "fiu" and ds[name].ndim}
    with atomic_write(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)


def read_netcdf(path: str | os.PathLike[str]) -> xr.Dataset:
    """Load a NetCDF file fully into memory and close it.

    Raises
    ------
    UnreadableFileError
        Naming the file, when it is missing or not readable NetCDF.
    """
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, ValueError, RuntimeError) as err:
        raise UnreadableFileError(path, err) from err


def save_figure(fig: Figure, paths: Iterable[str | os.PathLike[str]], dpi: int = 200) -> None:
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
            fmt = path.suffix.lstrip(".")
            # No dates or software stamps, so that reruns give identical files.
            meta = {"CreationDate": None} if fmt == "pdf" else {"Software": None}
            with atomic_write(path, f".tmp.{fmt}") as tmp:
                fig.savefig(tmp, format=fmt, metadata=meta, dpi=dpi)
    finally:
        fig.set_layout_engine(engine)
