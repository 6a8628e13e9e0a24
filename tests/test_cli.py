"""The ``oddehd`` command, driven in a subprocess."""

import subprocess
import sys

import numpy as np
import pytest
import xarray as xr


def oddehd(*args):
    return subprocess.run([sys.executable, "-m", "oddehd.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def beat(path, n_frames=60, cycles=3.0, nan=False, dims=("time", "s")):
    t = np.arange(n_frames) / 100.0
    s = np.linspace(0, 1, 50)
    psi = 0.5 * np.sin(2 * np.pi * (1.5 * s[None] - cycles * 100 / n_frames * t[:, None]))
    if nan:
        psi[3, 4] = np.nan
    xr.Dataset({"tangent_angle": (dims, psi)},
               coords={dims[0]: (dims[0], t, {"units": "s"}), dims[1]: s}).to_netcdf(path)
    return path


def test_help_documents_every_option():
    out = oddehd("modulus", "--help").stdout
    for option in ("--output", "--plot", "--sperm-number", "--clamped", "--n-links",
                   "--drag-ratio", "--kd", "--frame-rate", "--cell", "--smoothing-degree",
                   "--plane-angle", "--n-phase", "--nu-hat-max", "--n-nu-hat", "--quiet"):
        assert option in out
    assert "modulus" in oddehd("--help").stdout


def test_modulus_of_a_waveform(tmp_path):
    out, png = tmp_path / "m.nc", tmp_path / "m.png"
    proc = oddehd("modulus", beat(tmp_path / "w.nc"), "--output", out, "--plot", png,
                  "--n-links", 30, "--n-phase", 8, "--n-nu-hat", 81)
    assert proc.returncode == 0, proc.stderr
    ds = xr.load_dataset(out)
    assert ds.modulus_imag.dims == ("r", "nu_hat")
    assert ds.attrs["phase_frequency"] == pytest.approx(5.0, rel=0.02)
    assert '"n_links":30' in ds.attrs["parameters"] and "git_commit" in ds.attrs
    k = ds.nu_hat / (2 * np.pi)
    assert 1.0 < abs(float(k[ds.modulus_imag.isel(r=0).argmax("nu_hat")])) < 2.0
    assert png.read_bytes().startswith(b"\x89PNG")
    clamped = oddehd("modulus", tmp_path / "w.nc", "-o", tmp_path / "c.nc", "--clamped",
                     "--n-links", 30, "--n-phase", 8, "--n-nu-hat", 81)
    assert clamped.returncode == 0
    assert not np.allclose(xr.load_dataset(tmp_path / "c.nc").modulus_real, ds.modulus_real)


@pytest.mark.parametrize("make, message", [
    (lambda p: p / "missing.nc", "no such file"),
    (lambda p: (p / "bad.nc").write_bytes(b"garbage") and p / "bad.nc", "not a readable NetCDF"),
    (lambda p: beat(p / "w.nc", dims=("frame", "s")), "dims"),
    (lambda p: beat(p / "w.nc", n_frames=5), "too few frames"),
    (lambda p: beat(p / "w.nc", nan=True), "NaN"),
    (lambda p: beat(p / "w.nc", cycles=0.5), "not periodic"),
])
def test_bad_input_exits_with_one_line_and_writes_nothing(tmp_path, make, message):
    source = make(tmp_path)
    before = set(tmp_path.iterdir())
    proc = oddehd("modulus", source, "-o", tmp_path / "out.nc", "--plot", tmp_path / "out.png",
                  "--n-links", 20, "--n-phase", 4)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oddehd: error:") and message in lines[0]
    assert set(tmp_path.iterdir()) == before


@pytest.mark.parametrize("args, message", [
    (["--n-links", "2"], "--n-links"), (["--sperm-number", "-1"], "--sperm-number"),
    (["--plot", "x.jpg"], "--plot"),
])
def test_bad_options(tmp_path, args, message):
    proc = oddehd("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc", *args)
    assert proc.returncode == 2 and message in proc.stderr
    assert not (tmp_path / "o.nc").exists()
