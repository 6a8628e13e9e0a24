"""The ``oddehd`` command's arguments: the parser (each default read from the library
function it is passed to) and the checks that run before any file is read (values,
outputs, and the work's memory and time).
"""

from __future__ import annotations

import argparse
import inspect
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from . import __version__
from .analysis.records import (modulus_from_data_file, modulus_from_file, noise_from_file,
                               swimming_from_file)
from .analysis.swimming_3d import SWIMMING_MODELS
from .atomic import check_writable
from .budget import bootstrap_cost, check, filament_cost
from .data.denoise import DENOISE_METHODS
from .data.frames import FRAMES
from .data.record import waveform_basis
from .stochastic.inference import ESTIMATORS, FITTED_NOISE_MODELS

__all__ = ["parser", "check_arguments", "default_of", "same_file"]


def _finite(text: str) -> float:
    """argparse type: a finite number (NaN and infinity are refused, naming the option)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not np.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def _record_options(parser: argparse.ArgumentParser) -> None:
    """Options of every command: output, plot and how a record is read."""
    parser.add_argument("--output", "-o", type=Path, required=True,
                        help="NetCDF file to write; an existing file is replaced atomically "
                             "(never the input: that is an error)")
    parser.add_argument("--plot", type=Path,
                        help="also write a PNG/PDF figure (replaced likewise)")
    parser.add_argument("--frame-rate", type=_finite, help="frames per second (MATLAB input)")
    parser.add_argument("--cell", type=int, help="MATLAB cell index (when several hold data)")
    parser.add_argument("--denoise", choices=DENOISE_METHODS,
                        default=default_of(waveform_basis, "denoise"),
                        help="centrelines: smooth the tracker's points along the flagellum "
                             "first (default %(default)s; none to use them as they are)")
    parser.add_argument("--frame", choices=FRAMES, default=default_of(waveform_basis, "frame"),
                        help="centrelines: the record's frame; auto detects a laboratory "
                             "frame (the junction moves, the axis turns, the beat rolls) and "
                             "brings it into the cell's (default %(default)s)")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar (shown only on a terminal anyway)")


def _waveform_options(parser: argparse.ArgumentParser) -> None:
    """Options of the commands that build the PCA basis: the record's, and the basis's."""
    _record_options(parser)
    parser.add_argument("--n-links", type=int, default=default_of(waveform_basis, "n_links"),
                        help="links of the filament (default %(default)s)")
    parser.add_argument("--smoothing-degree", type=int,
                        default=default_of(waveform_basis, "smoothing_degree"),
                        help="Legendre degree of the tangent-angle fit, 0 for none "
                             "(default %(default)s)")
    parser.add_argument("--plane-angle", type=_finite,
                        help="3-D data: projection plane direction in (y, z), degrees "
                             "(default: the most two-dimensional plane)")


class _Parser(argparse.ArgumentParser):
    """argparse with the command's one-line error discipline (no usage block)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"oddehd: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def default_of(function: Callable[..., Any], name: str) -> Any:
    """The default of ``function``'s parameter ``name``: the library owns each default,
    the command shows it."""
    return inspect.signature(function).parameters[name].default


def parser() -> argparse.ArgumentParser:
    def modulus(name: str) -> Any:
        return default_of(modulus_from_file, name)

    def from_data(name: str) -> Any:
        return default_of(modulus_from_data_file, name)

    parser = _Parser(prog="oddehd", description=__doc__.split("\n\n")[0])
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    m = sub.add_parser("modulus", help="odd-bending modulus of a waveform file",
                       description=(modulus_from_file.__doc__ or "").split("\n\n")[0])
    m.add_argument("input", type=Path, help="waveform file (.mat, .nc or .csv)")
    _waveform_options(m)
    m.add_argument("--sperm-number", type=_finite, default=modulus("sperm_number"),
                   help="Sp (default %(default)s)")
    m.add_argument("--drag-ratio", type=_finite, default=modulus("drag_ratio"),
                   help="xi_par / xi_perp (default %(default)s)")
    m.add_argument("--clamped", action="store_true", help="clamped base instead of free")
    m.add_argument("--kd", type=_finite, default=modulus("kd"),
                   help="damping of other modes (default %(default)s)")
    m.add_argument("--n-phase", type=int, default=modulus("n_phase"),
                   help="phase samples (default %(default)s)")
    m.add_argument("--nu-hat-max-over-2pi", type=_finite,
                   default=modulus("nu_hat_max_over_2pi"),
                   help="largest nu_hat / 2 pi (default %(default)s)")
    m.add_argument("--n-nu-hat", type=int, default=modulus("n_nu_hat"),
                   help="nu_hat samples (default %(default)s)")
    m.add_argument("--min-phase-fraction", type=_finite, default=modulus("min_phase_fraction"),
                   help="below this fraction of phase samples inside the model (not "
                        "self-crossing) a circle's modulus is NaN (default %(default)s)")
    d = m.add_argument_group("from the record alone (--from-data): fitted constants, "
                             "physical units (pN um2), 95 % bands")
    d.add_argument("--from-data", action="store_true",
                   help="fit the normal form to the record and give the modulus in pN um2")
    d.add_argument("--viscosity", type=_finite, help="viscosity of the medium, Pa s (required)")
    d.add_argument("--flagellum-radius", type=_finite, default=from_data("flagellum_radius_um"),
                   help="flagellum radius, um (default %(default)s)")
    d.add_argument("--flagellum-length", type=_finite,
                   help="flagellum length, um (default: measured from the centrelines)")
    d.add_argument("--noise", choices=FITTED_NOISE_MODELS, default=from_data("noise"),
                   help="noise model (default %(default)s)")
    d.add_argument("--estimator", choices=ESTIMATORS, default=from_data("estimator"),
                   help="SFI estimator family (default %(default)s)")
    d.add_argument("--n-bootstrap", type=int, default=from_data("n_bootstrap"),
                   help="block-bootstrap replicates (default %(default)s; 0 for none)")
    d.add_argument("--seed", type=int, default=from_data("seed"),
                   help="random seed (default %(default)s)")
    d.add_argument("--bending-rigidity", type=_finite, nargs=2, metavar=("LOW", "HIGH"),
                   help="a range of the flagellum's bending rigidity, pN um2: recorded, and "
                        "the odd peak drawn in --plot as a ratio to the modulus a passive "
                        "flagellum of it has on as many links, (N - 1) B")
    n = sub.add_parser("noise", help="the noisy limit cycle inferred from a trajectory "
                                     "or waveform (StochasticForceInference)",
                       description=(noise_from_file.__doc__ or "").split("\n\n")[0])
    n.add_argument("input", type=Path,
                   help="NetCDF with q on (time, mode), or a waveform file (.mat, .nc, .csv)")
    _waveform_options(n)
    n.add_argument("--noise", choices=FITTED_NOISE_MODELS,
                   help="noise model (default: both)")
    n.add_argument("--estimator", choices=ESTIMATORS,
                   help="SFI estimator family (default: both)")
    n.add_argument("--no-model-selection", action="store_true",
                   help="skip the PASTIS selection among general cubic drifts")
    s = sub.add_parser("swim", help="3-D swimming of a record predicted from its beat (and "
                                    "measured, for a laboratory-frame record)",
                       description=(swimming_from_file.__doc__ or "").split("\n\n")[0])
    s.add_argument("input", type=Path, help="3-D centreline record (.mat, .nc or .csv)")
    _record_options(s)
    s.add_argument("--model", choices=tuple(SWIMMING_MODELS), action="append",
                   help="hydrodynamic model, repeatable (default: all: "
                        f"{', '.join(SWIMMING_MODELS)})")
    s.add_argument("--head-size", type=_finite, default=default_of(swimming_from_file,
                                                                   "head_scale"),
                   help="the head's size over the human head's 4.5 x 2.8 x 1.12 um "
                        "(default %(default)s; the bands take 0.8 and 1.2 times it)")
    s.add_argument("--flagellum-radius", type=_finite,
                   default=default_of(swimming_from_file, "flagellum_radius_um"),
                   help="flagellum radius, um (default %(default)s)")
    s.add_argument("--n-blocks", type=int, default=default_of(swimming_from_file, "n_blocks"),
                   help="parts of the record whose spread gives the beat-to-beat band "
                        "(default %(default)s)")
    return parser


def check_arguments(args: argparse.Namespace) -> None:
    """Argument errors (before any file is read)."""
    checks = [(args.frame_rate is None or args.frame_rate > 0, "--frame-rate must be positive"),
              (args.output.suffix == ".nc", "--output must end in .nc"),
              (args.plot is None or args.plot.suffix in (".png", ".pdf"),
               "--plot must end in .png or .pdf")]
    if args.command == "swim":
        checks += [(args.head_size > 0, "--head-size must be positive"),
                   (args.flagellum_radius > 0, "--flagellum-radius must be positive"),
                   (args.n_blocks >= 2, "--n-blocks must be at least 2")]
    else:
        checks += [(args.n_links >= 3, "--n-links must be at least 3"),
                   (args.smoothing_degree >= 0, "--smoothing-degree must be >= 0")]
    if args.command == "modulus":
        checks += [(args.sperm_number > 0, "--sperm-number must be positive"),
                   (args.drag_ratio > 0, "--drag-ratio must be positive"),
                   (args.kd >= 0, "--kd must be non-negative"),
                   (args.n_phase >= 1, "--n-phase must be at least 1"),
                   (args.n_nu_hat >= 3, "--n-nu-hat must be at least 3"),
                   (args.nu_hat_max_over_2pi > 0, "--nu-hat-max-over-2pi must be positive"),
                   (0 <= args.min_phase_fraction <= 1, "--min-phase-fraction must be in [0, 1]")]
        if args.from_data:
            checks += [(args.viscosity is not None, "--from-data needs --viscosity PA_S"),
                       (args.viscosity is None or args.viscosity > 0,
                        "--viscosity must be positive"),
                       (args.flagellum_radius > 0, "--flagellum-radius must be positive"),
                       (args.flagellum_length is None or args.flagellum_length > 0,
                        "--flagellum-length must be positive"),
                       (args.n_bootstrap >= 0, "--n-bootstrap must be >= 0"),
                       (args.seed >= 0, f"--seed must be >= 0, got {args.seed}"),
                       (args.bending_rigidity is None
                        or 0 < args.bending_rigidity[0] < args.bending_rigidity[1],
                        "--bending-rigidity needs 0 < LOW < HIGH")]
        else:
            given = [o for o, v in (("--viscosity", args.viscosity),
                                    ("--flagellum-length", args.flagellum_length),
                                    ("--bending-rigidity", args.bending_rigidity))
                     if v is not None]
            checks.append((not given, f"{' and '.join(given)} only apply with --from-data"))
    for ok, message in checks:
        if not ok:
            raise ValueError(message)
    for option, path in (("--output", args.output), ("--plot", args.plot)):
        if path is not None and same_file(path, args.input):
            raise ValueError(f"{option} {path} is the input file {args.input}: refusing to "
                             "overwrite it; choose another name")
        if path is not None:
            check_writable(path, option)
    if args.command == "modulus":
        costs = [filament_cost(f"--n-links {args.n_links} with --n-phase {args.n_phase}",
                               args.n_links, args.n_phase, None, args.n_nu_hat)]
        if args.from_data:
            costs.append(bootstrap_cost(f"--n-bootstrap {args.n_bootstrap}", args.n_bootstrap,
                                        args.n_nu_hat, default_of(modulus_from_data_file,
                                                                "n_draws")))
        check(costs)


def same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    """Whether two paths name one file (also through symbolic or hard links)."""
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist
        return False
