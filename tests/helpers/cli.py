"""The ``oddehd`` command in this process, and the small input files its tests write."""

import contextlib
import io
import os
from types import SimpleNamespace

import numpy as np
import xarray as xr

from oddehd.cli import main
from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.normal_form import NormalForm


def oddehd_cli(*args, umask=None):
    """Run ``oddehd ARGS`` in this process: its exit status, standard output and error."""
    out, err = io.StringIO(), io.StringIO()
    previous = os.umask(umask) if umask is not None else None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main([str(a) for a in args])
            except SystemExit as exit_:  # --help, --version, argument errors
                status = exit_.code
    finally:
        if previous is not None:
            os.umask(previous)
    return SimpleNamespace(returncode=status, stdout=out.getvalue(), stderr=err.getvalue())


def beat(path, n_frames=60, cycles=3.0, nan=False, dims=("time", "s"), n_s=50):
    t = np.arange(n_frames) / 100.0
    s = np.linspace(0, 1, n_s)
    psi = 0.5 * np.sin(2 * np.pi * (1.5 * s[None] - cycles * 100 / n_frames * t[:, None]))
    if nan:
        psi[3, 4] = np.nan
    xr.Dataset({"tangent_angle": (dims, psi)},
               coords={dims[0]: (dims[0], t, {"units": "s"}), dims[1]: s}).to_netcdf(path)
    return path


def trajectory_file(path, n=3200, **change):
    """A NetCDF q(t) of the noisy normal form (ke=-1, ko=1, kn=1, kno=0.5), 64 samples
    per period, with one defect applied by ``change``."""
    from oddehd.stochastic.sde import trajectories

    period = 2 * np.pi / 1.5
    limit_cycle = NoisyLimitCycle(NormalForm(-1.0, 1.0, 1.0, 0.5), "multiplicative", 0.1, 0.1)
    q = trajectories(limit_cycle, n_samples=n, sample_interval=period / 64,
                     seed=2).isel(trajectory=0)
    ds = xr.Dataset({"q": q.assign_coords(time=q.time.assign_attrs(units="s"))})
    for fn in change.values():
        ds = fn(ds)
    ds.to_netcdf(path)
    return path
