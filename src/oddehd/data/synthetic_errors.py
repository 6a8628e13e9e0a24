"""What a synthetic record's tracker and microscope add to its true centrelines: the
tracker's errors (white and correlated along the flagellum, outliers, failed frames,
uneven point spacing: :class:`TrackerErrors`) and the cell's motion in the
laboratory (swimming and rolling: :class:`LabMotion`), for
:func:`oddehd.data.synthetic.microscopy_record`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TrackerErrors", "LabMotion", "arclengths", "correlated_noise", "lab_rotations",
           "grown"]


@dataclass(frozen=True)
class TrackerErrors:
    """A tracker's errors on the points (beyond the white ``tracking_noise_um``).

    Parameters
    ----------
    correlated_um : float
        Standard deviation of an error correlated along the flagellum (each coordinate).
    correlation_um : float
        Its correlation length: ``exp(-|d| / correlation_um)`` along the arclength.
    tip_factor : float
        Both errors grow linearly along the flagellum to this factor at the tip.
    depth_factor : float
        Both errors are this factor larger on z (the microscope's axis) in 3-D.
    outlier_fraction : float
        Fraction of the points (not the junction) moved by an outlier.
    outlier_um : float
        Typical size of an outlier's displacement (uniform in [1, 2] times it, in a
        random direction).
    spacing_jitter : float
        Points spaced unevenly: a smooth stretch (denser near the head) and a random
        tangential shift of this fraction of the spacing.
    failed_frames : int
        Frames in which the tracker lost the distal 40 % of the flagellum (its points
        spread over the rest).
    """

    correlated_um: float = 0.0
    correlation_um: float = 1.0
    tip_factor: float = 1.0
    depth_factor: float = 1.0
    outlier_fraction: float = 0.0
    outlier_um: float = 1.5
    spacing_jitter: float = 0.0
    failed_frames: int = 0


@dataclass(frozen=True)
class LabMotion:
    """The cell seen from the laboratory: it swims head first at ``speed_um_s`` along a
    path turning at ``turn_hz`` (in the lab's x-y plane, tilted by ``tilt_deg``), rolls
    about its axis at ``roll_hz`` with a wobble of ``wobble_deg`` at the beat frequency,
    and the record carries the head's orientation as ``"vectors"``
    (``head_tangent``, ``head_normal``, ``head_binormal``), ``"roll_angle"``
    (``head_roll_angle``, :mod:`oddehd.data.loaders`), or nothing (None), as a tracker
    measures it: off by a random rotation of ``head_error_deg`` (rms, independent
    between frames; about the head's axis for the roll angle)."""

    speed_um_s: float = 21.7
    roll_hz: float = -7.09
    turn_hz: float = 0.05
    tilt_deg: float = 10.0
    wobble_deg: float = 15.0
    head: str | None = "roll_angle"
    head_error_deg: float = 0.0


def arclengths(n_frames: int, n_points: int, errors: TrackerErrors,
               rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Where the tracker puts its points along each frame (normalised arclength): equally
    spaced, or stretched and jittered (:class:`TrackerErrors`); the failed frames' points
    spread over the proximal 60 %."""
    u = np.linspace(0.0, 1.0, n_points)
    if not errors.spacing_jitter and not errors.failed_frames:
        return u, np.zeros(0, dtype=int)
    along = np.tile(u + 0.1 * errors.spacing_jitter * np.sin(np.pi * u), (n_frames, 1))
    shift = errors.spacing_jitter / (n_points - 1) * rng.uniform(-0.5, 0.5, (n_frames, n_points))
    shift[:, [0, -1]] = 0.0
    along = np.sort(np.clip(along + shift, 0.0, 1.0), axis=1)
    failed = np.sort(rng.choice(n_frames, size=int(errors.failed_frames), replace=False))
    along[failed] *= 0.6
    return along, failed


def correlated_noise(shape: tuple[int, ...], along_um: np.ndarray, correlation_um: float,
                     rng: np.random.Generator) -> np.ndarray:
    """Unit-variance noise with the correlation ``exp(-|d| / ell)`` along each frame's
    arclength (an Ornstein-Uhlenbeck process along the flagellum, exact at uneven
    spacing): a spectrum flat on the long modes and falling as ``k^-2`` on the short
    ones, as the public raw record's error does."""
    out = np.empty(shape)
    out[:, 0] = rng.standard_normal((shape[0], shape[2]))
    rho = np.exp(-np.diff(along_um, axis=1) / correlation_um)
    for i in range(1, shape[1]):
        r = rho[:, i - 1, None]
        out[:, i] = r * out[:, i - 1] + np.sqrt(1.0 - r**2) * rng.standard_normal(
            (shape[0], shape[2]))
    return out


def lab_rotations(time: np.ndarray, q: np.ndarray, motion: LabMotion) -> np.ndarray:
    """Rotation matrices (time, 3, 3) from the cell's frame to the laboratory's: the
    heading (turning about z, tilted out of the x-y plane) times the roll about the
    cell's axis (with the wobble at the beat's phase)."""
    phase = np.unwrap(np.arctan2(q[:, 1], q[:, 0]))
    roll = 2 * np.pi * motion.roll_hz * time + np.radians(motion.wobble_deg) * np.sin(phase)
    heading = 2 * np.pi * motion.turn_hz * time
    tilt = np.radians(motion.tilt_deg)
    c, s = np.cos(roll), np.sin(roll)
    one, zero = np.ones_like(roll), np.zeros_like(roll)
    r_roll = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, c, -s], -1),
                       np.stack([zero, s, c], -1)], -2)
    ch, sh = np.cos(heading), np.sin(heading)
    ct, st = np.cos(tilt), np.sin(tilt)
    r_head = np.stack([np.stack([ch * ct, -sh, -ch * st], -1),
                       np.stack([sh * ct, ch, -sh * st], -1),
                       np.stack([st * one, zero, ct * one], -1)], -2)
    return np.einsum("tij,tjk->tik", r_head, r_roll)


def grown(noise: np.ndarray, errors: TrackerErrors) -> np.ndarray:
    """Error growing linearly to ``tip_factor`` at the tip, ``depth_factor`` larger on z."""
    n = noise.shape[1]
    grow = 1.0 + (errors.tip_factor - 1.0) * np.linspace(0.0, 1.0, n)
    noise = noise * grow[None, :, None]
    if noise.shape[2] == 3:
        noise[..., 2] *= errors.depth_factor
    return noise
