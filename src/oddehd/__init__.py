"""oddehd: odd elastohydrodynamics of flagella (Ishimoto, Moreau & Yasuda).

Subpackages, by layer (each imports only those above it in this list):

- :mod:`oddehd.filament` - the N-link filament: kinematics, hydrodynamics (RFT,
  regularized Stokeslets, a head), intrinsic elasticity and the odd-elastic modulus,
  swimming, the gauge, the solvable models;
- :mod:`oddehd.stochastic` - the normal form, the noisy limit cycle's closed forms,
  its SDE simulator, the SFI fit (the ``inference`` extra);
- :mod:`oddehd.data` - users' waveforms, centrelines, prescribed waveforms, the PCA
  shape basis, synthetic microscopy records;
- :mod:`oddehd.figures` - the datasets behind each figure and the plots.

Beside them: :mod:`oddehd.io`, :mod:`oddehd.atomic`, :mod:`oddehd.provenance` (files
and their provenance), :mod:`oddehd.budget` (memory and time of a job),
:mod:`oddehd.script` and :mod:`oddehd.config_checks` (the workflow's glue),
:mod:`oddehd.cli` (the ``oddehd`` command).  The names a user needs are exported here,
imported on first use.
"""

from ._lazy import lazy_exports

__version__ = "0.1.0"

_EXPORTS = {
    "Filament": "filament.hydrodynamics",
    "modulus_on_circles": "filament.elasticity",
    "intrinsic_elasticity": "filament.elasticity",
    "odd_elastic_modulus": "filament.elasticity",
    "swim": "filament.swimming",
    "CircleGait": "filament.swimming",
    "NormalForm": "stochastic.normal_form",
    "NoisyLimitCycle": "stochastic.noise",
    "simulate": "stochastic.sde",
    "trajectories": "stochastic.sde",
    "fit_normal_form": "stochastic.inference",
    "load_waveform": "data.loaders",
    "WaveformError": "data.loaders",
    "data_waveform": "data.centreline",
    "travelling_wave": "data.waveforms",
    "pca_basis": "data.shape_basis",
    "basis_dataset": "data.shape_basis",
    "microscopy_record": "data.synthetic",
}
__all__ = ["__version__", *_EXPORTS]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
