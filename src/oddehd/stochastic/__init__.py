"""Stochastic dynamics: the Hopf normal form as nonlinear odd elasticity, the closed
forms of the noisy limit cycle (Appendices A, B), its SDE simulator, and the fit of
the stochastic normal form to a trajectory (SFI; the ``inference`` extra).  Imports
nothing else of oddehd.
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "NormalForm": "normal_form",
    "integrate_normal_form": "normal_form",
    "NoisyLimitCycle": "noise",
    "NOISE_MODELS": "noise",
    "check_noise": "noise",
    "small_noise_areal_velocity": "noise",
    "literal_tensor_radial_drift": "noise",
    "simulate": "sde",
    "trajectories": "sde",
    "normal_draws": "sde",
    "WaveformError": "trajectory",
    "check_trajectory": "trajectory",
    "check_time": "trajectory",
    "fit_normal_form": "inference",
    "areal_velocity": "inference",
    "InferenceError": "inference",
    "InferenceWarning": "inference",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
