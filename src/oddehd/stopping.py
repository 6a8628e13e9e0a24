"""Stop requests (SIGINT, SIGTERM) that no dependency can swallow.

Within :func:`stop_on_signals`, a signal is first *recorded*, then raised as
:class:`Stopped` from the handler so that plain Python code unwinds at once.  The
raise alone is not enough: a handler runs wherever the interpreter happens to be,
and when that is inside a dependency's callback (JAX's ``_xla_gc_callback``, which
runs at every garbage collection) the exception is printed as "Exception ignored"
with a traceback, and lost; raised into native code that called Python back (a
nanobind callback of ``jaxlib``), it aborts the process; raised into an import, it
leaves a library half-initialised.  So the handler only records the request where it
sees a callback or an import on the stack, or where such a library is loaded
(:data:`CALLBACK_LIBRARIES`), and the record is checked at safe points
(:func:`check_stop`: between fits, bootstrap replicates, simulation chunks) and, last,
by :func:`oddehd.atomic.atomic_write` before a finished file is renamed into place,
so that a requested stop never ends in an output and status 0.  A watchdog ends a
run that reaches no safe point within :data:`GRACE_SECONDS` the same way.

No imports beyond the standard library: every layer may use it.
"""

from __future__ import annotations

import contextlib
import gc
import os
import signal
import sys
import threading
import types
from collections.abc import Callable, Iterator
from typing import Protocol


class Flag(Protocol):
    """A stop flag: ``flag[0] = 1`` (a list, or the int64 array a compiled loop polls)."""

    def __setitem__(self, index: int, value: int, /) -> None: ...


__all__ = ["Stopped", "check_stop", "signalled", "stop_on_signals", "stop_requested",
           "stopped_status", "temporary"]

#: Signals received within :func:`stop_on_signals` (the first one is reported).
_requested: list[int] = []
#: Flags that a request sets (:func:`signalled`).
_flags: list[Flag] = []
#: Temporary files being written (:func:`temporary`), removed by the watchdog.
_temporaries: set[str] = set()
#: How the innermost block says that it stopped (``say(signal name)``).
_say: list[Callable[[str], None]] = []
#: Seconds a recorded request may wait for a safe point before the watchdog ends the
#: process (one SFI fit step can take several seconds).
GRACE_SECONDS = 2.0
#: Libraries that call Python back from native code: once one is loaded, the handler
#: only records the request.  An exception raised into a nanobind callback of
#: ``jaxlib`` aborts the process ("terminate called after throwing an instance of
#: 'nanobind::python_error'", or a segmentation fault: seen 2 in 100 signals under load).
CALLBACK_LIBRARIES = ("jaxlib",)


class Stopped(BaseException):
    """SIGINT or SIGTERM arrived: the run stops where it is, writing nothing more.

    A ``BaseException``, like ``KeyboardInterrupt``, so that no ``except Exception``
    swallows it; the atomic writers remove their temporary file on the way out.
    """

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        super().__init__(signal.Signals(self.signum).name)


def _unsafe_to_raise(frame: types.FrameType | None) -> bool:
    """Whether ``frame`` runs where an exception must not be raised: inside a
    garbage-collection callback or a finaliser, where it is printed as "Exception
    ignored" (a traceback) and lost, or inside an import.  An import stopped half-way
    leaves a library half-initialised, whose native part can then abort the
    interpreter's teardown (1 of 300 commands signalled while importing: "Fatal Python
    error: PyThreadState_Get ... finalizing"), and the import system's lock callbacks
    print the exception as ignored (2 of 300)."""
    callbacks = {getattr(cb, "__code__", None) for cb in gc.callbacks}
    while frame is not None:
        code = frame.f_code
        if (code in callbacks or code.co_name == "__del__"
                or code.co_filename.startswith("<frozen importlib")):
            return True
        frame = frame.f_back
    return False


def _request(signum: int, frame: types.FrameType | None) -> None:
    _requested.append(int(signum))
    for flag in _flags:
        flag[0] = 1
    if not (any(lib in sys.modules for lib in CALLBACK_LIBRARIES) or _unsafe_to_raise(frame)):
        raise Stopped(signum)
    if len(_requested) == 1:  # the next safe point raises it, or the watchdog ends it
        watchdog = threading.Timer(GRACE_SECONDS, _hard_stop, args=(signum, _say[-1]))
        watchdog.daemon = True
        watchdog.start()


def _hard_stop(signum: int, say: Callable[[str], None]) -> None:
    """No safe point within :data:`GRACE_SECONDS` of the request: end the process
    here, as the unwinding would have (nothing renamed into place, the temporary
    files removed, one line said)."""
    if not _requested:  # the block has unwound meanwhile
        return
    for tmp in list(_temporaries):
        with contextlib.suppress(OSError):
            os.unlink(tmp)
    name, status = stopped_status(Stopped(signum))
    with contextlib.suppress(Exception):
        say(name)
    os._exit(status)


@contextlib.contextmanager
def temporary(path: str) -> Iterator[str]:
    """Within the block, ``path`` (a temporary file being written) is removed if the
    watchdog ends the process."""
    _temporaries.add(path)
    try:
        yield path
    finally:
        _temporaries.discard(path)


@contextlib.contextmanager
def signalled(flag: Flag) -> Iterator[Flag]:
    """Within the block a stop request also sets ``flag[0] = 1``: for compiled loops
    (the SDE's kernels) that poll an array instead of raising."""
    _flags.append(flag)
    if _requested:
        flag[0] = 1
    try:
        yield flag
    finally:
        _flags.remove(flag)


def stop_requested() -> int | None:
    """The signal number of the first stop request in the current block, or ``None``."""
    return _requested[0] if _requested else None


def check_stop() -> None:
    """A safe point: raise :class:`Stopped` if a stop was requested (even one whose
    exception a dependency swallowed)."""
    if _requested:
        raise Stopped(_requested[0])


def stopped_status(err: BaseException) -> tuple[str, int]:
    """(signal name, exit status 128 + its number) of a :class:`Stopped` or a
    ``KeyboardInterrupt``."""
    signum = err.signum if isinstance(err, Stopped) else int(signal.SIGINT)
    return signal.Signals(signum).name, 128 + signum


@contextlib.contextmanager
def stop_on_signals(say: Callable[[str], None]) -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM are recorded and raise :class:`Stopped`.

    Python's default SIGTERM ends the process on the spot (a temporary file may be
    left beside an output) and its SIGINT prints a traceback; with this, both unwind
    the stack (the SDE kernels stop within milliseconds: :mod:`oddehd.stochastic.sde`),
    so that the caller can say in one line what stopped it.  A SIGINT that the process
    was started with ignored (``nohup``, a background job) stays ignored.  A request
    that raised nothing (module docstring) is raised at the next :func:`check_stop`;
    if none comes within :data:`GRACE_SECONDS`, a watchdog removes the temporary files,
    calls ``say(signal name)`` and ends the process with status 128 + the signal.  The
    block itself raises a request on leaving, and any exception that leaves it after a
    request (the stop, wrapped on its way) leaves it as :class:`Stopped`.  The
    previous handlers are restored on leaving.

    Parameters
    ----------
    say : callable
        ``say(name)`` reports the stop in one line (the caller does the same when it
        catches :class:`Stopped`).
    """
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    _requested.clear()
    _say.append(say)
    for sig, handler in previous.items():
        if not (sig == signal.SIGINT and handler is signal.SIG_IGN):
            signal.signal(sig, _request)
    try:
        yield
        check_stop()
    except Stopped:
        raise
    except BaseException as err:
        if _requested:  # what the stop became on its way (Python wraps an exception
            # raised in __set_name__ into a RuntimeError, a dependency into its own)
            raise Stopped(_requested[0]) from err
        raise
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        _requested.clear()
        _say.pop()
