"""Stochastic dynamics: the Hopf normal form as nonlinear odd elasticity, the closed
forms of the noisy limit cycle (Appendices A, B), its SDE simulator, and the fit of
the stochastic normal form to a trajectory (SFI; the ``inference`` extra).  Imports
nothing else of oddehd.
"""

from .._lazy import lazy_exports

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "normal_form": "NormalForm integrate_normal_form",
    "noise": ("NoisyLimitCycle NOISE_MODELS check_noise small_noise_areal_velocity "
              "literal_tensor_radial_drift"),
    "sde": "simulate trajectories",
    "sde_kernels": "normal_draws",
    "trajectory": "check_trajectory check_time",
    ".errors": "WaveformError InferenceError InferenceWarning",
    "inference": "fit_normal_form fit_constants",
    "fit_result": "NormalFormFit",
    "fit_statistics": "areal_velocity",
    "measurement_noise": "recommended_estimator measurement_bias",
    "sfi": "prefer_cpu",
    "noise_models": "NoiseModel Estimator NOISE_MODEL_REGISTRY ESTIMATOR_REGISTRY",
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
