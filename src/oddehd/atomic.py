"""Files replaced atomically: written beside their final name, then renamed.

No heavy imports: the Snakefile uses it (through :mod:`oddehd.provenance`) as well
as :mod:`oddehd.io`.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from .stopping import check_stop, temporary


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def temporary_beside(path: Path, suffix: str) -> str:
    """A fresh temporary file beside ``path``, after removing those a killed run left.

    It has the mode a new file gets under the umask (0644 under umask 022), not
    mkstemp's private 0600, since it becomes the output by renaming.
    """
    for stale in path.parent.glob(f".{path.name}.*{suffix}"):
        stale.unlink(missing_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.fchmod(fd, 0o666 & ~_umask())
    os.close(fd)
    return tmp


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike[str], suffix: str = ".tmp") -> Iterator[str]:
    """Write ``path`` atomically: the block writes the temporary file it is given (a
    path beside ``path``), which is renamed to ``path`` when the block ends, and removed
    if the block raises (anything: an error, Ctrl-C) or a stop was requested meanwhile
    (:func:`oddehd.stopping.check_stop`).  An interrupted run leaves no
    truncated file under the final name.  A failed write of the file itself
    (``OSError``, or the ``RuntimeError`` by which netCDF4 reports a full disk) comes out
    as :func:`write_error`: one line, a full disk named as such."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_beside(path, suffix)
    try:
        with temporary(tmp):
            yield tmp
        check_stop()  # the last safe point: a stop request lost in a dependency ends here
        os.replace(tmp, path)
    except (OSError, RuntimeError) as err:
        Path(tmp).unlink(missing_ok=True)
        raise write_error(path, err) from err
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


#: Free space below which a failed write is taken for a full disk (netCDF4 reports one
#: as "NetCDF: HDF error", without the errno), and below which an output is refused
#: before the computation.
MIN_FREE_BYTES = 16 * 2**20


def free_bytes(folder: str | os.PathLike[str]) -> int:
    """Bytes that an unprivileged process can still write in ``folder``'s file system."""
    stat = os.statvfs(folder)
    return stat.f_bavail * stat.f_frsize


def check_writable(path: str | os.PathLike[str], what: str = "output") -> None:
    """Raise :class:`OSError` naming ``what`` and ``path`` unless a file can be written
    there: not a directory, in an existing folder that accepts a new file (a probe file
    is created and removed), on a disk with :data:`MIN_FREE_BYTES` free.  For checking
    before a long computation, not after it."""
    path = Path(path)
    if path.is_dir():
        raise OSError(f"{what} {path}: is a directory; give a file name")
    if not path.parent.is_dir():
        raise OSError(f"{what} {path}: no folder {path.parent}")
    try:
        probe = temporary_beside(path, ".probe")
    except OSError as err:
        raise OSError(f"{what} {path}: cannot write in {path.parent} "
                      f"({err.strerror or err})") from None
    os.unlink(probe)
    free = free_bytes(path.parent)
    if free < MIN_FREE_BYTES:
        raise OSError(errno.ENOSPC, f"{what} {path}: no space left on device ({free} bytes "
                                    f"free in {path.parent})")


def write_error(path: str | os.PathLike[str], err: BaseException) -> OSError:
    """The one-line :class:`OSError` for a failed write of ``path``: a full disk named as
    such (errno ENOSPC, also when the writer reports it as something else)."""
    folder = Path(path).parent
    try:
        full = free_bytes(folder) < MIN_FREE_BYTES
    except OSError:
        full = False
    if getattr(err, "errno", None) == errno.ENOSPC or full:
        return OSError(errno.ENOSPC, f"{path}: no space left on device "
                                     f"(writing in {folder})")
    return OSError(getattr(err, "errno", None) or errno.EIO,
                   f"{path}: could not be written ({' '.join(str(err).split())})")
