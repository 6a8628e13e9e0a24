"""The ``oddehd`` command: in-process through its entry point ``main`` (its exit status
and what it prints), and once as the installed command in a subprocess."""

import contextlib
import io
import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from helpers.cli import beat, oddehd_cli, trajectory_file
from oddehd.cli import main


def test_the_installed_command_runs():
    """The console script (pyproject's entry point) in a subprocess: status and output."""
    proc = subprocess.run([sys.executable, "-m", "oddehd.cli", "--version"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stdout.startswith("oddehd ")
    bad = subprocess.run([sys.executable, "-m", "oddehd.cli", "modulus", "missing.nc", "-o",
                          "x.nc"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr.strip() == (
        "oddehd: error: missing.nc: no such file")


def test_help_documents_every_option():
    out = oddehd_cli("modulus", "--help").stdout
    for option in ("--output", "--plot", "--sperm-number", "--clamped", "--n-links",
                   "--drag-ratio", "--kd", "--frame-rate", "--cell", "--smoothing-degree",
                   "--plane-angle", "--n-phase", "--nu-hat-max-over-2pi", "--n-nu-hat", "--quiet"):
        assert option in out
    assert "modulus" in oddehd_cli("--help").stdout


def test_modulus_of_a_waveform(tmp_path):
    out, png = tmp_path / "m.nc", tmp_path / "m.png"
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "--output", out, "--plot", png,
                  "--n-links", 30, "--n-phase", 8, "--n-nu-hat", 81)
    assert proc.returncode == 0, proc.stderr
    ds = xr.load_dataset(out)
    assert ds.modulus_imag.dims == ("r", "nu_hat")
    assert ds.attrs["phase_frequency"] == pytest.approx(5.0, rel=0.02)
    assert '"n_links":30' in ds.attrs["parameters"] and "git_commit" in ds.attrs
    k = ds.nu_hat / (2 * np.pi)
    assert 1.0 < abs(float(k[ds.modulus_imag.isel(r=0).argmax("nu_hat")])) < 2.0
    assert png.read_bytes().startswith(b"\x89PNG")
    clamped = oddehd_cli("modulus", tmp_path / "w.nc", "-o", tmp_path / "c.nc", "--clamped",
                     "--n-links", 30, "--n-phase", 8, "--n-nu-hat", 81)
    assert clamped.returncode == 0
    assert not np.allclose(xr.load_dataset(tmp_path / "c.nc").modulus_real, ds.modulus_real)


@pytest.mark.parametrize("make, message", [
    (lambda p: p / "missing.nc", "no such file"),
    (lambda p: (p / "bad.nc").write_bytes(b"garbage") and p / "bad.nc", "not a NetCDF file"),
    (lambda p: (p / "empty.nc").write_bytes(b"") or p / "empty.nc", "the file is empty"),
    (lambda p: beat(p / "w.nc", dims=("frame", "s")), "dims"),
    (lambda p: beat(p / "w.nc", n_frames=5), "too few frames"),
    (lambda p: beat(p / "w.nc", nan=True), "NaN"),
    (lambda p: beat(p / "w.nc", cycles=0.5), "not periodic"),
    (lambda p: beat(p / "w.nc", n_s=5), "w.nc: a smoothing degree of 5 needs more than the "
     "record's 5 tangent-angle samples per frame: give a degree below 5, or no smoothing"),
])
def test_bad_input_exits_with_one_line_and_writes_nothing(tmp_path, make, message):
    source = make(tmp_path)
    before = set(tmp_path.iterdir())
    proc = oddehd_cli("modulus", source, "-o", tmp_path / "out.nc", "--plot", tmp_path / "out.png",
                  "--n-links", 20, "--n-phase", 4)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oddehd: error:") and message in lines[0]
    assert set(tmp_path.iterdir()) == before


@pytest.mark.parametrize("args, message", [
    (["--n-links", "2"], "--n-links"), (["--sperm-number", "-1"], "--sperm-number"),
    (["--plot", "x.jpg"], "--plot"), (["--min-phase-fraction", "1.5"], "--min-phase-fraction"),
])
def test_bad_options(tmp_path, args, message):
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc", *args)
    assert proc.returncode == 2 and message in proc.stderr
    assert not (tmp_path / "o.nc").exists()


def test_version():
    import oddehd

    proc = oddehd_cli("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"oddehd {oddehd.__version__}"


@pytest.mark.parametrize("option, link", [("-o", "same"), ("-o", "symlink"), ("-o", "hardlink"),
                                          ("--plot", "symlink"), ("--plot", "hardlink")])
def test_output_that_is_the_input_is_refused(tmp_path, option, link):
    source = beat(tmp_path / "cell.nc")
    before, mtime = source.read_bytes(), source.stat().st_mtime_ns
    suffix = ".nc" if option == "-o" else ".png"
    target = source if link == "same" else tmp_path / f"{link}{suffix}"
    if link == "symlink":
        target.symlink_to(source)
    elif link == "hardlink":
        os.link(source, target)
    args = ["-o", target] if option == "-o" else ["-o", tmp_path / "out.nc", "--plot", target]
    proc = oddehd_cli("modulus", source, *args, "--n-links", 20, "--n-phase", 4)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{option if option != '-o' else '--output'} {target} is the " \
        f"input file {source}" in lines[0], lines
    assert source.read_bytes() == before and source.stat().st_mtime_ns == mtime
    assert not (tmp_path / "out.nc").exists()


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_outputs_get_the_mode_of_the_umask(tmp_path, umask, mode):
    out, png = tmp_path / "m.nc", tmp_path / "m.png"
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", out, "--plot", png,
                      "--n-links", 20, "--n-phase", 4, "--n-nu-hat", 21, umask=umask)
    assert proc.returncode == 0, proc.stderr
    for path in (out, png):
        assert stat.S_IMODE(path.stat().st_mode) == mode, path
    # An existing output is replaced (atomically), with the same mode.
    proc = oddehd_cli("modulus", tmp_path / "w.nc", "-o", out, "--n-links", 20, "--n-phase", 4,
                      "--n-nu-hat", 21)
    assert proc.returncode == 0 and xr.load_dataset(out).sizes["nu_hat"] == 21


def one_period(path, n_frames, fraction=1.0):
    """A beat sampled over ``fraction`` of one period at 1 Hz, end point left out."""
    t = np.linspace(0, fraction, n_frames, endpoint=False)
    s = np.linspace(0, 1, 50)
    psi = 0.5 * np.sin(2 * np.pi * (1.5 * s[None] - t[:, None]))
    xr.Dataset({"tangent_angle": (("time", "s"), psi)},
               coords={"time": ("time", t, {"units": "s"}), "s": s}).to_netcdf(path)
    return path


@pytest.mark.parametrize("n_frames", [16, 64])
def test_one_period_without_its_end_point_is_accepted(tmp_path, n_frames):
    out = tmp_path / "m.nc"
    proc = oddehd_cli("modulus", one_period(tmp_path / "w.nc", n_frames), "-o", out,
                      "--n-links", 20, "--n-phase", 4, "--n-nu-hat", 21)
    assert proc.returncode == 0, proc.stderr
    ds = xr.load_dataset(out)
    assert ds.attrs["cycles_in_record"] == pytest.approx(1.0, abs=1e-9)
    assert ds.attrs["phase_frequency"] == pytest.approx(1.0, rel=0.01)
    # One frame short of a period is still refused.
    short = oddehd_cli("modulus", one_period(tmp_path / "s.nc", n_frames - 1,
                                             (n_frames - 1) / n_frames),
                       "-o", tmp_path / "s_out.nc", "--n-links", 20, "--n-phase", 4)
    assert short.returncode == 2 and "not periodic" in short.stderr
    assert not (tmp_path / "s_out.nc").exists()


def test_a_still_waveform_is_no_beat(tmp_path):
    t = np.arange(40) / 100.0
    for name, frames in (("still", 40), ("static", 40)):
        x = np.tile(np.linspace(0, 1, 30), (frames, 1))
        y = 0.1 * x**2 if name == "still" else np.zeros_like(x)
        path = tmp_path / f"{name}.nc"
        xr.Dataset({"x": (("time", "point"), x), "y": (("time", "point"), y)},
                   coords={"time": ("time", t, {"units": "s"})}).to_netcdf(path)
        proc = oddehd_cli("modulus", path, "-o", tmp_path / "o.nc", "--n-links", 20)
        assert proc.returncode == 2
        assert proc.stderr.strip() == (f"oddehd: error: {path}: no beat: the shape does not "
                                       "change in time")
        assert not (tmp_path / "o.nc").exists()


def test_random_points_are_flagged(tmp_path):
    """Noise is accepted (it can cover 'a cycle'), but not silently: its beat frequency
    is uncertain (its phase and its spectrum disagree); without the denoising, also not a
    two-mode limit cycle (denoised, a few smooth modes of the noise hold most of it)."""
    rng = np.random.default_rng(7)
    t = np.arange(200) / 100.0
    x = np.tile(np.linspace(0, 1, 30), (200, 1))
    y = 0.05 * rng.standard_normal(x.shape)
    path = tmp_path / "noise.nc"
    xr.Dataset({"x": (("time", "point"), x), "y": (("time", "point"), y)},
               coords={"time": ("time", t, {"units": "s"})}).to_netcdf(path)
    out = tmp_path / "o.nc"
    for denoise in ("spline", "none"):
        proc = oddehd_cli("modulus", path, "-o", out, "--n-links", 20, "--n-phase", 4,
                          "--n-nu-hat", 21, "--smoothing-degree", 0, "--denoise", denoise)
        assert proc.returncode == 0, proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert lines and all(line.startswith("oddehd: warning:") for line in lines)
        assert any("the beat frequency is uncertain" in line for line in lines)
    (two_mode,) = [line for line in lines if "not a two-mode limit cycle" in line]
    fraction = xr.load_dataset(out).attrs["variance_two_modes"]
    assert fraction < 0.5 and f"{fraction:.0%}" in two_mode


def test_tangent_angle_arclength_outside_the_unit_interval_is_refused(tmp_path):
    t = np.arange(60) / 100.0
    s = np.linspace(0, 3, 50)
    psi = 0.5 * np.sin(2 * np.pi * (0.5 * s[None] - 5 * t[:, None]))
    path = tmp_path / "long.nc"
    xr.Dataset({"tangent_angle": (("time", "s"), psi)},
               coords={"time": ("time", t, {"units": "s"}), "s": s}).to_netcdf(path)
    proc = oddehd_cli("modulus", path, "-o", tmp_path / "o.nc")
    assert proc.returncode == 2
    assert "arclength s runs over [0, 3]" in proc.stderr and "within [0, 1]" in proc.stderr


def test_noise_of_a_trajectory(tmp_path):
    """In-process (SFI's compiled kernels are then shared with the other tests)."""


    out, png = tmp_path / "fit.nc", tmp_path / "fit.png"
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        status = main(["noise", str(trajectory_file(tmp_path / "q.nc")), "-o", str(out),
                       "--plot", str(png), "--estimator", "linear", "--noise",
                       "multiplicative"])
    assert status == 0, err.getvalue()
    ds = xr.load_dataset(out)
    for name in ("ke", "ko", "kn", "kno", "D_r", "D_theta", "J", "entropy_production_sfi",
                 "entropy_production_normal_form"):
        assert f"{name}_stderr" in ds and ds[name].attrs["units"] == "s-1", name
    truth = {"ke": -1.0, "ko": 1.0, "kn": 1.0, "kno": 0.5, "D_r": 0.1, "D_theta": 0.1}
    for name, value in truth.items():
        assert abs(float(ds[name].squeeze()) - value) < 4 * float(ds[f"{name}_stderr"].squeeze())
    assert "D" not in ds and list(ds.noise.values) == ["multiplicative"]
    assert '"command":"noise"' in ds.attrs["parameters"] and "code_sha256" in ds.attrs
    assert png.read_bytes().startswith(b"\x89PNG")


def _stable_focus(ds):
    """q of a damped rotation driven by noise: no limit cycle (ke > 0, kn about 0)."""
    rng = np.random.default_rng(3)
    dt = float(ds.time[1] - ds.time[0])
    q = np.zeros((ds.sizes["time"], 2))
    for k in range(1, q.shape[0]):
        a, b = q[k - 1]
        q[k] = q[k - 1] + dt * np.array([-a - 1.5 * b, 1.5 * a - b]) + np.sqrt(
            0.2 * dt) * rng.standard_normal(2)
    return ds.copy(data={"q": ds.q.copy(data=np.pad(q, ((0, 0), (0, ds.sizes["mode"] - 2))))})


def test_noise_without_a_limit_cycle_warns_and_flags_it(tmp_path):
    """A fit without a limit cycle (ke > 0) exits 0, but says so in one line for each
    noise model and marks the NaN numbers (limit_cycle_found = 0), as it does an
    entropy production that is NaN or negative (entropy_production_sfi_valid)."""
    out = tmp_path / "fit.nc"
    source = trajectory_file(tmp_path / "q.nc", focus=_stable_focus)
    proc = oddehd_cli("noise", source, "-o", out, "--estimator", "linear",
                      "--no-model-selection")
    assert proc.returncode == 0, proc.stderr
    ds = xr.load_dataset(out)
    assert np.all(ds.ke.values > 0)
    assert ds.limit_cycle_found.values.tolist() == [0, 0]
    assert np.all(np.isnan(ds.limit_cycle_radius)) and np.all(np.isnan(ds.J_normal_form))
    lines = [line for line in proc.stderr.splitlines() if "no limit cycle" in line]
    assert len(lines) == 2 and all(line.startswith("oddehd: warning: the ") for line in lines)
    assert "additive-noise fit (linear estimator) has no limit cycle (ke " in lines[0]
    assert " -0 " not in proc.stderr
    ep = float(ds.entropy_production_sfi)
    assert int(ds.entropy_production_sfi_valid) == int(np.isfinite(ep) and ep >= 0)
    assert ("SFI's entropy production is" in proc.stderr) == (not (np.isfinite(ep) and ep >= 0))


@pytest.mark.parametrize("change, message", [
    ({"drop": lambda ds: ds.rename(q="p")}, "or a trajectory 'q' on (time, mode)"),
    ({"dims": lambda ds: ds.rename(mode="m")}, "dims"),
    ({"nan": lambda ds: ds.where((ds.time != ds.time[7]) | (ds.mode != 2))}, "NaN"),
    ({"short": lambda ds: ds.isel(time=slice(0, 10))}, "too few samples"),
    ({"jitter": lambda ds: ds.assign_coords(time=ds.time * (1 + 1e-3 * np.sin(ds.time)))},
     "not uniformly sampled"),
    ({"back": lambda ds: ds.isel(time=[1, 0] + list(range(2, ds.sizes["time"])))},
     "not strictly increasing"),
    ({"one_mode": lambda ds: ds.isel(mode=[0])}, "need the two"),
])
def test_noise_bad_input_exits_with_one_line_and_writes_nothing(tmp_path, change, message):
    source = trajectory_file(tmp_path / "q.nc", n=200, **change)
    before = set(tmp_path.iterdir())
    proc = oddehd_cli("noise", source, "-o", tmp_path / "out.nc", "--plot", tmp_path / "o.png")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oddehd: error:") and message in lines[0]
    assert str(source) in lines[0]
    assert set(tmp_path.iterdir()) == before


def test_noise_refuses_to_overwrite_its_input_and_bad_options(tmp_path):
    source = trajectory_file(tmp_path / "q.nc", n=200)
    before = source.read_bytes()
    for args in (["-o", source], ["-o", tmp_path / "o.nc", "--noise", "pink"],
                 ["-o", tmp_path / "o.txt"]):
        proc = oddehd_cli("noise", source, *args)
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert source.read_bytes() == before and not (tmp_path / "o.nc").exists()


@pytest.mark.parametrize("option", ["--kd", "--drag-ratio", "--sperm-number",
                                    "--nu-hat-max-over-2pi", "--frame-rate", "--plane-angle"])
@pytest.mark.parametrize("value", ["inf", "nan", "-inf"])
def test_a_non_finite_option_is_refused_naming_it(tmp_path, option, value):
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc",
                      f"{option}={value}")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"oddehd: error: argument {option}: '{value}' is not a finite number "
        "(see oddehd modulus --help)"]
    assert not (tmp_path / "o.nc").exists()


def test_sizes_that_cannot_fit_in_memory_are_refused_at_once(tmp_path):
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc",
                      "--n-links", 100000)
    assert proc.returncode == 2
    line, = proc.stderr.strip().splitlines()
    assert line.startswith("oddehd: error: --n-links 100000 with --n-phase 64 needs about "
                           "1.17 TiB of memory (this machine has ")
    assert not (tmp_path / "o.nc").exists()


@pytest.mark.parametrize("args, message", [
    (["--n-bootstrap", "10000000"], "--n-bootstrap 10000000 needs about 48.4 GiB of memory"),
    (["--seed", "-1"], "--seed must be >= 0, got -1"),
    (["--bending-rigidity", "1e4", "1e3"], "--bending-rigidity needs 0 < LOW < HIGH"),
])
def test_from_data_sizes_and_ranges_refused_at_once(tmp_path, args, message):
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc",
                      "--from-data", "--viscosity", "0.0007", *args)
    assert proc.returncode == 2
    line, = proc.stderr.strip().splitlines()
    assert line.startswith(f"oddehd: error: {message}"), line
    assert not (tmp_path / "o.nc").exists()


def test_too_few_samples_for_the_smoothings_error_is_refused_before_the_fit(tmp_path):
    """--from-data also smooths at two degrees more (the smoothing's systematic error):
    a record with samples for the degree asked but not for that one is refused at once,
    naming both, before the denoising and the tracking noise."""
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc", n_s=7), "-o", tmp_path / "o.nc",
                      "--from-data", "--viscosity", "0.0007", "--flagellum-length", "46")
    assert proc.returncode == 2
    line, = proc.stderr.strip().splitlines()
    assert line == (f"oddehd: error: {tmp_path / 'w.nc'}: a smoothing degree of 5 is also "
                    "fitted at 7 (the smoothing's systematic error), which needs more than "
                    "the record's 7 tangent-angle samples per frame: give a degree below 5, "
                    "or no smoothing"), line
    assert not (tmp_path / "o.nc").exists()


def test_a_long_bootstrap_is_announced_before_it_starts(tmp_path):
    """10^5 replicates (about a day) fit in memory: a warning with the time, then the
    work (here it stops at the record's first check: too short for a bootstrap)."""
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc",
                      "--from-data", "--viscosity", "0.0007", "--n-bootstrap", "100000")
    first = proc.stderr.splitlines()[0]
    assert first.startswith("oddehd: warning: --n-bootstrap 100000: about 1.16 days of "
                            "computing"), proc.stderr


@pytest.mark.parametrize("option", ["--output", "--plot"])
@pytest.mark.parametrize("where, message", [
    (lambda d, suffix: (d / f"folder{suffix}").mkdir() or d / f"folder{suffix}",
     "is a directory"),
    (lambda d, suffix: Path("/proc") / f"out{suffix}", "cannot write in /proc"),
    (lambda d, suffix: d / "missing" / f"o{suffix}", "no folder"),
])
def test_an_output_that_cannot_be_written_is_refused_before_computing(tmp_path, option, where,
                                                                      message):
    source = beat(tmp_path / "w.nc")
    if option == "--output":
        args = ["-o", where(tmp_path, ".nc")]
    else:
        args = ["-o", tmp_path / "o.nc", "--plot", where(tmp_path, ".png")]
    before = sorted(tmp_path.rglob("*"))
    proc = oddehd_cli("modulus", source, *args, "--n-links", 20, "--n-phase", 4)
    assert proc.returncode == 2, proc.stderr
    line, = proc.stderr.strip().splitlines()
    assert line.startswith(f"oddehd: error: {option}") and message in line, line
    assert sorted(tmp_path.rglob("*")) == before


def _in_a_full_file_system(code, size="256k"):
    """Run Python ``code`` with ``FULL`` a folder on a tmpfs of ``size`` (a user and mount
    namespace: no root needed where unprivileged namespaces are allowed)."""
    import shutil

    script = (f"mkdir -p /tmp/oddehd-full && mount -t tmpfs -o size={size} tmpfs "
              f"/tmp/oddehd-full && FULL=/tmp/oddehd-full {sys.executable} -c \"$0\"")
    if shutil.which("unshare") is None:
        return None
    proc = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", "sh", "-c",
                           script, code], capture_output=True, text=True, timeout=600)
    if "mount:" in proc.stderr or "unshare:" in proc.stderr:
        return None
    return proc


def test_a_full_disk_is_reported_as_a_full_disk(tmp_path, monkeypatch):
    """Writing a NetCDF file onto a full file system (netCDF4 says "NetCDF: HDF error"):
    one OSError, errno ENOSPC, "no space left on device", no temporary file left.  On a
    real 256 KiB tmpfs where the machine allows it, and always with the same failure
    injected (a writer that raises as netCDF4 does, and no free space)."""
    import errno

    from oddehd import atomic, io as oddehd_io

    source = beat(tmp_path / "w.nc")
    code = ("import os, errno, numpy as np, xarray as xr\n"
            "from oddehd.io import write_netcdf\n"
            "p = os.environ['FULL'] + '/big.nc'\n"
            "ds = xr.Dataset({'v': ('x', np.random.default_rng(0).random(200000))})\n"
            "try:\n    write_netcdf(ds, p)\n"
            "except OSError as e:\n"
            "    print(e.errno == errno.ENOSPC, e, sorted(os.listdir(os.environ['FULL'])))\n")
    real = _in_a_full_file_system(code)
    if real is not None:
        assert real.stdout.startswith("True ") and "no space left on device" in real.stdout, (
            real.stdout + real.stderr)
        assert real.stdout.rstrip().endswith("[]")
    monkeypatch.setattr(atomic, "free_bytes", lambda folder: 0)
    monkeypatch.setattr(xr.Dataset, "to_netcdf",
                        lambda self, path, **kw: (open(path, "wb").write(b"x"),
                                                  (_ for _ in ()).throw(
                                                      RuntimeError("NetCDF: HDF error"))))
    with pytest.raises(OSError) as err:
        oddehd_io.write_netcdf(xr.Dataset({"v": ("x", [1.0])}), tmp_path / "o.nc")
    assert err.value.errno == errno.ENOSPC and "no space left on device" in str(err.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.nc"]
    proc = oddehd_cli("modulus", source, "-o", tmp_path / "o.nc")
    assert proc.returncode == 2 and "--output" in proc.stderr
    assert "no space left on device" in proc.stderr
    # The disk fills during the run (free at the check, full at the write): status 2
    # too, as the README says, one line, nothing written.
    calls = []
    monkeypatch.setattr(atomic, "free_bytes", lambda folder: calls.append(folder) or (
        2**40 if len(calls) == 1 else 0))
    proc = oddehd_cli("modulus", source, "-o", tmp_path / "o.nc")
    assert len(calls) >= 2 and proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith("oddehd: error: ")
    assert "no space left on device" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.nc"]


def _with_gap(path, seconds=5.0):
    ds = xr.load_dataset(path)
    t = ds.time.values.copy()
    t[30:] += seconds
    ds.assign_coords(time=("time", t, {"units": "s"})).to_netcdf(path)
    return path


@pytest.mark.parametrize("command", ["modulus", "noise"])
def test_a_gap_in_time_is_refused_naming_the_file_and_the_gap(tmp_path, command):
    source = _with_gap(beat(tmp_path / "w.nc"))
    proc = oddehd_cli(command, source, "-o", tmp_path / "o.nc", "--n-links", 20)
    assert proc.returncode == 2
    line, = proc.stderr.strip().splitlines()
    assert f"{source}: the record has a gap in time: 5.01 s between t = 0.29 and 5.3 s" in line
    assert not (tmp_path / "o.nc").exists()


@pytest.mark.parametrize("make, message", [
    (lambda p: p, "is a directory, not a data file"),
    (lambda p: "/dev/null", "is not a regular file"),
    (lambda p: (p / "v73.mat").write_bytes(
        b"MATLAB 7.3 MAT-file, Platform: GLNXA64".ljust(512, b" ") + b"\x89HDF\r\n\x1a\n"
        + bytes(64)) and p / "v73.mat", "a MATLAB v7.3 (HDF5) file, which is not supported: "
                                        "save it as v7"),
])
@pytest.mark.parametrize("command", ["modulus", "noise"])
def test_an_input_that_is_no_data_file_is_named_for_what_it_is(tmp_path, make, message,
                                                               command):
    source = make(tmp_path)
    proc = oddehd_cli(command, source, "-o", tmp_path / "o.nc", "--frame-rate", 90)
    assert proc.returncode == 2
    line, = proc.stderr.strip().splitlines()
    assert line.startswith(f"oddehd: error: {source}: {message}"), line


def test_a_dependencys_warning_is_one_line(tmp_path, monkeypatch):
    """A warning from a dependency (SFI's RuntimeWarning of a zero force, say) is one
    line with its category and origin, not Python's two-line form with source."""
    import functools
    import warnings

    from oddehd.analysis import records

    original = records.modulus_from_file

    @functools.wraps(original)  # the parser reads its docstring
    def warning_first(*args, **kw):
        warnings.warn("a dependency's\n  two-line warning", RuntimeWarning, stacklevel=1)
        return original(*args, **kw)

    monkeypatch.setattr(records, "modulus_from_file", warning_first)
    proc = oddehd_cli("modulus", beat(tmp_path / "w.nc"), "-o", tmp_path / "o.nc", "--quiet")
    assert proc.returncode == 0, proc.stderr
    line, = [x for x in proc.stderr.splitlines() if "dependency" in x]
    assert line.startswith("oddehd: warning: a dependency's two-line warning (RuntimeWarning "
                           "at test_cli.py:"), line
    assert all(x.startswith("oddehd: ") for x in proc.stderr.splitlines()), proc.stderr


def test_help_prints_no_doubled_percent():
    proc = oddehd_cli("modulus", "--help")
    assert proc.returncode == 0 and "95 % bands" in proc.stdout and "%%" not in proc.stdout


def test_a_record_counting_frames_takes_the_frame_rate(tmp_path):
    """A tangent-angle NetCDF whose time counts frames (no units) is told to give the
    frame rate, naming the option; given, it is used (the run goes on to the fit)."""
    ds = xr.load_dataset(beat(tmp_path / "w.nc"))
    frames = tmp_path / "frames.nc"
    ds.assign_coords(time=("time", np.arange(ds.sizes["time"]) * 1.0)).to_netcdf(frames)
    args = ["modulus", frames, "-o", tmp_path / "o.nc", "--from-data", "--viscosity", "0.0007",
            "--flagellum-length", "46", "--n-links", "20", "--n-phase", "8", "--quiet"]
    proc = oddehd_cli(*args)
    assert proc.returncode == 2
    assert proc.stderr.strip() == (
        f"oddehd: error: {frames}: the time is not in seconds (no units): give the frame rate "
        "(--frame-rate FPS; frame_rate= in the library), or a time coordinate in s; the "
        "fitted rates need it")
    given = oddehd_cli(*args, "--frame-rate", "100")
    assert "not in seconds" not in given.stderr
