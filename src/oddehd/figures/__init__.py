"""Figure assembly: the datasets behind each figure, from parameter mappings (a config
section), and the plots (a Dataset in, a Figure out).  The top layer of the library.
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "modulus_dataset": "models",
    "modulus_arguments": "config",
    "swimming_arguments": "config",
    "swimming_dataset": "models",
    "sweep_point_dataset": "models",
    "modulus_peaks": "models",
    "build_filament": "config",
    "travelling_wave_basis": "models",
    "nu_hat_grid": "config",
    "filament_of": "config",
    "FILAMENT_KEYS": "config",
    "swimming_formula_dataset": "verification",
    "convergence_dataset": "verification",
    "convergence_measures": "verification",
    "elastic_matrix_dataset": "verification",
    "ROUNDING_FLOOR": "verification",
    "noise_dataset": "noise_statistics",
    "noise_fit_dataset": "noise_fit",
    "trajectory_dataset": "limit_cycle",
    "plot_model_figure": "plotting",
    "plot_modulus": "plotting",
    "plot_waveforms": "plotting",
    "plot_fig2": "plotting",
    "plot_fig3": "plotting",
    "plot_fig5": "plotting",
    "plot_fig9": "plotting",
    "plot_fig10": "plotting",
    "plot_fig11": "plotting",
    "plot_fig12": "plotting",
    "plot_fig13": "plotting",
    "plot_fig14": "plotting",
    "plot_sweep": "plotting",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
