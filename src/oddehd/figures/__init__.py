"""Figure assembly: the datasets behind each figure, from parameter mappings (a config
section), and the plots (a Dataset in, a Figure out).  The top layer of the library.
"""

from .._lazy import lazy_exports

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "models": ("modulus_dataset swimming_dataset sweep_point_dataset sweep_block_dataset "
               "sweep_grid at_sperm_numbers modulus_peaks travelling_wave_basis "
               "REFERENCE_SPERM_NUMBER SWEEP_AXES"),
    "config": ("modulus_arguments swimming_arguments build_filament nu_hat_grid filament_of "
               "FILAMENT_KEYS"),
    "verification": ("swimming_formula_dataset convergence_dataset convergence_measures "
                     "elastic_matrix_dataset ROUNDING_FLOOR"),
    "noise_statistics": "noise_dataset",
    "noise_fit": "noise_fit_dataset",
    "limit_cycle": "trajectory_dataset",
    "plotting": ("plot_model_figure plot_modulus plot_waveforms plot_fig2 plot_fig3 plot_fig5 "
                 "plot_fig9 plot_fig10 plot_fig11 plot_fig12 plot_fig13 plot_fig14 plot_fig15 "
                 "plot_fig16 plot_sweep"),
    "one_cell": "one_cell_dataset TABLE",
    "modulus_from_data": "modulus_from_data true_modulus odd_peak BAND_LEVEL",
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
