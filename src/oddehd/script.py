"""Glue for the workflow scripts: one entry point under Snakemake or from the shell.

Under Snakemake a script receives the ``snakemake`` object; run alone it takes
``--input NAME=PATH``, ``--output NAME=PATH``, ``--params JSON`` and
``--log PATH``, so that every step can be rerun by hand with explicit
parameters (``python workflow/scripts/<script>.py --help``).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import xarray as xr

from .provenance import git_commit, with_provenance
from .stopping import Stopped, stop_on_signals, stopped_status


def _pairs(items: Sequence[str] | None, what: str) -> dict[str, str]:
    out = {}
    for item in items or []:
        name, sep, path = item.partition("=")
        if not sep or not name or not path:
            raise SystemExit(f"error: --{what} takes NAME=PATH, got {item!r}")
        out[name] = path
    return out


def _from_cli(argv: Sequence[str] | None, doc: str | None
              ) -> tuple[dict[str, str], dict[str, str], dict[str, Any], str | None]:
    parser = argparse.ArgumentParser(description=doc)
    parser.add_argument("--input", action="append", metavar="NAME=PATH", help="input file")
    parser.add_argument("--output", action="append", metavar="NAME=PATH", help="output file")
    parser.add_argument("--params", default="{}", help="parameters as a JSON object")
    parser.add_argument("--log", help="log file (default: standard error)")
    args = parser.parse_args(argv)
    try:
        params = json.loads(args.params)
    except json.JSONDecodeError as err:
        raise SystemExit(f"error: --params is not valid JSON: {err}") from None
    if not isinstance(params, dict):
        raise SystemExit("error: --params must be a JSON object")
    return _pairs(args.input, "input"), _pairs(args.output, "output"), params, args.log


#: Errors that are about the input, the parameters or the machine, not a bug: reported
#: in one line (a bug keeps its traceback in the log).
EXPECTED_ERRORS = (OSError, ValueError, MemoryError)


def one_line(err: BaseException) -> str:
    """An exception as one line: its message with the white space folded."""
    text = " ".join(str(err).split())
    if isinstance(err, MemoryError):
        return f"out of memory{': ' + text if text else ''}"
    return text or type(err).__name__


def _use_threads(threads: int) -> None:
    """Numba's parallel loops use the job's ``threads`` (Snakemake scales them down to
    ``--cores``), not every core of the machine; results do not depend on it."""
    numba = sys.modules.get("numba")
    if numba is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))


def run(main: Callable[..., None], snakemake: Any = None, doc: str | None = None,
        argv: Sequence[str] | None = None) -> NoReturn:
    """Call ``main(input, output, params, stamp)`` with dicts, logging to the rule's log.

    ``stamp(ds, title, params=params)`` returns ``ds`` with the provenance attributes
    (:func:`oddehd.provenance.with_provenance`): the parameters, the git commit and the
    digests of the code that ran.  The ``code`` parameter that the workflow passes (so
    that code changes rerun the rule) is taken out of ``params`` and recorded there.

    A script's entry point, not a library call: when ``main`` returns, the process
    exits at once with status 0 (``os._exit``, after the logs and the standard
    streams are flushed).  An error about the input, the parameters or the machine
    (:data:`EXPECTED_ERRORS`) is one line in the log and on standard error, status 1;
    SIGINT or SIGTERM stops the run within a second with one line, status 128 + the
    signal's number (:func:`oddehd.stopping.stop_on_signals`); any other exception is a bug and
    propagates with its traceback.

    Parameters
    ----------
    main : callable
    snakemake : snakemake.script.Snakemake, optional
        The object Snakemake injects into a script; ``None`` when run alone.
    doc : str
        Help text for the command line.
    argv : list of str, optional
        Command-line arguments (default ``sys.argv[1:]``).
    """
    if snakemake is not None:
        inputs = dict(snakemake.input.items())
        outputs = dict(snakemake.output.items())
        params = dict(snakemake.params.items())
        log = snakemake.log[0] if len(snakemake.log) else None
        name = f"rule {snakemake.rule}"
        _use_threads(snakemake.threads)
    else:
        inputs, outputs, params, log = _from_cli(sys.argv[1:] if argv is None else argv, doc)
        name = Path(sys.argv[0]).name
    handler = logging.FileHandler(log, mode="w") if log else logging.StreamHandler()
    logging.basicConfig(level=logging.INFO, handlers=[handler], force=True,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.captureWarnings(True)
    logger = logging.getLogger(Path(sys.argv[0]).stem)
    code = params.pop("code", None)
    logger.info("inputs %s outputs %s params %s", inputs, outputs, params)
    commit = git_commit(Path(__file__).parent)

    def stamp(ds: xr.Dataset, title: str, params: dict[str, Any] = params) -> xr.Dataset:
        return with_provenance(ds, params, title, commit, code)

    def say(signame: str) -> None:
        _say(f"{name}: stopped by {signame}; no output written", logger, echo=log is not None)

    try:
        with stop_on_signals(say):
            main(inputs, outputs, params, stamp)
    except (Stopped, KeyboardInterrupt) as err:
        signame, status = stopped_status(err)
        say(signame)
        _end(None, status)
    except EXPECTED_ERRORS as err:
        message = one_line(err)
        path = getattr(err, "path", None)
        if snakemake is not None and path in inputs.values():
            # Deleting the file and rerunning would not do: Snakemake does not rebuild a
            # missing intermediate whose products are up to date.
            message += (f"; rebuild it with: snakemake --force {path} (and your usual "
                        "options), then run snakemake again")
        _end(f"{name}: error: {message}", 1, logger, echo=log is not None)
    except Exception:
        logger.exception("failed")
        raise
    logger.info("done")
    _end(None, 0)


def _end(message: str | None, status: int, logger: logging.Logger | None = None,
         echo: bool = False) -> NoReturn:
    """End the process at once: the outputs are written and closed (or, after an error,
    never renamed into place); what is left is the interpreter's teardown (freeing the
    module state of pandas, xarray, matplotlib), about 0.15 s of every job, a fifth of
    a small one.  ``message`` goes to the log and, with ``echo`` (the log is a file),
    to standard error as well."""
    if message and logger is not None:
        _say(message, logger, echo)
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def _say(message: str, logger: logging.Logger, echo: bool) -> None:
    """``message`` to the log and, with ``echo`` (the log is a file), to standard error."""
    logger.error(message)
    for handler in logger.root.handlers:
        handler.flush()
    if echo:
        print(message, file=sys.stderr, flush=True)


def derive(source: str | os.PathLike[str], target: str | os.PathLike[str],
           compute: Callable[..., xr.Dataset], params: dict[str, Any], title: str,
           stamp: Callable[[xr.Dataset, str], xr.Dataset]) -> None:
    """Read ``source``, write ``compute(dataset, **params)``, stamped, to ``target``.

    The source's own parameters are recorded as the ``source_parameters`` attribute.
    """
    from .io import read_netcdf, write_netcdf

    ds_in = read_netcdf(source)
    ds = compute(ds_in, **params)
    ds.attrs["source_parameters"] = ds_in.attrs.get("parameters", "")
    write_netcdf(stamp(ds, title), target)
