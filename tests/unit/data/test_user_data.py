"""The user-data route of docs/waveform_formats.md, end to end on a synthetic beat."""

import numpy as np
import pytest
import xarray as xr

from oddehd.data.loaders import load_waveform
from oddehd.data.shape_basis import basis_dataset
from oddehd.data.centreline import data_waveform
from oddehd.analysis.models import modulus_dataset
from oddehd.filament.hydrodynamics import Filament
from oddehd.stochastic.normal_form import NormalForm


def test_documented_user_route(tmp_path):
    t = np.arange(40) * 0.01  # 40 frames at 100 frames/s, beat at 10 Hz
    s = np.linspace(0, 1, 60)
    psi = 0.5 * np.sin(2 * np.pi * (1.5 * s[None] - 10 * t[:, None]))
    ds = xr.Dataset({"tangent_angle": (("time", "s"), psi)},
                    coords={"time": ("time", t, {"units": "s"}), "s": s})
    ds.to_netcdf(tmp_path / "my_cell.nc")
    data = load_waveform(tmp_path / "my_cell.nc")
    sigma = data_waveform(data, n_links=40, smoothing_degree=5)
    basis = basis_dataset(sigma, scale_to_data_orbit=True)
    assert basis.attrs["phase_frequency"] == pytest.approx(10.0, rel=0.02)
    modulus = modulus_dataset(basis, Filament(40, sperm_number=3.0, drag_ratio=0.5),
                              NormalForm(ke=-1, ko=1, kn=1, kno=0, kd=0.1),
                              radii_over_limit_cycle=[1.0],
                              n_phase=16, nu_hat=2 * np.pi * np.linspace(-4, 4, 81))
    # A wave of 1.5 wavelengths: the non-reciprocal part peaks near nu_hat / 2 pi = 1.5.
    k = modulus.nu_hat / (2 * np.pi)
    peak = float(abs(k[modulus.modulus_imag.isel(r=0).argmax("nu_hat")]))
    assert 1.0 < peak < 2.0

