"""From config sections to the typed objects the library takes: the one owner of each
key list.

The workflow's rules pass config sections (mappings) to their scripts, and the scripts
(and the ``oddehd`` command) turn them into a ``Filament``, a ``NormalForm``, a grid of
wavenumbers here, so that a key is read in one place.  The Snakefile reads the key lists
on every run, so the physics is imported inside the functions.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # imported inside the functions: the Snakefile reads this module
    from ..filament.hydrodynamics import Filament

__all__ = ["FILAMENT_KEYS", "NU_HAT_MAX_OVER_2PI", "N_NU_HAT", "filament_of", "build_filament",
           "nu_hat_grid", "modulus_arguments", "swimming_arguments"]


#: Keys of a model section that define its filament (:func:`build_filament`).
FILAMENT_KEYS = ("n_links", "sperm_number", "drag_ratio", "resistance")


def filament_of(section: Mapping[str, Any]) -> dict[str, Any]:
    """The filament settings of a model section (its :data:`FILAMENT_KEYS`)."""
    return {k: section[k] for k in FILAMENT_KEYS if k in section}


def build_filament(filament_settings: Mapping[str, Any],
                   elasticity: Mapping[str, Any]) -> Filament:
    """:class:`Filament` in the paper's units (``xi_perp = Sp**4 |ke| / |ko|``).

    ``filament_settings`` holds ``n_links``, ``sperm_number``, ``drag_ratio`` and
    optionally ``resistance``: the settings of a hydrodynamic model (an entry of the
    config's ``hydrodynamics`` table), a mapping with ``model`` (``"rft"`` or
    ``"stokeslets"``), ``head_radius``, ``filament_radius``, ``points_per_link``,
    ``head_points`` (absent: the paper's RFT without a head).
    """
    from ..filament.hydrodynamics import Filament

    hydro = dict(filament_settings.get("resistance") or {})
    options: dict[str, Any] = {key: cast(hydro[name]) for key, name, cast in (
        ("hydrodynamics", "model", str), ("head_radius", "head_radius", float),
        ("filament_radius", "filament_radius", float),
        ("points_per_link", "points_per_link", int), ("head_points", "head_points", int))
        if name in hydro}
    # The filament's sperm number is in the units of |ke| and 1/|ko| = 1: rescaled so
    # that xi_perp = Sp**4 |ke| / |ko| (a factor 1 for every figure of the paper).
    units = abs(float(elasticity["ke"]) / float(elasticity["ko"]))
    return Filament(
        n_links=int(filament_settings["n_links"]),
        sperm_number=float(filament_settings["sperm_number"]) * units**0.25,
        drag_ratio=float(filament_settings["drag_ratio"]),
        **options,
    )


#: The default nu_hat grid: 321 points on [-8 pi, 8 pi] (every default grid reads it).
NU_HAT_MAX_OVER_2PI = 4.0
N_NU_HAT = 321


def nu_hat_grid(nu_hat_max_over_2pi: float, n_nu_hat: int) -> np.ndarray:
    """Symmetric grid of ``nu_hat`` (radians per length), ``n_nu_hat`` points."""
    return 2.0 * np.pi * np.linspace(-nu_hat_max_over_2pi, nu_hat_max_over_2pi, n_nu_hat)


def modulus_arguments(filament_settings: Mapping[str, Any], clamped: bool,
                      elasticity: Mapping[str, Any], modulus: Mapping[str, Any]
                      ) -> dict[str, Any]:
    """Arguments of :func:`oddehd.analysis.models.modulus_dataset` from a model's config:
    its filament settings (:func:`build_filament`), ``clamped``, ``elasticity``
    (``ke, ko, kn, kno, kd``) and ``modulus`` (``radii`` in units of the limit cycle,
    ``n_phase``, ``nu_hat_max_over_2pi``, ``n_nu_hat``, ``min_phase_fraction``, default
    :data:`oddehd.filament.elasticity.MIN_PHASE_FRACTION`)."""
    from ..filament.elasticity import MIN_PHASE_FRACTION
    from ..stochastic.normal_form import NormalForm

    return {"filament": build_filament(filament_settings, elasticity),
            "normal_form": NormalForm.from_mapping(elasticity),
            "radii_over_limit_cycle": [float(r) for r in modulus["radii"]],
            "n_phase": int(modulus["n_phase"]),
            "nu_hat": nu_hat_grid(modulus["nu_hat_max_over_2pi"], modulus["n_nu_hat"]),
            "clamped": bool(clamped),
            "min_phase_fraction": float(modulus.get("min_phase_fraction", MIN_PHASE_FRACTION))}


def swimming_arguments(filament_settings: Mapping[str, Any], clamped: bool,
                       elasticity: Mapping[str, Any],
                       swimming: Mapping[str, Any]) -> dict[str, Any]:
    """Arguments of :func:`oddehd.analysis.models.swimming_dataset` from a model's config
    (``swimming``: ``n_beats``, ``n_steps``, ``n_snapshots``, ``initial_angle``)."""
    from ..stochastic.normal_form import NormalForm

    return {"filament": build_filament(filament_settings, elasticity),
            "normal_form": NormalForm.from_mapping(elasticity),
            "n_beats": int(swimming["n_beats"]), "n_steps": int(swimming["n_steps"]),
            "n_snapshots": int(swimming["n_snapshots"]),
            "initial_angle": swimming.get("initial_angle"), "clamped": bool(clamped)}
