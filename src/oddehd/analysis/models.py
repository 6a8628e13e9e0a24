"""The data behind the model figures (Figs 6-8, 14, the sweeps): the modulus on circles,
swimming, peaks, sweep points.

The functions take typed objects (``Filament``, ``NormalForm``); config sections become
those in :mod:`oddehd.analysis.config`.  They do no I/O, so that users can call them on
their own waveforms.
"""

from __future__ import annotations

import warnings

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..filament.elasticity import MIN_PHASE_FRACTION, modulus_on_circles
from ..errors import GeometryWarning
from ..data.shape_basis import basis_dataset
from ..filament.shape_basis import ShapeBasis
from ..filament.swimming import CircleGait, rotate, swim
from ..data.waveforms import travelling_wave
from .config import filament_of, modulus_arguments
from .peaks import modulus_peaks

if TYPE_CHECKING:
    from ..filament.hydrodynamics import Filament
    from ..stochastic.normal_form import NormalForm


def modulus_dataset(basis: ShapeBasis | xr.Dataset, filament: Filament, normal_form: NormalForm,
                    radii_over_limit_cycle: Sequence[float], n_phase: int,
                    nu_hat: npt.ArrayLike,
                    clamped: bool = False, progress: Callable[[int, int], None] | None = None,
                    min_phase_fraction: float = MIN_PHASE_FRACTION) -> xr.Dataset:
    """Odd-bending modulus on circles of the (q1, q2) plane for one model.

    Parameters
    ----------
    basis : ShapeBasis or xarray.Dataset
        Shape basis (:func:`oddehd.data.shape_basis.pca_basis`, or a basis file).
    filament : oddehd.filament.hydrodynamics.Filament
    normal_form : oddehd.stochastic.normal_form.NormalForm
        With a limit cycle (``ke < 0 < kn``).
    radii_over_limit_cycle : sequence of float
        Radii of the circles in units of the limit-cycle radius (the dataset's ``r``
        is absolute).
    n_phase : int
        Phase samples on each circle.
    nu_hat : array_like
        Wavenumbers (radians per flagellum length).
    clamped : bool
        Clamped base instead of a free swimmer.
    progress : callable, optional
        ``progress(done, total)`` after each phase sample.
    min_phase_fraction : float
        See :func:`oddehd.filament.elasticity.modulus_on_circles`.

    Returns
    -------
    xarray.Dataset
        :func:`oddehd.filament.elasticity.modulus_on_circles`, with the attribute
        ``limit_cycle_radius``.
    """
    r_lc = normal_form.limit_cycle_radius
    ds = modulus_on_circles(
        filament,
        ShapeBasis.from_dataset(basis),
        normal_form,
        radii=[r_lc * float(r) for r in radii_over_limit_cycle],
        n_phase=int(n_phase),
        nu_hat=nu_hat,
        clamped=bool(clamped),
        progress=progress,
        min_phase_fraction=float(min_phase_fraction),
    )
    ds.attrs["limit_cycle_radius"] = r_lc
    return ds


def swimming_dataset(basis: ShapeBasis | xr.Dataset, filament: Filament,
                     normal_form: NormalForm, n_beats: int, n_steps: int, n_snapshots: int,
                     initial_angle: float | None = None, clamped: bool = False) -> xr.Dataset:
    """Free swimming along the limit cycle, base starting at (0, 0).

    Parameters
    ----------
    basis : ShapeBasis or xarray.Dataset
    filament : oddehd.filament.hydrodynamics.Filament
    normal_form : oddehd.stochastic.normal_form.NormalForm
    n_beats, n_steps, n_snapshots : int
        Beats, RK4 steps per beat, centreline snapshots.
    initial_angle : float, optional
        Initial angle of the first link; ``None`` chooses it so that the net
        displacement points along -x (the swimmer moves to the left, as drawn in the
        paper), or 0 for a clamped base.  The dynamics commute with rotations, so this
        choice only rotates the whole trajectory.
    clamped : bool
    """
    gait = CircleGait.limit_cycle(ShapeBasis.from_dataset(basis), normal_form)
    n_beats = int(n_beats)

    ds = swim(
        filament,
        gait,
        t_end=n_beats * gait.period,
        n_steps=n_beats * int(n_steps),
        n_snapshots=int(n_snapshots),
        clamped=bool(clamped),
    )
    angle = initial_angle
    if angle is None:
        dx, dy = float(ds.x[-1] - ds.x[0]), float(ds.y[-1] - ds.y[0])
        angle = float(np.pi - np.arctan2(dy, dx)) if dx or dy else 0.0
    ds = rotate(ds, float(angle))
    ds.attrs["beat_period"] = gait.period
    ds.attrs["initial_angle"] = float(angle)
    return ds


def travelling_wave_basis(model: Mapping[str, Any], n_links: int | None = None) -> xr.Dataset:
    """PCA basis of a travelling-wave config section, optionally at another ``n_links``."""
    wave = model["waveform"]
    n = int(model["n_links"] if n_links is None else n_links)
    sigma = travelling_wave(n, 2 * np.pi * float(wave["wavenumber_over_2pi"]),
                            float(wave["amplitude"]), mean=float(wave["mean"]),
                            n_frames=int(wave["n_frames"]))
    return basis_dataset(sigma.to_dataset(), bool(model.get("scale_to_data_orbit", False)))


#: The sperm number at which a sweep's point is computed; the others follow from it.
REFERENCE_SPERM_NUMBER = 1.0
#: Variables of a sweep point proportional to the modulus, hence to Sp^4: the peak
#: heights (put on the sperm-number axis) and the fields kept once, divided by Sp^4.
HEIGHT_VARIABLES = ("odd_height", "even_height")
FIELD_VARIABLES = ("modulus_real", "modulus_imag", "K")


def sweep_point_dataset(model: Mapping[str, Any], wavenumber_over_2pi: float, n_links: int,
                        hydrodynamics: str = "rft",
                        resistance: Mapping[str, Any] | None = None,
                        sperm_number: float = REFERENCE_SPERM_NUMBER,
                        elastic_matrix: bool = False,
                        drag_ratio: float | None = None) -> xr.Dataset:
    """Modulus and its peaks for one point of a parameter sweep of a travelling-wave model.

    ``model`` is the config section (its own values of the swept parameters, if
    present, are replaced; ``drag_ratio`` None keeps the section's); ``hydrodynamics``
    is the name of the hydrodynamic model (the config's) and ``resistance`` its settings
    (:func:`oddehd.analysis.config.build_filament`; None: the paper's RFT).  The sperm
    number is not a sweep axis of the computation: at a prescribed waveform the shape
    resistance, hence the modulus, is proportional to ``xi_perp = Sp^4`` for every
    hydrodynamic model (RFT, Stokeslets and a head: each drag is linear in the
    viscosity), so a point is
    computed once, at ``sperm_number``, and :func:`at_sperm_numbers` gives the others.

    Returns
    -------
    xarray.Dataset
        The modulus on ``(r, nu_hat)`` and its peaks on ``r``, with the scalar
        coordinates of :data:`SWEEP_AXES`; the elastic matrices ``K`` on
        ``(r, s, s_prime)`` only with ``elastic_matrix`` (``n_links^2`` numbers a circle).
    """
    drag_ratio = float(model["drag_ratio"] if drag_ratio is None else drag_ratio)
    point: dict[str, Any] = dict(model) | {
        "sperm_number": float(sperm_number), "n_links": int(n_links),
        "resistance": dict(resistance or {}), "drag_ratio": drag_ratio}
    point["waveform"] = dict(model["waveform"]) | {
        "wavenumber_over_2pi": float(wavenumber_over_2pi)}
    basis = travelling_wave_basis(point)
    ds = modulus_dataset(basis, **modulus_arguments(filament_of(point), point["clamped"],
                                                    point["elasticity"], point["modulus"]))
    ds = ds.merge(modulus_peaks(ds))
    if not elastic_matrix:
        ds = ds.drop_vars(["K", "s", "s_prime"])
    ds.attrs["computed_at_sperm_number"] = float(sperm_number)
    attrs = {"wavenumber_over_2pi": {"long_name": "wavenumber of the waveform / 2 pi",
                                     "units": "1"},
             "n_links": {"long_name": "links of the filament", "units": "1"},
             "drag_ratio": {"long_name": "drag ratio xi_par / xi_perp", "units": "1"},
             "hydrodynamics": {"long_name": "hydrodynamic model (config name)"}}
    values = {"wavenumber_over_2pi": float(wavenumber_over_2pi), "n_links": int(n_links),
              "drag_ratio": drag_ratio, "hydrodynamics": str(hydrodynamics)}
    return ds.assign_coords({k: ((), v, attrs[k]) for k, v in values.items()})


#: Coordinates of a sweep point, in the order of the combined grid's dimensions.
SWEEP_AXES = ("wavenumber_over_2pi", "n_links", "drag_ratio", "hydrodynamics")


def sweep_block_dataset(model: Mapping[str, Any],
                        points: Sequence[tuple[float, int, float, str]],
                        resistances: Mapping[str, Mapping[str, Any]],
                        elastic_matrix: bool = False) -> xr.Dataset:
    """A block of sweep points computed in one process, on a ``point`` dimension.

    Parameters
    ----------
    model : mapping
        The config section (:func:`sweep_point_dataset`).
    points : sequence of (float, int, float, str)
        ``(wavenumber_over_2pi, n_links, drag_ratio, hydrodynamics name)`` of each
        point (:data:`SWEEP_AXES`).
    resistances : mapping
        Hydrodynamic model name -> its settings, for every name in ``points``.
    elastic_matrix : bool
        Keep the elastic matrices (:func:`sweep_point_dataset`).

    Returns
    -------
    xarray.Dataset
        Each point's variables on ``point``, its coordinates (:data:`SWEEP_AXES`) as
        coordinates on ``point``.  The many per-phase-sample warnings of a point (a
        self-crossing filament) are summed up in one warning per point and kind, naming
        the point; its count is ``n_excluded_phase_samples``.
    """
    out = []
    for nu, n, drag, name in points:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            out.append(sweep_point_dataset(model, nu, n, name, resistances[name],
                                           elastic_matrix=elastic_matrix, drag_ratio=drag))
        _summarise_warnings(caught, f"sweep point nu/2pi = {nu:g}, n_links = {n}, "
                                    f"drag ratio {drag:g}, {name}")
    ds = xr.concat([d.drop_vars(SWEEP_AXES) for d in out], dim="point", join="outer",
                   combine_attrs="drop_conflicts")
    return ds.assign_coords({axis: ("point", [d[axis].item() for d in out], out[0][axis].attrs)
                             for axis in SWEEP_AXES})


def _summarise_warnings(caught: Iterable[warnings.WarningMessage], where: str) -> None:
    """Re-issue recorded warnings once per category and message (phase samples of one
    kind counted), prefixed by ``where``."""
    by_kind: dict[tuple[type[Warning], str], list[warnings.WarningMessage]] = {}
    for w in caught:
        text = str(w.message)
        if issubclass(w.category, GeometryWarning):  # "r = 1.5, phase 0.491: why; ..."
            circle, _, rest = text.partition(", phase ")
            text = f"{circle}: phase samples left out ({rest.split(': ', 1)[-1].split(';')[0]})"
        by_kind.setdefault((w.category, text), []).append(w)
    for (category, text), found in by_kind.items():
        count = f" ({len(found)} of them)" if len(found) > 1 else ""
        warnings.warn(f"{where}: {text}{count}", category, stacklevel=3)


def sweep_grid(blocks: Sequence[xr.Dataset]) -> xr.Dataset:
    """Sweep blocks (:func:`sweep_block_dataset`) on the grid of :data:`SWEEP_AXES`.

    One concatenation and one unstacking: linear in the number of points.  A point
    missing from the product of the axes' values is NaN (an integer variable becomes
    float there).

    Raises
    ------
    ValueError
        When a point appears twice.
    """
    ds = xr.concat(list(blocks), dim="point", coords="different", compat="equals",
                   join="outer", combine_attrs="drop_conflicts")
    ds = ds.set_index(point=list(SWEEP_AXES))
    index = ds.indexes["point"]
    if index.has_duplicates:
        twice = index[index.duplicated()][0]
        raise ValueError(f"sweep point {dict(zip(SWEEP_AXES, twice))} appears twice")
    # Blocks read from files carry their on-disk encodings (a name 'rft' as 3 characters
    # would cut 'stokeslets_head' to 'sto' on writing): the grid is written afresh.
    return ds.unstack("point").drop_encoding().transpose(*SWEEP_AXES, ...)


def at_sperm_numbers(points: xr.Dataset, sperm_numbers: Sequence[float]) -> xr.Dataset:
    """Sweep points (:func:`sweep_point_dataset`) on a ``sperm_number`` axis, by the exact
    law modulus ∝ Sp^4.

    The peak heights get a ``sperm_number`` dimension; the fields (the modulus, and
    ``K`` if kept) are stored once, divided by Sp^4 (``modulus_real_over_sp4``, ...:
    multiply by Sp^4 for a sperm number), so that the sperm-number axis costs no space;
    peak positions and excluded samples do not depend on Sp.

    Parameters
    ----------
    points : xarray.Dataset
        Computed at the sperm number in its attribute ``computed_at_sperm_number``.
    sperm_numbers : sequence of float

    Returns
    -------
    xarray.Dataset
    """
    reference = float(points.attrs["computed_at_sperm_number"])
    sp = xr.DataArray(np.asarray(sperm_numbers, dtype=float), dims="sperm_number",
                      attrs={"long_name": "sperm number", "units": "1"})
    out = points.assign_coords(sperm_number=sp)
    for name in HEIGHT_VARIABLES:
        out[name] = (points[name] * (sp / reference) ** 4).transpose("sperm_number", ...)
        out[name].attrs = dict(points[name].attrs)
    for name in [n for n in FIELD_VARIABLES if n in points.data_vars]:
        reduced = points[name] / reference ** 4
        reduced.attrs = points[name].attrs | {
            "long_name": f"{points[name].attrs.get('long_name', name)} / Sp^4"}
        out = out.drop_vars(name).assign({f"{name}_over_sp4": reduced})
    out.attrs = {k: v for k, v in points.attrs.items() if k != "computed_at_sperm_number"}
    out.attrs["sperm_number_rule"] = (
        f"computed at Sp = {reference:g}; the peak heights at the other sperm numbers by "
        "modulus ~ Sp^4 (exact at a prescribed waveform); the fields *_over_sp4 are "
        "divided by Sp^4")
    return out
