"""Hopf normal form written as nonlinear odd elasticity (paper Eqs. N11a-M11b).

In the apparent shape coordinates ``q`` the dynamics are ``q_dot = -K_hat(q) q``
with the 2x2 limit-cycle block

    K_hat_LC = (ke + kn r**2) delta + (ko + kno r**2) epsilon,   r**2 = q1**2 + q2**2,

``epsilon = [[0, 1], [-1, 0]]`` (Levi-Civita, ``epsilon_12 = +1``), and ``kd``
times the identity on the damped modes.  In polar coordinates
``r_dot = -(ke + kn r**2) r`` and ``theta_dot = ko + kno r**2``: for ``ko > 0``
the phase turns counter-clockwise in the (q1, q2) plane.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

#: Two-dimensional Levi-Civita symbol, epsilon_12 = +1.
EPSILON = np.array([[0.0, 1.0], [-1.0, 0.0]])


@dataclass(frozen=True)
class NormalForm:
    """Coefficients of the nonlinear odd elasticity.

    Parameters
    ----------
    ke, ko, kn, kno : float
        Even linear, odd linear, even nonlinear and odd nonlinear elasticity.
    kd : float
        Damping of the modes outside the (q1, q2) plane (non-negative).
    """

    ke: float = -1.0
    ko: float = 1.0
    kn: float = 1.0
    kno: float = 0.0
    kd: float = 0.0

    @classmethod
    def from_mapping(cls, elasticity: Mapping[str, Any]) -> NormalForm:
        """From a mapping (a config section) with ``ke, ko, kn`` and optional ``kno, kd``."""
        return cls(ke=float(elasticity["ke"]), ko=float(elasticity["ko"]),
                   kn=float(elasticity["kn"]), kno=float(elasticity.get("kno", 0.0)),
                   kd=float(elasticity.get("kd", 0.0)))

    def __post_init__(self) -> None:
        if self.kd < 0:
            raise ValueError(f"kd must be non-negative, got {self.kd!r}")

    @property
    def has_limit_cycle(self) -> bool:
        """True when ``ke < 0 < kn``: the origin is unstable and a circle is stable."""
        return self.ke < 0 < self.kn

    def _require_limit_cycle(self) -> None:
        if not self.has_limit_cycle:
            raise ValueError(
                f"a stable limit cycle needs ke < 0 < kn, got ke={self.ke!r}, kn={self.kn!r}"
            )

    @property
    def limit_cycle_radius(self) -> float:
        """``r_lc = sqrt(|ke| / kn)``."""
        self._require_limit_cycle()
        return float(np.sqrt(-self.ke / self.kn))

    def angular_velocity(self, r: npt.ArrayLike) -> np.ndarray:
        """Phase speed ``theta_dot = ko + kno r**2``."""
        return self.ko + self.kno * np.asarray(r) ** 2

    @property
    def limit_cycle_angular_velocity(self) -> float:
        """``omega_lc = ko + kno r_lc**2 = ko + kno |ke| / kn`` (from ``r_lc**2`` itself,
        not from the rounded square of ``r_lc``)."""
        self._require_limit_cycle()
        return float(self.ko + self.kno * (-self.ke / self.kn))

    @property
    def limit_cycle_period(self) -> float:
        """``T = 2 pi / |omega_lc|``."""
        return float(2.0 * np.pi / abs(self.limit_cycle_angular_velocity))

    def apparent_elasticity(self, q: npt.ArrayLike) -> np.ndarray:
        """Apparent elastic matrix ``K_hat(q)``.

        Parameters
        ----------
        q : array_like, shape (n,), n >= 2
            Apparent shape coordinates.

        Returns
        -------
        numpy.ndarray, shape (n, n)
        """
        q = np.asarray(q, dtype=float)
        if q.ndim != 1 or q.size < 2:
            raise ValueError(f"q must be a vector of length >= 2, got shape {q.shape}")
        r2 = q[0] ** 2 + q[1] ** 2
        k = self.kd * np.eye(q.size)
        k[:2, :2] = (self.ke + self.kn * r2) * np.eye(2) + (self.ko + self.kno * r2) * EPSILON
        return k

    def planar_drift(self, q1: npt.ArrayLike,
                     q2: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The (q1, q2) block of ``-K_hat(q) q``, elementwise on arrays of points:
        ``-(ke + kn r^2) q + (ko + kno r^2) J q`` with ``J q = (-q2, q1)``.  The one
        written form of the normal-form drift (the SDE's numba kernel keeps a copy for
        speed, held equal to this one by a test).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
        """
        q1, q2 = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)
        r2 = q1**2 + q2**2
        a, w = self.ke + self.kn * r2, self.ko + self.kno * r2
        return -a * q1 - w * q2, -a * q2 + w * q1

    def rate(self, q: npt.ArrayLike) -> np.ndarray:
        """``q_dot = -K_hat(q) q``."""
        return -self.apparent_elasticity(q) @ np.asarray(q, dtype=float)

    def radius(self, t: npt.ArrayLike, r0: float) -> np.ndarray:
        """Closed-form radius ``r(t)`` from ``r(0) = r0`` (logistic equation for r**2)."""
        t = np.asarray(t, dtype=float)
        u0 = r0**2
        if self.ke == 0:
            return np.sqrt(u0 / (1.0 + 2.0 * self.kn * u0 * t))
        g = np.exp(-2.0 * self.ke * t)
        return np.sqrt(u0 * g / (1.0 + self.kn * u0 * (g - 1.0) / -self.ke))

    def phase(self, t: npt.ArrayLike, r0: float, theta0: float = 0.0) -> np.ndarray:
        """Closed-form phase ``theta(t) = theta0 + ko t + kno int_0^t r**2``."""
        t = np.asarray(t, dtype=float)
        u0 = r0**2
        if self.ke == 0:
            integral = np.log1p(2.0 * self.kn * u0 * t) / (2.0 * self.kn)
        else:
            integral = np.log1p(self.kn * u0 * np.expm1(-2.0 * self.ke * t) / -self.ke) / (
                2.0 * self.kn
            )
        return theta0 + self.ko * t + self.kno * integral


def integrate_normal_form(normal_form: NormalForm, q0: npt.ArrayLike, t: npt.ArrayLike,
                          rtol: float = 1e-10, atol: float = 1e-12) -> xr.DataArray:
    """Integrate ``q_dot = -K_hat(q) q``.

    Parameters
    ----------
    normal_form : NormalForm
    q0 : array_like, shape (n,)
        Initial apparent shape coordinates.
    t : array_like
        Increasing output times, starting at the initial time.
    rtol, atol : float
        Tolerances of the adaptive DOP853 integrator.

    Returns
    -------
    xarray.DataArray
        ``q`` on dims (``time``, ``mode``).
    """
    from scipy.integrate import solve_ivp  # here: only this needs scipy.integrate

    t = np.asarray(t, dtype=float)
    q0 = np.asarray(q0, dtype=float)
    sol = solve_ivp(
        lambda _, q: normal_form.rate(q),
        (t[0], t[-1]),
        q0,
        method="DOP853",
        t_eval=t,
        rtol=rtol,
        atol=atol,
    )
    if not sol.success:
        raise RuntimeError(f"normal-form integration failed: {sol.message}")
    return xr.DataArray(
        sol.y.T,
        dims=("time", "mode"),
        coords={"time": t, "mode": np.arange(1, q0.size + 1)},
        name="q",
        attrs={"long_name": "apparent shape coordinates", "units": "1"},
    )
