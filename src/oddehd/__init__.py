"""oddehd: odd elastohydrodynamics of flagella (Ishimoto, Moreau & Yasuda).

Subpackages, by layer (each imports only those above it in this list):

- :mod:`oddehd.filament` - the N-link filament: kinematics, hydrodynamics (RFT,
  regularized Stokeslets, a head), intrinsic elasticity and the odd-elastic modulus,
  swimming, the gauge, the solvable models;
- :mod:`oddehd.stochastic` - the normal form, the noisy limit cycle's closed forms,
  its SDE simulator, the SFI fit (the ``inference`` extra);
- :mod:`oddehd.data` - users' waveforms, centrelines, prescribed waveforms, the PCA
  shape basis, synthetic microscopy records;
- :mod:`oddehd.analysis` - the datasets behind each figure: the model's modulus,
  swimming and sweeps, the checks, the noise statistics and fits, the modulus from a
  record with its bands, and the ``*_from_file`` functions behind the command;
- :mod:`oddehd.figures` - the plots, and the arrangement of datasets into figures.

Beside them: :mod:`oddehd.io`, :mod:`oddehd.atomic`, :mod:`oddehd.provenance` (files
and their provenance), :mod:`oddehd.budget` (memory and time of a job),
:mod:`oddehd.script` and :mod:`oddehd.config_checks` (the workflow's glue),
and :mod:`oddehd.cli` (the ``oddehd`` command).  The names a user needs are exported here,
imported on first use.
"""

from ._lazy import lazy_exports

__version__ = "0.1.0"

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "filament.hydrodynamics": "Filament",
    "filament.elasticity": "modulus_on_circles intrinsic_elasticity odd_elastic_modulus",
    "filament.swimming": "swim CircleGait",
    "stochastic.normal_form": "NormalForm",
    "stochastic.noise": "NoisyLimitCycle",
    "stochastic.sde": "simulate trajectories",
    "stochastic.inference": "fit_normal_form",
    "stochastic.fit_result": "NormalFormFit",
    "data.loaders": "load_waveform",
    "errors": "WaveformError",
    "data.denoise": "denoise_centrelines",
    "data.frames": "body_frame",
    "data.record": "prepare_record",
    "data.centreline": "data_waveform",
    "data.waveforms": "travelling_wave",
    "filament.shape_basis": "ShapeBasis",
    "data.shape_basis": "pca_basis basis_dataset",
    "data.synthetic": "microscopy_record",
    "analysis.modulus_from_data": "modulus_from_data",
    "analysis.records": "modulus_from_data_file",
}
_NAMES, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
__all__ = ["__version__", *_NAMES]
