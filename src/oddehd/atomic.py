"""Files replaced atomically: written beside their final name, then renamed.

No heavy imports: the Snakefile uses it (through :mod:`oddehd.provenance`) as well
as :mod:`oddehd.io`.
"""

from __future__ import annotations

import os
import tempfile


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def temporary_beside(path, suffix):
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
