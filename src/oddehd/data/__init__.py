"""Data: reading users' waveforms (MATLAB, NetCDF, CSV), centrelines to relative
angles (3-D projection, the Dresdner-Katz model), prescribed waveforms, the PCA shape
basis, and synthetic microscopy records with known constants.  Imports the filament's
kinematics and the SDE, never the figures.
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "load_waveform": "loaders",
    "load_trajectory": "loaders",
    "validate_waveform": "loaders",
    "WaveformError": "loaders",
    "MissingVariableError": "loaders",
    "WaveformWarning": "loaders",
    "relative_angles": "centreline",
    "sigma_from_tangent": "centreline",
    "project_to_plane": "centreline",
    "best_projection_angle": "centreline",
    "dresdner_katz": "centreline",
    "data_waveform": "centreline",
    "dresdner_katz_waveform": "centreline",
    "travelling_wave": "waveforms",
    "shape_dataarray": "waveforms",
    "pca_basis": "shape_basis",
    "project": "shape_basis",
    "circle_shapes": "shape_basis",
    "phase_frequency": "shape_basis",
    "scale_to_mean_orbit": "shape_basis",
    "basis_dataset": "shape_basis",
    "microscopy_record": "synthetic",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
