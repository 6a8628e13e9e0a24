"""Kinematics of the planar N-link filament: link angles, node positions, joints.

The filament of length 1 has ``n_links`` rigid links of length ``1 / n_links``; its
shape is the relative angles ``sigma`` between neighbouring links (Moreau, Giraldi &
Gadelha 2018).  Pure geometry, no hydrodynamics: the waveforms and the data readers
need it too.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["link_angles", "centreline", "joint_positions", "coordinate_twists",
           "segments_cross"]


def link_angles(sigma: npt.ArrayLike, angle: float = 0.0) -> np.ndarray:
    """Absolute angle of each link.

    Parameters
    ----------
    sigma : array_like, shape (n_links - 1,)
        Relative angles between neighbouring links.
    angle : float
        Angle of the first link with the x axis.

    Returns
    -------
    numpy.ndarray, shape (n_links,)
    """
    sigma = np.asarray(sigma, dtype=float)
    return angle + np.concatenate(([0.0], np.cumsum(sigma)))


def centreline(sigma: npt.ArrayLike, origin: npt.ArrayLike = (0.0, 0.0),
               angle: float = 0.0) -> np.ndarray:
    """Positions of the ``n_links + 1`` nodes (base, joints, tip).

    Parameters
    ----------
    sigma : array_like, shape (n_links - 1,)
        Relative angles between neighbouring links.
    origin : (float, float)
        Position of the base.
    angle : float
        Angle of the first link.

    Returns
    -------
    numpy.ndarray, shape (n_links + 1, 2)
    """
    theta = link_angles(sigma, angle)
    h = 1.0 / theta.size
    steps = h * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    return np.asarray(origin, dtype=float) + np.concatenate(
        [np.zeros((1, 2)), np.cumsum(steps, axis=0)]
    )


def joint_positions(n_links: int) -> np.ndarray:
    """Arclength of the joints, ``s_alpha = alpha / n_links``, alpha = 1..n_links-1."""
    return np.arange(1, n_links) / n_links


def segments_cross(nodes: np.ndarray, theta: np.ndarray) -> bool:
    """Whether two non-adjacent segments of the polyline ``nodes`` (n + 1, 2), of link
    angles ``theta``, cross.

    A polyline whose link directions span less than pi is monotone along the
    bisecting direction and cannot cross itself (the common case, checked in O(n));
    otherwise every pair of non-adjacent segments is tested.
    """
    if np.ptp(theta) < np.pi:
        return False

    def orient(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                       - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    a, b = nodes[:-1], nodes[1:]
    i, j = np.triu_indices(len(a), k=2)
    p1, p2, q1, q2 = a[i], b[i], a[j], b[j]
    return bool(np.any((orient(p1, p2, q1) * orient(p1, p2, q2) < 0)
                       & (orient(q1, q2, p1) * orient(q1, q2, p2) < 0)))


def coordinate_twists(starts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Twists (about the origin) of the coordinates z and the first link each moves.

    x1, y1 translate every link; theta1 and sigma_k rotate the links from 0 and k on
    about the start of that link: twist (P_y, -P_x, 1).
    """
    n = starts.shape[0]
    xi = np.empty((n + 2, 3))
    xi[:2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    xi[2:, 0], xi[2:, 1], xi[2:, 2] = starts[:, 1], -starts[:, 0], 1.0
    return xi, np.concatenate(([0, 0], np.arange(n)))
