"""Reuse of SFI's compiled parametric programs across the fits of one process.

SFI 2.0's parametric estimator (``SFI.inference.parametric_core.runner.ExactRuns``)
jit-compiles its per-chunk programs as closures over a runner, and every fit builds a
new runner, from a new PSF (``Basis.to_psf``): JAX retraces each fit, which is most of
a bootstrap replicate's cost (0.6 of 0.8 s on the CC0 record's 284 samples).  The
closures read only the runner's configuration (the model, dynamics, integrator,
substeps, instrument weight, jitters and switches); the data are their operands.

Here a basis hands out one PSF (:func:`shared_basis`), and inside :func:`shared` the
runners of equal configuration on such PSFs share one dictionary of jitted programs,
and one of chunk plans (the chunk sizes SFI measures by compiling a probe of each
program for its memory budget, keyed by the program and the data's geometry, not its
length; 6.7 s of the 40 s of ``--from-data`` on the public raw record): a fit of a
shape seen before runs the compiled program.  The results are bit for bit
those of separate programs (``tests/unit/stochastic/test_sfi_programs.py``, which also
checks that the sharing is active at the pinned SFI).  A runner with anything else in
its configuration (another PSF, an attribute of a type not listed) keeps its own
programs, as SFI made it, so a new kind of configuration in a later SFI turns the
sharing off rather than mixing programs; a later SFI whose closures read a runner's
data or per-fit state (``_STATE``) would need that list revisited, which the
bit-for-bit test would show.
"""

from __future__ import annotations

import contextlib
import functools
import threading
from collections.abc import Iterator
from typing import Any

#: Runner attributes that are data or per-fit state, not configuration.
_STATE = frozenset({"_coll", "_chunk_fn", "_chunk_plans", "_prep", "_cache_meta",
                    "_cache_data"})
_SCALARS = (type(None), bool, int, float, str)
_UNKNOWN = object()

_lock = threading.Lock()
_depth = 0
_original_init: Any = None
#: (jitted programs, chunk plans) by runner configuration.  Each entry's closures keep
#: their runner, hence its PSFs, alive: the PSF ids in the keys cannot be reused while
#: it exists.
_programs: dict = {}
#: ids of the PSFs handed out by shared bases (kept alive by their basis).
_shared_psfs: set[int] = set()


@functools.cache
def _shared_basis_class() -> Any:
    from SFI.statefunc.basis import Basis

    class SharedBasis(Basis):
        """A Basis whose ``to_psf()`` returns one PSF per argument set."""

        def to_psf(self, coeff_key: str = "coeff", drop_features: bool = True) -> Any:
            psfs = self.__dict__.setdefault("_psfs", {})
            key = (coeff_key, drop_features)
            if key not in psfs:
                psfs[key] = super().to_psf(coeff_key, drop_features)
                _shared_psfs.add(id(psfs[key]))
            return psfs[key]

    return SharedBasis


def shared_basis(basis: Any) -> Any:
    """``basis`` (an SFI ``Basis``) as one whose ``to_psf()`` always returns the same
    PSF, the model that :func:`shared` recognises; otherwise unchanged."""
    return _shared_basis_class()(basis.root)


def _config_key(runner: Any) -> tuple[Any, ...] | None:
    """Hashable configuration of ``runner``, or None if any of it is not understood."""
    def part(value: Any) -> Any:
        if isinstance(value, _SCALARS):
            return value
        if isinstance(value, tuple):
            parts = tuple(part(v) for v in value)
            return _UNKNOWN if any(p is _UNKNOWN for p in parts) else parts
        return ("psf", id(value)) if id(value) in _shared_psfs else _UNKNOWN

    key = tuple((name, part(value)) for name, value in sorted(vars(runner).items())
                if name not in _STATE)
    return None if any(p is _UNKNOWN for _, p in key) else key


def _sharing_init(self: Any, *args: Any, **kwargs: Any) -> None:
    _original_init(self, *args, **kwargs)
    key = (_config_key(self) if all(isinstance(getattr(self, name, None), dict)
                                    for name in ("_chunk_fn", "_chunk_plans")) else None)
    if key is not None:
        self._chunk_fn, self._chunk_plans = _programs.setdefault(key, ({}, {}))


@contextlib.contextmanager
def shared() -> Iterator[None]:
    """Within the block, SFI's parametric runners on shared PSFs of equal
    configuration use one set of compiled programs (re-entrant)."""
    global _depth, _original_init
    try:
        from SFI.inference.parametric_core.runner import ExactRuns
    except ImportError:  # another SFI layout: nothing to share
        yield
        return
    with _lock:
        if _depth == 0:
            _original_init = ExactRuns.__init__
            ExactRuns.__init__ = _sharing_init
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                ExactRuns.__init__ = _original_init
