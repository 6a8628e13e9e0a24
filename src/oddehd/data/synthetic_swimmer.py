"""A synthetic 3-D swimmer with a known beat and a known path: the twin of the public
cell's head-fixed and laboratory records for 3-D swimming (:mod:`oddehd.analysis.swimming_3d`).

The beat (:class:`SpatialBeat`) is an inextensible flagellum whose tangent turns in the
beat plane by ``theta = A sin(k s - phi)`` and out of it by
``psi = B sin(k s - phi + lag)``; its nodes and their phase derivatives are integrated
along the arclength on a fine grid, so that any number of points can be taken.
:func:`swimmer_record` samples it at a record's frame rate, length and point density,
adds the tracker's errors (:class:`oddehd.data.synthetic_errors.TrackerErrors`), and,
given the path of the cell (positions and body axes at the frames, from a solver), puts
it in the laboratory with its head vectors: a record like ``lab_frame_raw.mat`` and
``head_fixed_frame_raw.mat``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from .synthetic_errors import TrackerErrors, correlated_noise, grown

__all__ = ["SpatialBeat", "swimmer_record"]

#: Points of the arclength grid on which a beat's centreline is integrated.
_FINE = 4001


@dataclass(frozen=True)
class SpatialBeat:
    """A 3-D beat of constant frequency in the cell's frame (the junction at the origin,
    the flagellum along +x on average).

    Parameters
    ----------
    length_um, frequency_hz : float
    wavenumber_over_2pi : float
        Waves along the flagellum.
    amplitude_rad, out_of_plane_rad : float
        ``A`` and ``B`` (module docstring).
    lag : float
        Phase of the out-of-plane wave behind the in-plane one (rad).
    phase0 : float
        Phase at time 0 (rad).
    """

    length_um: float = 46.0
    frequency_hz: float = 10.26
    wavenumber_over_2pi: float = 1.0
    amplitude_rad: float = 0.7
    out_of_plane_rad: float = 0.25
    lag: float = 0.5 * np.pi
    phase0: float = 0.0

    @property
    def frequency(self) -> float:
        return self.frequency_hz

    def phase(self, t: float) -> float:
        return self.phase0 + 2 * np.pi * self.frequency_hz * t

    def _tangents(self, phase: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.linspace(0.0, self.length_um, _FINE)
        k = 2 * np.pi * self.wavenumber_over_2pi / self.length_um
        theta = self.amplitude_rad * np.sin(k * s - phase)
        psi = self.out_of_plane_rad * np.sin(k * s - phase + self.lag)
        t = np.stack([np.cos(psi) * np.cos(theta), np.cos(psi) * np.sin(theta), np.sin(psi)],
                     axis=1)
        # d/dphase of the tangent: theta' = -A cos(.), psi' = -B cos(.)
        dtheta = -self.amplitude_rad * np.cos(k * s - phase)
        dpsi = -self.out_of_plane_rad * np.cos(k * s - phase + self.lag)
        dt = np.stack([-np.sin(psi) * np.cos(theta) * dpsi - np.cos(psi) * np.sin(theta) * dtheta,
                       -np.sin(psi) * np.sin(theta) * dpsi + np.cos(psi) * np.cos(theta) * dtheta,
                       np.cos(psi) * dpsi], axis=1)
        return s, t, dt

    def centreline(self, phase: float, n_points: int) -> tuple[np.ndarray, np.ndarray]:
        """Nodes (um) at ``n_points`` equally spaced in arclength, and their derivative
        with respect to the phase (um per rad)."""
        s, t, dt = self._tangents(phase)
        ds = np.diff(s)[:, None]
        x = np.vstack([np.zeros(3), np.cumsum(ds * (t[1:] + t[:-1]) / 2, axis=0)])
        dx = np.vstack([np.zeros(3), np.cumsum(ds * (dt[1:] + dt[:-1]) / 2, axis=0)])
        at = np.linspace(0.0, self.length_um, n_points)
        return (np.stack([np.interp(at, s, x[:, c]) for c in range(3)], axis=1),
                np.stack([np.interp(at, s, dx[:, c]) for c in range(3)], axis=1))

    def shape(self, t: float, n_points: int = 300) -> np.ndarray:
        """Nodes at time ``t`` in units of the flagellum length (a solver's gait)."""
        return self.centreline(self.phase(t), n_points)[0] / self.length_um

    def rate(self, t: float, n_points: int = 300) -> np.ndarray:
        """Their rates (flagellum lengths per s)."""
        return (2 * np.pi * self.frequency_hz
                * self.centreline(self.phase(t), n_points)[1] / self.length_um)


def swimmer_record(beat: SpatialBeat, *, n_frames: int = 272, frame_rate: float = 90.0,
                   n_points: int = 100, tracking_noise_um: float = 0.05,
                   errors: TrackerErrors | None = None, seed: int = 0,
                   positions_um: np.ndarray | None = None,
                   rotations: np.ndarray | None = None) -> xr.Dataset:
    """A record of the beat at the frames, with tracking errors; in the laboratory
    (junction at ``positions_um``, body axes the columns of ``rotations``, both on the
    frames, with ``head_tangent``, ``head_normal``, ``head_binormal``) where given, else in
    the cell's frame.

    Returns
    -------
    xarray.Dataset
        ``x``, ``y``, ``z`` (um) on (``time``, ``point``), time in s.
    """
    errors = TrackerErrors() if errors is None else errors
    rng = np.random.default_rng(seed)
    time = np.arange(n_frames) / frame_rate
    body = np.array([beat.centreline(beat.phase(t), n_points)[0] for t in time])
    along = np.linspace(0.0, beat.length_um, n_points)
    noise = tracking_noise_um * rng.standard_normal(body.shape)
    if errors.correlated_um > 0:
        noise += errors.correlated_um * correlated_noise(
            body.shape, np.broadcast_to(along, body.shape[:2]), errors.correlation_um, rng)
    noise = grown(noise, errors)
    noise[:, 0] = 0.0  # the junction: where the frame is fixed
    points = body + noise
    ds = xr.Dataset(coords={"time": ("time", time, {"units": "s", "long_name": "time"}),
                            "point": ("point", np.arange(n_points))})
    if positions_um is not None and rotations is not None:
        points = positions_um[:, None, :] + np.einsum("tij,tpj->tpi", rotations, points)
        for c, name in enumerate(("head_tangent", "head_normal", "head_binormal")):
            ds[name] = (("component", "time"), rotations[:, :, c].T, {"units": "1"})
    for c, name in enumerate("xyz"):
        ds[name] = (("time", "point"), points[..., c], {"units": "um"})
    ds.attrs = {"title": "synthetic 3-D swimmer", "frame_rate": float(frame_rate)}
    return ds
