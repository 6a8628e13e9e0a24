"""Filament mechanics: the planar N-link filament, its hydrodynamics (resistive
force theory, regularized Stokeslets, a head), the intrinsic elasticity and the
odd-elastic modulus, free swimming, the gauge (swimming formula) and the solvable
models of Sec. IV.  Imports nothing else of oddehd.
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "link_angles": "kinematics",
    "centreline": "kinematics",
    "joint_positions": "kinematics",
    "segments_cross": "kinematics",
    "Filament": "hydrodynamics",
    "viscosity": "hydrodynamics",
    "spd_inverse": "hydrodynamics",
    "coordinate_twists": "kinematics",
    "RFT": "resistance",
    "Stokeslets": "resistance",
    "RESISTANCE_MODELS": "resistance",
    "regularized_stokeslet": "stokeslets",
    "sphere_surface": "stokeslets",
    "rigid_resistance": "stokeslets",
    "spheroid_drag": "stokeslets",
    "cylinder_drag": "stokeslets",
    "GeometryWarning": "elasticity",
    "intrinsic_elasticity": "elasticity",
    "odd_elastic_modulus": "elasticity",
    "modulus_on_circles": "elasticity",
    "CircleGait": "swimming",
    "LineGait": "swimming",
    "swim": "swimming",
    "rotate": "swimming",
    "connection": "gauge",
    "curvature": "gauge",
    "mean_body_velocity": "gauge",
    "inverse_elasticity": "solvable",
    "chain_elasticity": "solvable",
    "integrate_chain": "solvable",
    "filament_kernel": "solvable",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
