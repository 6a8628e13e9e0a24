"""Synthetic microscopy of a noisy beat with known constants (the twin of real records).

A record is made as a microscope and a tracker would make it: the stochastic normal
form (:func:`oddehd.stochastic.sde.trajectories`) drives the two leading modes of a sinusoidal
flagellum, each frame's centreline is drawn at the frame rate in micrometres, and
Gaussian tracking noise is added to every point.  The truth is kept in the attributes,
so that a test can check that the pipeline recovers it.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..filament.kinematics import centreline
from .shape_basis import basis_dataset
from ..stochastic.noise import NoisyLimitCycle
from ..stochastic.normal_form import NormalForm
from ..stochastic.sde import trajectories
from .waveforms import travelling_wave

__all__ = ["microscopy_record"]


def microscopy_record(*, ke=-30.0, ko=80.0, kn=30.0, kno=-15.0, D=1.5, frame_rate=90.0,
                      n_frames=279, length_um=46.0, tracking_noise_um=0.2, n_points=41,
                      n_links=40, wavenumber_over_2pi=1.0, seed=0):
    """A planar centreline record of a beat on the noisy limit cycle (additive noise).

    Parameters
    ----------
    ke, ko, kn, kno, D : float
        Normal-form constants and noise strength, in s^-1.
    frame_rate : float
        Frames per second.
    n_frames : int
    length_um : float
        Flagellum length (micrometres).
    tracking_noise_um : float
        Standard deviation of the Gaussian error on each point's x and y.
    n_points : int
        Tracked points along the flagellum.
    n_links : int
        Links of the filament that draws the shapes (a sinusoid of
        ``wavenumber_over_2pi`` waves, whose PCA modes are scaled so that the limit
        cycle is their unit circle).
    seed : int

    Returns
    -------
    xarray.Dataset
        ``x``, ``y`` (micrometres) on (``time``, ``point``), ``time`` in s; the
        constants, the frame rate and the noise as attributes, and the true
        ``q`` on (``time``, ``mode``).
    """
    wave = travelling_wave(n_links, 2 * np.pi * wavenumber_over_2pi, 1.0).to_dataset()
    basis = basis_dataset(wave, scale_to_data_orbit=True)
    limit_cycle = NoisyLimitCycle.additive(NormalForm(ke=ke, ko=ko, kn=kn, kno=kno), D)
    q = trajectories(limit_cycle, n_samples=n_frames,
                     sample_interval=1.0 / frame_rate, seed=seed).isel(trajectory=0)
    sigma = basis.sigma0.values + q.values @ basis.W.values[:, :2].T
    nodes = np.stack([centreline(s) for s in sigma])  # (time, node, xy), length 1
    along = np.linspace(0.0, 1.0, n_points)
    arclength = np.linspace(0.0, 1.0, nodes.shape[1])
    xy = np.stack([np.stack([np.interp(along, arclength, f[:, k]) for k in (0, 1)], -1)
                   for f in nodes])
    rng = np.random.default_rng(seed)
    xy = length_um * xy + tracking_noise_um * rng.standard_normal(xy.shape)
    um = {"units": "um", "long_name": "centreline coordinate"}
    return xr.Dataset(
        {"x": (("time", "point"), xy[..., 0], um), "y": (("time", "point"), xy[..., 1], um),
         "q_true": (("time", "mode"), q.values, {"long_name": "true shape coordinates",
                                                 "units": "1"})},
        coords={"time": ("time", np.arange(n_frames) / frame_rate,
                         {"units": "s", "long_name": "time"}),
                "point": ("point", np.arange(n_points)), "mode": ("mode", [1, 2])},
        attrs={"ke": ke, "ko": ko, "kn": kn, "kno": kno, "D": D, "frame_rate": frame_rate,
               "length_um": length_um, "tracking_noise_um": tracking_noise_um, "seed": seed},
    )
