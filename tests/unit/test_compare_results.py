"""tests/helpers/compare_results.py: the check that a refactoring moved no number."""

import numpy as np
import xarray as xr

from helpers.compare_results import differences


def _build(root, value, commit, image=b"png"):
    (root / "results" / "a").mkdir(parents=True)
    (root / "figures").mkdir()
    ds = xr.Dataset({"v": ("x", np.array([1.0, value]), {"units": "1"})},
                    attrs={"git_commit": commit, "code_sha256": commit * 2,
                           "waveform_code_sha256": commit, "title": "t"})
    ds.to_netcdf(root / "results" / "a" / "d.nc")
    (root / "figures" / "f.png").write_bytes(image)
    return root


def test_only_the_code_attributes_may_differ(tmp_path):
    a = _build(tmp_path / "a", 2.0, "abc")
    assert differences(a, _build(tmp_path / "b", 2.0, "def")) == []


def test_a_moved_number_a_changed_image_and_a_missing_file_are_reported(tmp_path):
    a = _build(tmp_path / "a", 2.0, "abc")
    b = _build(tmp_path / "b", 2.0 + 1e-15, "abc", image=b"other")
    (a / "results" / "a" / "extra.nc").write_bytes((a / "results" / "a" / "d.nc").read_bytes())
    lines = differences(a, b)
    assert [line.split(":")[0] for line in lines] == [
        "results/a/extra.nc", "figures/f.png", "results/a/d.nc"], lines
    assert "only in" in lines[0] and "images differ" in lines[1]
