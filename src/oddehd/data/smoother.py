"""The smoother of a centreline record: the discrete smoothing spline of order 3 along
the points (the Whittaker smoother, one for every frame and coordinate, so that it
commutes with rotations), and the choice of its strength: the least smoothing that
brings the tangent angle's error under the tracking-error covariance down to
:data:`MAX_ANGLE_ERROR`, never more than that of least per-frame risk (Stein's
unbiased estimate for the tangent).  Used by :mod:`oddehd.data.denoise`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SMOOTHER_ORDER", "MAX_ANGLE_ERROR", "LAMBDA_RANGE", "WhittakerSmoother",
           "angle_error", "tangent_risk", "choose_lambda", "smoother_for"]


#: Order of the smoother's difference penalty (:class:`WhittakerSmoother`).
SMOOTHER_ORDER = 3
#: The tangent angle's error (rms, rad) the smoothing brings the record to: small enough
#: for the angle to be linear in the error (a second-order bias of the length of
#: ``error^2 / 2``, 0.1 %), no more, so that the beat is least biased.
MAX_ANGLE_ERROR = 0.05
#: Smoothing parameters searched (log-uniform, in units of the point spacing to the power
#: ``2 SMOOTHER_ORDER - 1``).
LAMBDA_RANGE = (1e-4, 1e6)


class WhittakerSmoother:
    """The Whittaker smoother of order ``order`` on ``n`` equally spaced points (the point
    index): ``S(lam) = (I + lam D^T D)^-1`` with ``D`` the ``order``-th difference, the
    discrete smoothing spline (Whittaker 1923; Eilers 2003, *Anal. Chem.* 75: 3631).
    Order 3 penalises the change of curvature: arcs of constant curvature pass
    unchanged, and nothing forces the curvature to zero at the ends, as a cubic
    smoothing spline's natural conditions do (they shrink a beat whose curvature is
    largest at the base by 10 % at the smoothing the public record needs).  Diagonalised
    once (``D^T D = U diag(mu) U^T``) so that every ``lam`` costs a product.

    Parameters
    ----------
    n : int
        Points along the flagellum, more than ``order``.
    order : int
    """

    def __init__(self, n: int, order: int = 3) -> None:
        n, order = int(n), int(order)
        if n <= order + 1:
            raise ValueError(f"a smoother of order {order} needs more than {order + 1} points, "
                             f"got {n}")
        d = np.diff(np.eye(n), n=order, axis=0)
        self.n, self.order = n, order
        self.penalty = d.T @ d
        mu, self.basis = np.linalg.eigh(self.penalty)
        self.eigenvalues = np.maximum(mu, 0.0)  # ``order`` zeros: polynomials pass

    def gains(self, lam: float) -> np.ndarray:
        """Eigen-gains ``1 / (1 + lam mu)`` of ``S(lam)``."""
        return 1.0 / (1.0 + lam * self.eigenvalues)

    def matrix(self, lam: float) -> np.ndarray:
        """``S(lam)`` (n x n, symmetric)."""
        return (self.basis * self.gains(lam)) @ self.basis.T

    def dof(self, lam: float) -> float:
        """Degrees of freedom ``tr S(lam)``."""
        return float(self.gains(lam).sum())

    def weighted(self, y: np.ndarray, weights: np.ndarray, lam: float) -> np.ndarray:
        """The smoothed values with point weights (0 drops a point):
        ``(W + lam D^T D)^-1 W y``; ``y`` is (n, ...)."""
        w = np.asarray(weights, dtype=float)
        return np.linalg.solve(np.diag(w) + lam * self.penalty,
                               (w.reshape((-1,) + (1,) * (y.ndim - 1)) * y))


def angle_error(smoother: WhittakerSmoother, noise_cov: np.ndarray, lam: float,
                spacing: float) -> float:
    """The tangent angle's error after smoothing (rms, radians): one component of the
    smoothed error on a segment, ``tr(D S Sigma S D^T) / (n - 1)`` for the error's
    covariance ``Sigma`` along the points (each coordinate), over the segment's length
    ``spacing`` (both in the record's units)."""
    spread = np.diff(smoother.matrix(lam), axis=0)
    variance = np.trace(spread @ noise_cov @ spread.T)
    return float(np.sqrt(variance / (smoother.n - 1)) / spacing)


def tangent_risk(smoother: WhittakerSmoother, y: np.ndarray, noise_cov: np.ndarray,
                 lam: float) -> float:
    """Stein's unbiased estimate of the tangent's per-frame error ``E |D (S y - f)|^2``
    (``D`` the first difference) for one coordinate's points ``y`` (point, frame) under
    the error covariance ``noise_cov``: ``|D (S - I) y|^2 - tr(D (I - S) Sigma (I - S)^T
    D^T) + tr(D S Sigma S^T D^T)``, per frame."""
    s_mat = smoother.matrix(lam)
    d = np.diff(np.eye(smoother.n), axis=0)
    cut, keep = d @ (s_mat - np.eye(smoother.n)), d @ s_mat
    return float(np.sum((cut @ y) ** 2) / y.shape[1] - np.trace(cut @ noise_cov @ cut.T)
                 + np.trace(keep @ noise_cov @ keep.T))


def choose_lambda(smoother: WhittakerSmoother, points: np.ndarray, noise_cov: np.ndarray,
                  spacing: float) -> tuple[float, float]:
    """The least smoothing at which the tangent angle's error is at most
    :data:`MAX_ANGLE_ERROR` (bisection in log lambda): where the angle is linear in the
    error the beat is least biased, and the error left averages out over frames (and
    the fit corrects for it: :func:`oddehd.data.tracking.record_noise`).  Never more
    than the smoothing of least per-frame risk (:func:`tangent_risk`, summed over the
    coordinates), beyond which smoothing removes less error than it adds bias: an
    error that stays above the target (correlated over more than the shape's scale)
    does not drive the smoothing to its limit.  One for all coordinates, so that the
    smoother commutes with rotations.  Returns lambda and the error reached."""
    def error(v: float) -> float:
        return angle_error(smoother, noise_cov, np.exp(v), spacing)

    lo, hi = np.log(LAMBDA_RANGE)
    grid = np.linspace(lo, hi, 41)
    risks = [sum(tangent_risk(smoother, points[..., c].T, noise_cov, np.exp(v))
                 for c in range(points.shape[2])) for v in grid]
    hi = grid[int(np.argmin(risks))]
    if error(lo) <= MAX_ANGLE_ERROR or error(hi) > MAX_ANGLE_ERROR:
        end = lo if error(lo) <= MAX_ANGLE_ERROR else hi
        return float(np.exp(end)), error(end)
    while hi - lo > 1e-3:  # the error falls with lambda
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if error(mid) > MAX_ANGLE_ERROR else (lo, mid)
    return float(np.exp(hi)), error(hi)


def smoother_for(n: int) -> WhittakerSmoother:
    return WhittakerSmoother(n, SMOOTHER_ORDER)
