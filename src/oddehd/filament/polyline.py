"""A centreline in three dimensions as a polyline of nodes: the points where its drag is
evaluated and the map from a rigid twist to their velocities (free swimming in 3-D,
:mod:`oddehd.filament.swimming3d`)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["checked_nodes", "quadrature_points", "segment_points", "twist_maps"]

#: Two-point Gauss-Legendre nodes on a segment, as fractions of its length.
_GAUSS = 0.5 * (1.0 + np.array([-1.0, 1.0]) / np.sqrt(3.0))


def checked_nodes(nodes: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Nodes as an (n_nodes, 3) float array and their segments' lengths; a ValueError
    names a wrong shape, a non-finite node or a segment of no length."""
    x = np.asarray(nodes, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3 or len(x) < 2:
        raise ValueError(f"nodes must be an (n_nodes >= 2, 3) array, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError("the centreline has NaN or infinite coordinates")
    length = np.linalg.norm(np.diff(x, axis=0), axis=1)
    if not np.all(length > 0):
        raise ValueError("two consecutive nodes coincide: a segment has no length")
    return x, length


def segment_points(nodes: npt.ArrayLike, fractions: npt.ArrayLike
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Points at the same ``fractions`` of every segment, and the linear map from node
    values to their values.

    Returns
    -------
    points : numpy.ndarray, shape (n_segments * n_fractions, 3)
    interpolation : numpy.ndarray, shape (n_segments * n_fractions, n_nodes)
    """
    x, _ = checked_nodes(nodes)
    frac = np.asarray(fractions, dtype=float)
    n, k = len(x) - 1, frac.size
    seg = np.diff(x, axis=0)
    points = (x[:-1, None, :] + frac[None, :, None] * seg[:, None, :]).reshape(-1, 3)
    interpolation = np.zeros((n * k, n + 1))
    rows, first = np.arange(n * k), np.repeat(np.arange(n), k)
    interpolation[rows, first] = 1.0 - np.tile(frac, n)
    interpolation[rows, first + 1] = np.tile(frac, n)
    return points, interpolation


def quadrature_points(nodes: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                     np.ndarray]:
    """Two Gauss-Legendre points on each segment: exact for the drag of a velocity
    that is linear along the segment, and for its torque (quadratic).

    Returns
    -------
    points : numpy.ndarray, shape (2 n_segments, 3)
    tangents : numpy.ndarray, shape (2 n_segments, 3)
        Unit tangents of their segments.
    weights : numpy.ndarray, shape (2 n_segments,)
        Half the segment length each.
    interpolation : numpy.ndarray, shape (2 n_segments, n_nodes)
        Node values to point values.
    """
    x, length = checked_nodes(nodes)
    points, interpolation = segment_points(x, _GAUSS)
    tangents = np.repeat(np.diff(x, axis=0) / length[:, None], 2, axis=0)
    return points, tangents, np.repeat(length / 2.0, 2), interpolation


def twist_maps(points: npt.ArrayLike) -> np.ndarray:
    """(n, 3, 6): for each point the map from a twist ``(U, Omega)`` about the origin to
    its velocity ``U + Omega x p``."""
    p = np.asarray(points, dtype=float)
    g = np.zeros((len(p), 3, 6))
    g[:, [0, 1, 2], [0, 1, 2]] = 1.0
    x, y, z = p.T
    g[:, 0, 4], g[:, 0, 5] = z, -y
    g[:, 1, 3], g[:, 1, 5] = -z, x
    g[:, 2, 3], g[:, 2, 4] = y, -x
    return g
