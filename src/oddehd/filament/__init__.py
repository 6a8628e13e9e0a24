"""Filament mechanics: the planar N-link filament, its hydrodynamics (resistive
force theory, regularized Stokeslets, a head), the intrinsic elasticity and the
odd-elastic modulus in a shape basis, free swimming (planar, and in 3-D with an
ellipsoidal head), the gauge (swimming formula) and the solvable
models of Sec. IV.  Imports nothing else of oddehd.
"""

from .._lazy import lazy_exports

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "kinematics": "link_angles centreline joint_positions segments_cross coordinate_twists",
    "hydrodynamics": "Filament viscosity spd_inverse",
    "shape_basis": "ShapeBasis",
    "resistance": "RFT Stokeslets RESISTANCE_MODELS",
    "stokeslets": ("regularized_stokeslet sphere_surface rigid_resistance spheroid_drag "
                   "cylinder_drag"),
    "elasticity": ("intrinsic_elasticity odd_elastic_modulus passive_bending_modulus "
                   "modulus_on_circles elastic_parts_on_circles ELASTIC_PARTS "
                   "MIN_PHASE_FRACTION"),
    ".errors": "GeometryWarning SparseCircleWarning",
    "units": "PN_UM2_PER_N_M2 drag_coefficients modulus_unit_pn_um2",
    "swimming": "CircleGait LineGait swim rotate",
    "head": "Ellipsoid ellipsoid_drag HUMAN_HEAD_UM",
    "polyline": "checked_nodes quadrature_points segment_points twist_maps",
    "swimming3d": ("body_resistance rigid_velocity_3d PhaseGait PeriodicGait periodic_twist "
                   "integrate_path swim_3d"),
    "gauge": "connection curvature mean_body_velocity",
    "solvable": "inverse_elasticity chain_elasticity integrate_chain filament_kernel",
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
