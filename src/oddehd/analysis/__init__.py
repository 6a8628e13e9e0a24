"""Analysis: from parameters or a record to the datasets the figures show.  The model's
modulus, swimming and sweep datasets (from a config section's parameter mappings), the
paper's checks (elastic matrix, swimming formula, convergence), the noisy limit cycle's
statistics and its fit to a record, the modulus in physical units from a record alone
with its bands, and the functions behind the ``oddehd`` command (``*_from_file``).
Imports the filament mechanics, the stochastic dynamics and the data, never the figures;
no plotting and no file I/O but the reading of a user's record.
"""

from .._lazy import lazy_exports

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "models": ("modulus_dataset swimming_dataset sweep_point_dataset sweep_block_dataset "
               "sweep_grid at_sperm_numbers travelling_wave_basis "
               "REFERENCE_SPERM_NUMBER SWEEP_AXES"),
    "config": ("modulus_arguments swimming_arguments build_filament nu_hat_grid filament_of "
               "FILAMENT_KEYS"),
    "verification": ("swimming_formula_dataset convergence_dataset convergence_measures "
                     "elastic_matrix_dataset ROUNDING_FLOOR"),
    "noise_statistics": "noise_dataset",
    "noise_fit": "noise_fit_dataset",
    "limit_cycle": "trajectory_dataset",
    "modulus_from_data": "modulus_from_data true_modulus N_DRAWS",
    "cycle_modulus": "limit_cycle_of cycle_modulus",
    "peaks": "modulus_extremum modulus_peaks EVEN_FLOOR",
    "bands": "BAND_LEVEL covariance_band bootstrap_band band_variables",
    "records": "modulus_from_file modulus_from_data_file noise_from_file",
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
