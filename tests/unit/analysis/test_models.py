"""Sweeps: the derived sperm-number axis (at_sperm_numbers), blocks of points computed in
one process (sweep_block_dataset) and their grid (sweep_grid)."""

import warnings

import numpy as np
import pytest
import xarray as xr
import yaml
from helpers.workflow import ROOT

from oddehd.errors import GeometryWarning, SparseCircleWarning
from oddehd.analysis.models import (at_sperm_numbers, sweep_block_dataset, sweep_grid,
                                   sweep_point_dataset)

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
RFT = {"model": "rft", "head_radius": 0.0}
STOKESLETS_HEAD = {"model": "stokeslets", "head_radius": 0.05, "filament_radius": 0.03,
                   "points_per_link": 3, "head_points": 40}


def small(model, n_phase=8):
    return CONFIG[model] | {"modulus": CONFIG[model]["modulus"] | {"n_phase": n_phase,
                                                                   "n_nu_hat": 41}}


@pytest.mark.parametrize("model, hydrodynamics", [
    ("sinusoidal", ("rft", RFT)), ("chlamydomonas", ("stokeslets_head", STOKESLETS_HEAD))])
def test_a_sperm_number_derived_by_the_sp4_law_equals_its_direct_computation(model,
                                                                           hydrodynamics):
    """A point computed at Sp = 2.7 directly against the reference computation scaled by
    (2.7 / Sp_ref)^4, for RFT and for Stokeslets with a head (clamped): equal to 1e-12 of
    the modulus's scale; positions equal to rounding, excluded samples identical."""
    section = small(model)
    reference = sweep_point_dataset(section, 1.0, 16, *hydrodynamics, elastic_matrix=True)
    derived = at_sperm_numbers(reference, [2.7])
    direct = sweep_point_dataset(section, 1.0, 16, *hydrodynamics, sperm_number=2.7,
                                 elastic_matrix=True)
    scale = float(np.abs(direct.modulus_imag).max())
    for name in ("odd_height", "even_height"):
        np.testing.assert_allclose(derived[name].isel(sperm_number=0), direct[name],
                                   rtol=0, atol=1e-12 * scale, err_msg=name)
    # The fields are kept once, divided by Sp^4 (K too: K = Q^-1 W K_hat W^-1).
    for name in ("modulus_real", "modulus_imag", "K"):
        field = direct[name]
        np.testing.assert_allclose(derived[f"{name}_over_sp4"] * 2.7 ** 4, field, rtol=0,
                                   atol=1e-12 * float(np.abs(field).max()), err_msg=name)
        assert "sperm_number" not in derived[f"{name}_over_sp4"].dims
    # A peak's position is refined from ratios of heights: the same to rounding.
    for name in ("odd_position", "even_position"):
        np.testing.assert_allclose(derived[name], direct[name], rtol=1e-12, err_msg=name)
        assert "sperm_number" not in derived[name].dims
    np.testing.assert_array_equal(derived.n_excluded_phase_samples,
                                  direct.n_excluded_phase_samples)
    assert "Sp^4" in derived.attrs["sperm_number_rule"]


POINTS = [(nu, n, 0.5, h) for nu in (1.5, 1.0) for n in (12, 16) for h in ("rft", "head")]
HYDRO = {"rft": RFT, "head": RFT | {"head_radius": 0.05}}


@pytest.fixture(scope="module")
def one_point_per_block():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return [sweep_block_dataset(small("sinusoidal"), [p], HYDRO) for p in POINTS]


def test_blocks_of_any_size_give_the_same_grid(one_point_per_block):
    """Points computed in blocks of 3 (in one process, in another order of the blocks)
    equal one point per block, bit for bit, on the grid of the three axes."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        blocks = [sweep_block_dataset(small("sinusoidal"), POINTS[i:i + 3], HYDRO)
                  for i in range(0, len(POINTS), 3)]
    a, b = sweep_grid(one_point_per_block), sweep_grid(blocks[::-1])
    xr.testing.assert_identical(a, b)
    assert dict(a.sizes) == {"wavenumber_over_2pi": 2, "n_links": 2, "drag_ratio": 1,
                             "hydrodynamics": 2, "r": 3, "nu_hat": 41}
    # Each grid point is the point computed alone.
    nu, n, drag, h = POINTS[5]
    alone = sweep_point_dataset(small("sinusoidal"), nu, n, h, HYDRO[h], drag_ratio=drag)
    cell = a.sel(wavenumber_over_2pi=nu, n_links=n, drag_ratio=drag, hydrodynamics=h)
    for name in alone.data_vars:
        np.testing.assert_array_equal(cell[name], alone[name], err_msg=name)


def test_a_point_twice_is_refused_and_a_missing_one_is_nan(one_point_per_block):
    with pytest.raises(ValueError, match="appears twice"):
        sweep_grid(one_point_per_block + one_point_per_block[:1])
    grid = sweep_grid(one_point_per_block[1:])
    missing = grid.sel(wavenumber_over_2pi=1.5, n_links=12, drag_ratio=0.5,
                       hydrodynamics="rft")
    assert np.all(np.isnan(missing.odd_height)) and grid.sizes["hydrodynamics"] == 2


def test_a_block_warns_once_per_point_and_kind():
    """A self-crossing circle warns once per phase sample inside the modulus; a block sums
    those up in one warning naming the point, and keeps the sparse circle's warning."""
    section = small("sinusoidal", n_phase=64)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = sweep_block_dataset(section, [(1.0, 40, 0.5, "rft")], HYDRO)
    geometry = [str(w.message) for w in caught if w.category is GeometryWarning]
    sparse = [str(w.message) for w in caught if w.category is SparseCircleWarning]
    excluded = int(ds.n_excluded_phase_samples.sel(r=1.5).item())
    assert excluded == 46
    assert geometry == ["sweep point nu/2pi = 1, n_links = 40, drag ratio 0.5, rft: r = 1.5: "
                        "phase samples left out (the filament crosses itself) "
                        f"({excluded} of them)"]
    assert len(sparse) == 1 and sparse[0].startswith("sweep point nu/2pi = 1, n_links = 40")


def test_the_summary_figure_has_a_column_per_setting_and_marks_the_points_left_out(
        one_point_per_block):
    """plot_sweep: two rows per (n_links, hydrodynamics) column; the line nu_hat = nu;
    the heights divided by Sp^4 (the same curve whatever the sperm numbers); a cross at
    the foot of both panels for each circle that is NaN."""
    from oddehd.figures.model import plot_sweep

    grid = sweep_grid(one_point_per_block)
    grid["odd_position"][dict(wavenumber_over_2pi=0, n_links=1, drag_ratio=0,
                              hydrodynamics=0, r=2)] = np.nan
    sweep = at_sperm_numbers(grid.assign_attrs(computed_at_sperm_number=1.0), [2.0, 3.0])
    fig = plot_sweep(sweep, "title")
    axes = np.array(fig.axes).reshape(2, 4)
    assert [ax.get_title().split(", ")[::2] for ax in axes[0]] == [
        ["n_links = 12", "head"], ["n_links = 12", "rft"], ["n_links = 16", "head"],
        ["n_links = 16", "rft"]]
    line = axes[0, 0].get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), line.get_ydata())
    reduced = axes[1, 0].get_lines()[0].get_ydata()  # odd height / Sp^4 at r = 0
    np.testing.assert_allclose(reduced, grid.odd_height.isel(
        n_links=0, drag_ratio=0, hydrodynamics=0, r=0), rtol=1e-12)
    for col in range(4):
        crosses = [ln for ax in axes[:, col] for ln in ax.get_lines()
                   if ln.get_marker() == "x"]
        assert len(crosses) == (2 if col == 2 else 0)
        assert all(list(ln.get_xdata()) == [1.0] for ln in crosses)


def test_blocks_read_from_files_give_a_grid_that_writes_whole_names(one_point_per_block,
                                                                    tmp_path):
    """A block read from NetCDF carries its on-disk encoding ('rft' as 3 characters);
    the grid's file must still hold 'head' whole, and equal the grid in memory."""
    from oddehd.io import read_netcdf, write_netcdf

    blocks = []
    for i, block in enumerate(one_point_per_block):
        write_netcdf(block, tmp_path / f"block{i}.nc")
        blocks.append(read_netcdf(tmp_path / f"block{i}.nc"))
    write_netcdf(sweep_grid(blocks), tmp_path / "grid.nc")
    grid = read_netcdf(tmp_path / "grid.nc")
    assert list(grid.hydrodynamics.values) == ["head", "rft"]
    xr.testing.assert_allclose(grid, sweep_grid(one_point_per_block), rtol=0, atol=0)


def test_the_drag_ratio_axis_is_the_sections_drag_ratio():
    """A point at drag ratio 0.8 is the section with drag_ratio 0.8 (and differs from 0.5:
    the axis changes the physics); None keeps the section's."""
    section = small("sinusoidal")
    swept = sweep_point_dataset(section, 1.5, 12, "rft", RFT, drag_ratio=0.8)
    direct = sweep_point_dataset(section | {"drag_ratio": 0.8}, 1.5, 12, "rft", RFT)
    default = sweep_point_dataset(section, 1.5, 12, "rft", RFT)
    xr.testing.assert_identical(swept, direct)
    assert float(default.drag_ratio) == section["drag_ratio"] == 0.5
    assert not np.allclose(swept.modulus_imag, default.modulus_imag, rtol=1e-3)


def test_elastic_matrices_on_request_on_the_union_of_joints():
    """With elastic_matrix, K is kept (divided by Sp^4); filaments of 12 and 16 links share
    a grid of joint positions, each NaN exactly where it has no joint."""
    section = small("sinusoidal")
    blocks = [sweep_block_dataset(section, [(1.5, n, 0.5, "rft")], HYDRO, elastic_matrix=True)
              for n in (12, 16)]
    grid = at_sperm_numbers(sweep_grid(blocks), [2.0])
    k = grid.K_over_sp4.isel(wavenumber_over_2pi=0, drag_ratio=0, hydrodynamics=0, r=1)
    for n, block in zip((12, 16), blocks):
        own = block.K.isel(point=0, r=1)
        np.testing.assert_array_equal(k.sel(n_links=n, s=own.s, s_prime=own.s_prime), own)
        assert int(np.isfinite(k.sel(n_links=n)).sum()) == (n - 1) ** 2
