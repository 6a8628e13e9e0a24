"""From parameter mappings (one config section) to the data behind a figure.

These functions assemble the physics modules; they do no I/O, so that users
can call them on their own waveforms.
"""

from __future__ import annotations

import numpy as np

from .elasticity import modulus_on_circles
from .hydrodynamics import Filament
from .normal_form import NormalForm, integrate_normal_form
from .shape_basis import pca_basis, project
from .swimming import CircleGait, swim


def build_normal_form(elasticity):
    """:class:`NormalForm` from a mapping with ``ke, ko, kn`` and optional ``kno, kd``."""
    return NormalForm(
        ke=float(elasticity["ke"]),
        ko=float(elasticity["ko"]),
        kn=float(elasticity["kn"]),
        kno=float(elasticity.get("kno", 0.0)),
        kd=float(elasticity.get("kd", 0.0)),
    )


def build_filament(filament, elasticity):
    """:class:`Filament` in the paper's units (``xi_perp = Sp**4 |ke| / |ko|``).

    ``filament`` holds ``n_links``, ``sperm_number`` and ``drag_ratio``.
    """
    return Filament(
        n_links=int(filament["n_links"]),
        sperm_number=float(filament["sperm_number"]),
        drag_ratio=float(filament["drag_ratio"]),
        ke_over_ko=abs(float(elasticity["ke"]) / float(elasticity["ko"])),
    )


def nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat):
    """Symmetric grid of ``nu_hat`` (radians per length), ``n_nu_hat`` points."""
    return 2.0 * np.pi * np.linspace(-nu_hat_max_over_2pi, nu_hat_max_over_2pi, n_nu_hat)


def basis_dataset(waveform):
    """PCA basis of ``waveform.sigma`` with the data's apparent coordinates ``q``."""
    basis = pca_basis(waveform.sigma)
    basis["q"] = project(waveform.sigma, basis)
    return basis


def modulus_dataset(basis, filament, clamped, elasticity, modulus):
    """Odd-bending modulus on the configured circles for one model.

    Parameters
    ----------
    basis : xarray.Dataset
        Shape basis (:func:`oddehd.shape_basis.pca_basis`).
    filament : mapping
        ``n_links, sperm_number, drag_ratio`` (:class:`oddehd.hydrodynamics.Filament`).
    clamped : bool
        Clamped base instead of a free swimmer.
    elasticity : mapping
        ``ke, ko, kn, kno, kd``.
    modulus : mapping
        ``radii, n_phase, nu_hat_max_over_2pi, n_nu_hat``.

    Returns
    -------
    xarray.Dataset
    """
    return modulus_on_circles(
        build_filament(filament, elasticity),
        basis,
        build_normal_form(elasticity),
        radii=[float(r) for r in modulus["radii"]],
        n_phase=int(modulus["n_phase"]),
        nu_hat=nu_hat_grid(modulus["nu_hat_max_over_2pi"], modulus["n_nu_hat"]),
        clamped=bool(clamped),
    )


def swimming_dataset(basis, filament, elasticity, swimming):
    """Free swimming along the limit cycle, base starting at (0, 0).

    ``swimming`` holds ``n_beats``, ``n_steps`` (per beat), ``n_snapshots`` and
    ``initial_angle``, the initial angle of the first link; ``None`` chooses it
    so that the net displacement points along -x (the swimmer moves to the
    left, as drawn in the paper).  The dynamics commute with rotations, so
    this choice only rotates the whole trajectory.
    """
    filament = build_filament(filament, elasticity)
    gait = CircleGait.limit_cycle(basis, build_normal_form(elasticity))
    n_beats = int(swimming["n_beats"])

    def run(angle):
        return swim(
            filament,
            gait,
            t_end=n_beats * gait.period,
            n_steps=n_beats * int(swimming["n_steps"]),
            n_snapshots=int(swimming["n_snapshots"]),
            angle=angle,
        )

    angle = swimming.get("initial_angle")
    if angle is None:
        trial = run(0.0)
        dx, dy = float(trial.x[-1] - trial.x[0]), float(trial.y[-1] - trial.y[0])
        angle = float(np.pi - np.arctan2(dy, dx)) if dx or dy else 0.0
    ds = run(float(angle))
    ds.attrs["beat_period"] = gait.period
    ds.attrs["initial_angle"] = float(angle)
    return ds


def trajectory_dataset(elasticity, q0, t_end, n_times):
    """Normal-form trajectory from ``q0`` (Fig. 5 inset), with the limit-cycle radius."""
    normal_form = build_normal_form(elasticity)
    q = integrate_normal_form(normal_form, q0, np.linspace(0.0, float(t_end), int(n_times)))
    ds = q.to_dataset()
    ds.attrs["limit_cycle_radius"] = normal_form.limit_cycle_radius
    ds.attrs["limit_cycle_period"] = normal_form.limit_cycle_period
    return ds
