"""Data: reading users' waveforms (MATLAB, NetCDF, CSV), denoising a tracker's
centrelines, bringing a laboratory-frame record into the cell's frame, centrelines to
relative angles (3-D projection, the Dresdner-Katz model), the beat's frequency and
direction, prescribed waveforms, the PCA shape basis, and synthetic microscopy records
with known constants.  Imports the filament's
kinematics and the SDE, never the figures.
"""

from .._lazy import lazy_exports

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "loaders": "load_waveform load_trajectory",
    "waveform_checks": "validate_waveform HEAD_VECTORS",
    ".errors": "WaveformError MissingVariableError FrameError WaveformWarning DenoiseWarning",
    "denoise": "denoise_centrelines csaps_centrelines DENOISE_METHODS",
    "smoother": "WhittakerSmoother",
    "noise_model": "noise_spectrum tracking_noise_model error_spectrum",
    "frames": "body_frame frame_evidence roll_from_beat FRAMES",
    "record": "prepare_record PreparedRecord",
    "beat": "beat_diagnostics spectral_frequency wave_direction mode_direction",
    "centreline": ("relative_angles sigma_from_tangent project_to_plane best_projection_angle "
                   "dresdner_katz data_waveform dresdner_katz_waveform tangent_samples "
                   "check_smoothing_degree"),
    "waveforms": "travelling_wave shape_dataarray",
    "shape_basis": "pca_basis phase_frequency basis_dataset",
    "synthetic": "microscopy_record public_record_twin true_basis TangentShape",
    "synthetic_errors": "TrackerErrors LabMotion",
    "tracking": ("LENGTH_UNITS length_scale_um centreline_length_um tracking_noise "
                 "simulated_error measurement_noise shapes_as_centrelines record_noise"),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
