"""CI figure checks: the data and the image behind every figure against committed baselines.

Refresh the baselines on purpose with ``python tests/refresh_baselines.py``.
"""

import shutil

import pytest
import xarray as xr
from matplotlib.testing.compare import compare_images

from helpers.workflow import edit_config, snakemake
from helpers.workflow import clone_built
from helpers.figure_data import BASELINE, FIGURES, compare, extract

pytestmark = pytest.mark.workflow
#: RMS tolerance (0-255 grey levels) of the image comparison; fonts are matplotlib's own.
IMAGE_RMS = 2.0


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_figure_data_matches_baseline(built_workflow, figure):
    baseline = xr.load_dataset(BASELINE / f"{figure}.nc")
    problems = compare(extract(built_workflow / "results", figure), baseline, figure)
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_figure_image_matches_baseline(built_workflow, figure, tmp_path):
    actual = tmp_path / f"{figure}.png"
    shutil.copy(built_workflow / "figures" / f"{figure}.png", actual)
    result = compare_images(str(BASELINE / "images" / f"{figure}.png"), str(actual), IMAGE_RMS)
    assert result is None, f"{figure}: {result}"


def test_a_ten_percent_sperm_number_change_is_reported(built_workflow, tmp_path):
    workdir = clone_built(built_workflow, tmp_path)
    edit_config(workdir, lambda c: c["sinusoidal"].update(sperm_number=3.3))
    snakemake(workdir, "figures/fig6_sinusoidal.png")
    baseline = xr.load_dataset(BASELINE / "fig6_sinusoidal.nc")
    problems = compare(extract(workdir / "results", "fig6_sinusoidal"), baseline,
                       "fig6_sinusoidal")
    assert problems and all(p.startswith("fig6_sinusoidal:") for p in problems)
    image = compare_images(str(BASELINE / "images" / "fig6_sinusoidal.png"),
                           str(workdir / "figures" / "fig6_sinusoidal.png"), IMAGE_RMS)
    assert image is not None and "fig6_sinusoidal" in image
    # The other branches are untouched.
    assert not compare(extract(workdir / "results", "fig7_chlamydomonas"),
                       xr.load_dataset(BASELINE / "fig7_chlamydomonas.nc"), "fig7_chlamydomonas")
