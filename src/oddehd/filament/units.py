"""Physical units of the odd-bending modulus inferred from data.

The library computes with a flagellum of length 1 and ``xi_perp = Sp**4``.  In the
inverse problem ``K = Q^{-1}(sigma) W K_hat W^{-1}`` the shape resistance
``Q^{-1}`` is a torque per angular velocity, which for a filament of length ``L``
with drag ``xi_perp`` per length scales as ``xi_perp L^3`` (forces ``xi_perp L``
times velocities ``L`` per radian, times lever arms ``L``).  With ``Sp = 1`` the
library's ``Q^{-1}`` is that of ``xi_perp = 1, L = 1``, and with ``K_hat`` in s^-1
(the constants fitted to a record) ``K`` is in units of ``xi_perp L^3 / s`` = N m,
a torque per radian; the modulus ``sum K / dl e^(...) dl^2 = sum K dl e^(...)``
carries one more ``L``: ``xi_perp L^4 / s`` = N m^2, the unit of a bending
rigidity.  No sperm number and no bending rigidity enter.  docs/odd_modulus_from_data.md works this
through; the functions here are the two factors.
"""

from __future__ import annotations

__all__ = ["PN_UM2_PER_N_M2", "drag_coefficients", "modulus_unit_pn_um2"]

#: 1 N m^2 in pN um^2.
PN_UM2_PER_N_M2 = 1e24


def drag_coefficients(viscosity_pa_s: float, length_um: float,
                      radius_um: float) -> tuple[float, float]:
    """RFT drag coefficients per unit length of a flagellum, in N s m^-2.

    The project's slender-body mapping (:func:`oddehd.filament.hydrodynamics.viscosity`):
    a straight flagellum has the drag of the prolate spheroid of semi-axes ``L / 2``
    and ``a`` (Chwang & Wu 1975), spread uniformly over its length.

    Parameters
    ----------
    viscosity_pa_s : float
    length_um, radius_um : float
        Flagellum length and radius (micrometres).

    Returns
    -------
    (float, float)
        ``xi_perp``, ``xi_par``.
    """
    from .stokeslets import spheroid_drag

    for name, value in (("viscosity", viscosity_pa_s), ("flagellum length", length_um),
                        ("flagellum radius", radius_um)):
        if not value > 0:
            raise ValueError(f"the {name} must be positive, got {value!r}")
    if not radius_um < length_um / 2:
        raise ValueError(f"the flagellum radius ({radius_um} um) must be below half its "
                         f"length ({length_um} um)")
    length = length_um * 1e-6
    par, perp, _ = spheroid_drag(length, radius_um * 1e-6, viscosity_pa_s)
    return perp / length, par / length


def modulus_unit_pn_um2(xi_perp: float, length_um: float) -> float:
    """pN um^2 per unit of the modulus computed with ``Sp = 1``, length 1 and
    ``K_hat`` in s^-1: ``xi_perp L^4`` (N s m^-2 times m^4 is N m^2 s)."""
    return float(xi_perp) * (length_um * 1e-6) ** 4 * PN_UM2_PER_N_M2
