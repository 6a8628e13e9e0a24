"""``oddehd``: the odd-elastic modulus and the noisy limit cycle of your own data.

    oddehd modulus INPUT --output OUT.nc [--plot OUT.png] [options]
    oddehd noise INPUT --output OUT.nc [--noise additive|multiplicative] [--plot P.png]
    oddehd swim INPUT --output OUT.nc [--model rft|rft_head|stokeslets_head] [--plot P.png]

``modulus`` reads a waveform (MATLAB, NetCDF or CSV: docs/waveform_formats.md),
builds the PCA basis and the limit cycle (the data's mean orbit in the (q1, q2)
plane), and writes the odd-bending modulus on that limit cycle with provenance; with
``--from-data --viscosity PA_S`` the constants are fitted to the record and the
modulus is in pN um2 with 95 % bands (docs/odd_modulus_from_data.md).
``noise`` fits the stochastic normal form to the data's q(t) (from a waveform, or a
NetCDF file with q on (time, mode)) with StochasticForceInference.  ``swim`` predicts a
3-D record's swimming from its beat (RFT, RFT with the head, Stokeslets with the head)
and, for a laboratory-frame record, measures it (docs/swimming_3d.md).  Bad input exits with
status 2 and one line on standard error, before anything is written; an existing
output file is replaced atomically, and never one that is the input.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, NoReturn

# Only light imports here: the command's modules (2 s of imports) are imported within
# its stop handling (:func:`main`), so that Ctrl-C at its start is one line too.
from .errors import (DenoiseWarning, GeometryWarning, InferenceWarning, SparseCircleWarning,
                     WaveformWarning, WorkWarning)

if TYPE_CHECKING:  # the command imports matplotlib only to plot
    import xarray as xr
    from matplotlib.figure import Figure

__all__ = ["main", "run"]


def _progress_bar(stream: IO[str], what: str = "phase samples") -> Callable[[int, int], None]:
    def show(done: int, total: int) -> None:
        width = 30
        filled = int(width * done / total)
        stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {what}")
        if done == total:
            stream.write("\n")
        stream.flush()
    return show


def _compute(args: argparse.Namespace
             ) -> tuple[xr.Dataset, str, Callable[[], Figure]]:
    """(dataset, title, figure function) of the command."""
    from .analysis.records import (modulus_from_data_file, modulus_from_file, noise_from_file,
                                   swimming_from_file)
    from .stochastic.sfi import prefer_cpu

    show = not args.quiet and sys.stderr.isatty()
    if args.command == "swim":
        from .analysis.swimming_3d import SWIMMING_MODELS
        from .figures.swimming_3d import plot_fig17

        swim = swimming_from_file(
            args.input, models=args.model or tuple(SWIMMING_MODELS), head_scale=args.head_size,
            flagellum_radius_um=args.flagellum_radius, n_blocks=args.n_blocks,
            frame_rate=args.frame_rate, cell=args.cell, denoise=args.denoise, frame=args.frame,
            progress=_progress_bar(sys.stderr, "swims") if show else None)
        return swim, f"3-D swimming of {args.input.name}", (
            lambda: plot_fig17(swim, note=args.input.name))
    reading = dict(n_links=args.n_links, frame_rate=args.frame_rate, cell=args.cell,
                   smoothing_degree=args.smoothing_degree or None,
                   plane_angle=args.plane_angle, denoise=args.denoise, frame=args.frame)
    if args.command == "noise":
        from .figures.noise import plot_fig13

        prefer_cpu()

        ds = noise_from_file(
            args.input, noise=args.noise or ("additive", "multiplicative"),
            estimator=args.estimator or ("linear", "parametric"),
            select_model=not args.no_model_selection, **reading)
        return ds, f"noisy limit cycle inferred from {args.input.name}", (
            lambda: plot_fig13(ds, note=args.input.name))
    if args.from_data:
        prefer_cpu()
        ds = modulus_from_data_file(
            args.input, viscosity_pa_s=args.viscosity, flagellum_radius_um=args.flagellum_radius,
            flagellum_length_um=args.flagellum_length, noise=args.noise,
            estimator=args.estimator, n_bootstrap=args.n_bootstrap, kd=args.kd,
            n_phase=args.n_phase, nu_hat_max_over_2pi=args.nu_hat_max_over_2pi,
            n_nu_hat=args.n_nu_hat,
            seed=args.seed, progress=_progress_bar(sys.stderr, "bootstrap replicates")
            if show else None, **reading)
        if args.bending_rigidity is not None:
            ds.attrs["bending_rigidity_low_pn_um2"], ds.attrs["bending_rigidity_high_pn_um2"] = (
                args.bending_rigidity)

        def figure() -> Figure:
            from .figures.from_data import plot_fig15

            return plot_fig15(ds, note=args.input.name)

        return ds, f"odd-bending modulus of {args.input.name} from the record", figure
    ds = modulus_from_file(
        args.input, sperm_number=args.sperm_number, drag_ratio=args.drag_ratio,
        clamped=args.clamped, kd=args.kd, n_phase=args.n_phase,
        nu_hat_max_over_2pi=args.nu_hat_max_over_2pi, n_nu_hat=args.n_nu_hat,
        progress=_progress_bar(sys.stderr) if show else None,
        min_phase_fraction=args.min_phase_fraction, **reading)

    def modulus_figure() -> Figure:
        from .figures.axes import subplots
        from .figures.model import plot_modulus

        fig, ax = subplots(figsize=(4.2, 3.2))
        plot_modulus(ax, ds, float(ds.r[0]))
        ax.set_title(f"{args.input.name}: limit cycle")
        ax.legend(fontsize="small")
        return fig

    return ds, f"odd-bending modulus of {args.input.name}", modulus_figure


def main(argv: Sequence[str] | None = None) -> int:
    """The ``oddehd`` command, called in-process: its exit status (128 + the signal's
    number after SIGINT or SIGTERM, said in one line).  The command's process is
    :func:`run`."""
    from .stopping import Stopped, check_stop, stop_on_signals, stopped_status

    try:
        with stop_on_signals(_say_stopped):
            from .cli_arguments import parser  # a stop during the imports is raised next

            args = parser().parse_args(argv)
            check_stop()
            return _run(args)
    except (Stopped, KeyboardInterrupt) as err:
        signame, status = stopped_status(err)
        _say_stopped(signame)
        return status


def run(argv: Sequence[str] | None = None) -> NoReturn:
    """The ``oddehd`` command's process: :func:`main`, then exit with its status.

    After a stop the process ends at once (``os._exit``, the standard streams
    flushed; the writers have removed their temporary files): a stop can leave a
    library half-initialised or JAX's threads calling into Python, and either can
    abort the interpreter's teardown (1 of 50 stopped fits: "Fatal Python error:
    PyThreadState_Get ... finalizing").
    """
    status = main(argv)
    if status > 128:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    sys.exit(status)


def _say_stopped(signame: str) -> None:
    print(f"oddehd: stopped by {signame}", file=sys.stderr, flush=True)


def _run(args: argparse.Namespace) -> int:
    """The command, after its arguments are parsed: its exit status."""
    from .cli_arguments import check_arguments
    from .io import save_figure, write_netcdf
    from .provenance import code_digests, git_commit, with_provenance
    from .script import EXPECTED_ERRORS, one_line
    from .stopping import check_stop

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", WaveformWarning)
            warnings.simplefilter("always", WorkWarning)
            warnings.simplefilter("always", InferenceWarning)
            warnings.simplefilter("always", SparseCircleWarning)
            warnings.simplefilter("always", DenoiseWarning)
            check_arguments(args)
            _say_warnings(caught)
            ds, title, figure = _compute(args)
    except EXPECTED_ERRORS as err:
        check_stop()  # an error that a stop request caused is the stop
        print(f"oddehd: error: {one_line(err)}", file=sys.stderr)
        return 2
    _say_warnings(caught)
    params = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}
    ds = with_provenance(ds, params, title, git_commit(Path(__file__).parent),
                         code_digests(__file__))
    fig = figure() if args.plot else None  # drawn before anything is written
    try:
        write_netcdf(ds, args.output)
        if fig is not None:
            save_figure(fig, [args.plot])
    except OSError as err:  # a disk that filled during the run: as one full before it
        check_stop()
        print(f"oddehd: error: {one_line(err)}", file=sys.stderr)
        return 2
    return 0


def _say_warnings(caught: list[warnings.WarningMessage]) -> None:
    """Every warning as one line on standard error (phase samples left out as one line
    for them all; a dependency's with its category and where it was raised); the list
    is emptied."""
    left_out = [w for w in caught if issubclass(w.category, GeometryWarning)]
    for w in caught:
        if issubclass(w.category, (WaveformWarning, WorkWarning, InferenceWarning,
                                   SparseCircleWarning, DenoiseWarning)):
            print("oddehd: warning: " + " ".join(str(w.message).split()), file=sys.stderr)
        elif not issubclass(w.category, GeometryWarning):  # a dependency's: one line too
            print(f"oddehd: warning: {' '.join(str(w.message).split())} ({w.category.__name__}"
                  f" at {Path(w.filename).name}:{w.lineno})", file=sys.stderr)
    if left_out:
        print(f"oddehd: warning: {len(left_out)} phase samples left out of the average, the "
              f"first because {' '.join(str(left_out[0].message).split())} (counted in "
              "n_excluded_phase_samples)", file=sys.stderr)
    caught.clear()


if __name__ == "__main__":
    run()
