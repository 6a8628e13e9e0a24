"""The closed forms of each noise model's steady state (paper Appendices A and B), one
class per model, held by its :data:`~oddehd.stochastic.noise_models.NOISE_MODEL_REGISTRY`
entry; :class:`~oddehd.stochastic.noise.NoisyLimitCycle` reads them from there.  The
formulas and their measures are stated in :mod:`oddehd.stochastic.noise`.

Each method takes the noisy limit cycle (``ke, ko, kn, kno, D_r, D_theta`` and its
``moment``); nothing here branches on a model's name.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from scipy.special import erfcx, gammaln

__all__ = ["AdditiveForms", "MultiplicativeForms"]

#: A :class:`~oddehd.stochastic.noise.NoisyLimitCycle` (not imported: it imports these).
Cycle = Any


class AdditiveForms:
    """``q_dot = -K_hat q + sqrt(2 D) zeta`` (Appendix B): the areal density
    ``N exp(-ke r^2 / 2D - kn r^4 / 4D)``, moments by recurrence."""

    def collapses_to_origin(self, lc: Cycle) -> bool:
        return False

    def singular_at_origin(self, lc: Cycle) -> bool:
        return False

    def normalisation(self, lc: Cycle) -> float:
        """``N_st`` of Eq. N07b (areal density at the origin), overflow-safe."""
        d, z = lc.D_r, lc.ke / (2.0 * np.sqrt(lc.D_r * lc.kn))
        return float(1.0 / (np.pi * np.sqrt(np.pi * d / lc.kn) * erfcx(z)))

    def radial_density(self, lc: Cycle, r: np.ndarray) -> np.ndarray:
        return 2.0 * np.pi * r * self.areal_density(lc, r)

    def areal_density(self, lc: Cycle, r: np.ndarray) -> np.ndarray:
        return self.normalisation(lc) * np.exp(-lc.ke * r**2 / (2 * lc.D_r)
                                               - lc.kn * r**4 / (4 * lc.D_r))

    def peak_radius(self, lc: Cycle, measure: str) -> float:
        if measure == "areal":
            return float(np.sqrt(max(-lc.ke, 0.0) / lc.kn))
        # maximise r exp(-U/D): kn r^4 + ke r^2 - D = 0
        u = (-lc.ke + np.sqrt(lc.ke**2 + 4 * lc.kn * lc.D_r)) / (2 * lc.kn)
        return float(np.sqrt(u))

    def moment(self, lc: Cycle, n: int) -> float:
        if n % 2:
            raise ValueError("additive moments are implemented for even n")
        alpha, beta = lc.ke / (2 * lc.D_r), lc.kn / (4 * lc.D_r)
        m = [1.0, (np.pi * self.normalisation(lc) - alpha) / (2 * beta)]
        for k in range(1, n // 2):
            m.append((k * m[k - 1] - alpha * m[k]) / (2 * beta))
        return float(m[n // 2])

    def entropy_production(self, lc: Cycle) -> float:
        """``<r^2 f_theta^2> / D``."""
        return float(lc.work_rate / lc.D_r)


class MultiplicativeForms:
    """Noise on the parameters (Ma et al.; Graham): with ``a = |ke| / D_r`` and
    ``b = kn / (2 D_r)`` the radial density ``2 b^(a/2) r^(a-1) exp(-b r^2) / Gamma(a/2)``."""

    def collapses_to_origin(self, lc: Cycle) -> bool:
        """``ke >= 0``: the steady state is delta(r) (Eq. N24a)."""
        return bool(lc.ke >= 0)

    def singular_at_origin(self, lc: Cycle) -> bool:
        """``D_r > |ke|`` (``a < 1``): the radial density diverges at r = 0."""
        return bool(lc.ke < 0 and lc.D_r > -lc.ke)

    def ab(self, lc: Cycle) -> tuple[float, float]:
        if self.collapses_to_origin(lc):
            raise ValueError(
                f"multiplicative noise with ke = {lc.ke} >= 0: the steady state is a delta "
                "at the origin (Eq. N24a), with no density"
            )
        return -lc.ke / lc.D_r, lc.kn / (2.0 * lc.D_r)

    def normalisation(self, lc: Cycle) -> float:
        raise ValueError("normalisation N_st (Eq. N07b) is the additive model's")

    def radial_density(self, lc: Cycle, r: np.ndarray) -> np.ndarray:
        a, b = self.ab(lc)
        with np.errstate(divide="ignore"):
            log_p = (np.log(2.0) + 0.5 * a * np.log(b) - gammaln(a / 2) + (a - 1) * np.log(r)
                     - b * r**2)
        p = np.exp(log_p)
        if a < 1 and np.any(r == 0):
            warnings.warn("radial density is singular at r = 0 (D_r > |ke|)", stacklevel=3)
            p = np.where(r == 0, np.inf, p)
        elif a == 1:
            p = np.where(r == 0, 2.0 * np.sqrt(b) / np.exp(gammaln(0.5)), p)
        return p

    def areal_density(self, lc: Cycle, r: np.ndarray) -> np.ndarray:
        a, b = self.ab(lc)
        with np.errstate(divide="ignore", invalid="ignore"):
            p = self.radial_density(lc, np.where(r == 0, 1.0, r)) / (2.0 * np.pi * r)
        # r^(a-2) at the origin: infinite for a < 2, b / pi for a = 2, zero above.
        at_origin = np.inf if a < 2 else (b / np.pi if a == 2 else 0.0)
        return np.where(r == 0, at_origin, p)

    def peak_radius(self, lc: Cycle, measure: str) -> float:
        a, b = self.ab(lc)
        shift = 1 if measure == "radial" else 2
        if a <= shift:
            raise ValueError(f"the {measure} density is singular (or flat) at the origin for "
                             f"D_r = {lc.D_r} >= |ke| / {shift}: no maximum at r > 0")
        return float(np.sqrt((a - shift) / (2 * b)))

    def moment(self, lc: Cycle, n: int) -> float:
        a, b = self.ab(lc)
        return float(np.exp(gammaln((a + n) / 2) - gammaln(a / 2)) / b ** (n / 2))

    def entropy_production(self, lc: Cycle) -> float:
        """``<f_theta^2> / D_theta`` (the angular diffusion is ``r^2 D_theta``)."""
        ko, kno = lc.ko, lc.kno
        if self.collapses_to_origin(lc):
            return float(ko**2 / lc.D_theta)
        return float(lc._mean_poly([ko**2, 2 * ko * kno, kno**2]) / lc.D_theta)

