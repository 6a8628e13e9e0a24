"""Provenance attributes, parameter hashes and atomic writes."""

import numpy as np
import xarray as xr

from oddehd.io import read_netcdf, write_netcdf
from oddehd.provenance import canonical_json, parameter_hash, with_provenance


def test_hash_ignores_key_order_and_sees_values():
    assert parameter_hash({"a": 1, "b": {"c": 2}}) == parameter_hash({"b": {"c": 2}, "a": 1})
    assert parameter_hash({"a": 1}) != parameter_hash({"a": 1.1})


def test_provenance_attributes(tmp_path):
    ds = xr.Dataset({"v": ("x", np.arange(3.0), {"units": "1", "long_name": "v"})})
    out = with_provenance(ds, {"sperm_number": 3.0}, "test", commit="abc")
    assert out.attrs["Conventions"].startswith("CF-1.")
    assert out.attrs["parameters"] == canonical_json({"sperm_number": 3.0})
    assert out.attrs["git_commit"] == "abc"
    assert "version_numpy" in out.attrs and "version_oddehd" in out.attrs
    assert ds.attrs == {}  # the input is not modified
    path = tmp_path / "sub" / "x.nc"
    write_netcdf(out, path)
    back = read_netcdf(path)
    assert back.attrs["parameters_sha256"] == parameter_hash({"sperm_number": 3.0})
    assert list(tmp_path.joinpath("sub").iterdir()) == [path]  # no temporary left behind


def test_failed_write_leaves_nothing(tmp_path):
    ds = xr.Dataset({"v": ("x", np.array([object()]))})  # not serialisable
    path = tmp_path / "bad.nc"
    try:
        write_netcdf(ds, path)
    except Exception:
        pass
    assert list(tmp_path.iterdir()) == []
