"""oddehd: odd elastohydrodynamics of flagella (Ishimoto, Moreau & Yasuda).

Modules, one per concept:

- :mod:`oddehd.hydrodynamics` - N-link resistive-force-theory filament, shape mobility Q
- :mod:`oddehd.normal_form` - Hopf normal form as nonlinear odd elasticity
- :mod:`oddehd.waveforms` - prescribed waveforms as relative angles
- :mod:`oddehd.shape_basis` - PCA basis, apparent coordinates q
- :mod:`oddehd.elasticity` - intrinsic elasticity K and the odd-elastic modulus
- :mod:`oddehd.swimming` - free swimming along a shape gait
- :mod:`oddehd.models` - parameter mappings to figure data (filament models, sweeps)
- :mod:`oddehd.verification` - data of the verification figures (Figs 3, 11, 12)
- :mod:`oddehd.noise`, :mod:`oddehd.sde` - the noisy limit cycle: closed forms, simulation
- :mod:`oddehd.noise_statistics` - both side by side (Figs 9, 10)
- :mod:`oddehd.inference` - the stochastic normal form fitted to data (SFI; Fig. 13)
- :mod:`oddehd.stokeslets` - regularized Stokeslets (the filament's other hydrodynamics)
- :mod:`oddehd.loaders`, :mod:`oddehd.centreline` - users' waveform data
- :mod:`oddehd.plotting` - figures (Dataset in, Figure out)
- :mod:`oddehd.io`, :mod:`oddehd.atomic`, :mod:`oddehd.provenance` - files and their provenance
"""

__version__ = "0.1.0"
