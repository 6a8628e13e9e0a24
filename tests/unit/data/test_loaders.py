"""Waveform loaders: every format round-trips, every bad input fails with a clear reason."""

import numpy as np
import pandas as pd
import pytest
import scipy.io as sio
import xarray as xr

from oddehd.data.loaders import load_waveform
from oddehd.errors import WaveformError


def arc_frames(n_frames=12, n_points=30):
    """Planar centrelines: arcs of time-varying curvature, (time, point)."""
    s = np.linspace(0, 1, n_points)
    kappa = 2.0 * np.sin(2 * np.pi * np.arange(n_frames) / n_frames)[:, None] + 0.1
    x = np.sin(kappa * s) / kappa
    y = (1 - np.cos(kappa * s)) / kappa
    return x, y, 0.1 * x * y


def write_mat(path, x, y, z=None, cell=None):
    arrays = {"X": x.T, "Y": y.T} | ({} if z is None else {"Z": z.T})
    if cell is not None:
        for key, value in arrays.items():
            cells = np.empty((1, 5), dtype=object)
            for i in range(5):
                cells[0, i] = np.zeros((0, 0))
            cells[0, cell] = value
            arrays[key] = cells
    sio.savemat(path, arrays)


@pytest.mark.parametrize("cell", [None, 3])
def test_matlab_round_trip(tmp_path, cell):
    x, y, z = arc_frames()
    write_mat(tmp_path / "w.mat", x, y, z, cell)
    ds = load_waveform(tmp_path / "w.mat", frame_rate=50.0)
    np.testing.assert_allclose(ds.x, x)
    np.testing.assert_allclose(ds.z, z)
    np.testing.assert_allclose(ds.time, np.arange(12) / 50.0)
    assert ds.time.attrs["units"] == "s"


def test_netcdf_and_csv_round_trip(tmp_path):
    x, y, _ = arc_frames()
    t = np.arange(12) * 0.02
    ds = xr.Dataset({"x": (("time", "point"), x), "y": (("time", "point"), y)},
                    coords={"time": t})
    ds.to_netcdf(tmp_path / "w.nc")
    np.testing.assert_allclose(load_waveform(tmp_path / "w.nc").y, y)
    rows = [(ti, p, x[i, p], y[i, p]) for i, ti in enumerate(t) for p in range(x.shape[1])]
    pd.DataFrame(rows, columns=["time", "point", "x", "y"]).to_csv(tmp_path / "w.csv", index=False)
    back = load_waveform(tmp_path / "w.csv")
    np.testing.assert_allclose(back.x.transpose("time", "point"), x)
    s = np.linspace(0.01, 0.99, 20)
    psi = np.outer(np.sin(t), s)
    rows = [(ti, sj, psi[i, j]) for i, ti in enumerate(t) for j, sj in enumerate(s)]
    pd.DataFrame(rows, columns=["time", "s", "tangent_angle"]).to_csv(tmp_path / "a.csv",
                                                                      index=False)
    np.testing.assert_allclose(load_waveform(tmp_path / "a.csv").tangent_angle, psi)


def bad_mat(tmp_path, **arrays):
    sio.savemat(tmp_path / "bad.mat", arrays)
    return tmp_path / "bad.mat"


@pytest.mark.parametrize("make, match", [
    (lambda p: bad_mat(p, X=np.zeros((30, 12)), Y=np.zeros((29, 12))), "shapes differ"),
    (lambda p: bad_mat(p, X=np.zeros((30, 12))), "missing variable 'Y'"),
    (lambda p: bad_mat(p, X=np.ones((30, 5)), Y=np.ones((30, 5))), "too few frames: 5"),
    (lambda p: bad_mat(p, X=np.full((30, 12), np.nan), Y=np.ones((30, 12))), "NaN"),
    (lambda p: bad_mat(p, X=np.zeros((30, 12, 2)), Y=np.zeros((30, 12, 2))), "must be 2-D"),
])
def test_bad_matlab_files(tmp_path, make, match):
    with pytest.raises(WaveformError, match=match):
        load_waveform(make(tmp_path), frame_rate=90.0)


def test_other_bad_inputs(tmp_path):
    with pytest.raises(WaveformError, match="no such file"):
        load_waveform(tmp_path / "missing.nc")
    (tmp_path / "w.txt").write_text("1 2 3")
    with pytest.raises(WaveformError, match="unknown waveform format"):
        load_waveform(tmp_path / "w.txt")
    (tmp_path / "corrupt.nc").write_bytes(b"not netcdf at all")
    with pytest.raises(WaveformError, match="not a NetCDF file .it begins with neither"):
        load_waveform(tmp_path / "corrupt.nc")
    (tmp_path / "empty.nc").write_bytes(b"")
    with pytest.raises(WaveformError) as empty:
        load_waveform(tmp_path / "empty.nc")
    assert str(empty.value).endswith("empty.nc: the file is empty (0 bytes), not a NetCDF file")
    (tmp_path / "cut.nc").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 40)  # a cut file
    with pytest.raises(WaveformError, match="not a readable NetCDF"):
        load_waveform(tmp_path / "cut.nc")
    x, y, _ = arc_frames()
    write_mat(tmp_path / "w.mat", x, y)
    given = r"give the frame rate \(--frame-rate FPS; frame_rate= in the library\)"
    with pytest.raises(WaveformError, match=given):
        load_waveform(tmp_path / "w.mat")
    xr.Dataset({"x": (("time", "point"), x)}).to_netcdf(tmp_path / "nox.nc")
    with pytest.raises(WaveformError, match="missing variable"):
        load_waveform(tmp_path / "nox.nc")
    t = np.arange(12.0)
    t[5] = t[4]
    xr.Dataset({"x": (("time", "point"), x), "y": (("time", "point"), y)},
               coords={"time": t}).to_netcdf(tmp_path / "t.nc")
    with pytest.raises(WaveformError, match="not strictly increasing"):
        load_waveform(tmp_path / "t.nc")
    pd.DataFrame({"time": [0, 0], "point": [0, 0], "x": [1, 1], "y": [2, 2]}).to_csv(
        tmp_path / "dup.csv", index=False)
    with pytest.raises(WaveformError, match="duplicate"):
        load_waveform(tmp_path / "dup.csv")
    pd.DataFrame({"time": [0], "x": [1]}).to_csv(tmp_path / "cols.csv", index=False)
    with pytest.raises(WaveformError, match="missing columns"):
        load_waveform(tmp_path / "cols.csv")


def test_ambiguous_matlab_cells(tmp_path):
    x, y, _ = arc_frames()
    cells = np.empty((1, 2), dtype=object)
    cells[0, 0], cells[0, 1] = x.T, x.T
    sio.savemat(tmp_path / "two.mat", {"X": cells, "Y": cells})
    with pytest.raises(WaveformError, match="cells \\[0, 1\\]"):
        load_waveform(tmp_path / "two.mat", frame_rate=1.0)
    np.testing.assert_allclose(load_waveform(tmp_path / "two.mat", 1.0, cell=1).x, x)


def _cells(value, index=7, size=30):
    cells = np.empty((1, size), dtype=object)
    for i in range(size):
        cells[0, i] = np.zeros((0, 0))
    cells[0, index] = value
    return cells


def test_the_heads_orientation_is_read_from_matlab(tmp_path):
    """The upstream layout (one filled cell of 30): head vectors (3 x frames), the spin
    angle (frames x 2; the roll angle is 270 deg minus its second column) and the frame
    numbers, which set the time axis (a lost frame is then a gap)."""
    x, y, _ = arc_frames()
    n = x.shape[0]
    angle = np.linspace(0, 2, n)
    tangent = np.stack([np.cos(angle), np.sin(angle), 0 * angle])
    normal = np.stack([-np.sin(angle), np.cos(angle), 0 * angle])
    spin = np.stack([np.zeros(n), 30.0 * np.arange(n)], axis=1)
    frames = (10 + np.arange(n))[:, None]
    contents = {"X": _cells(x.T), "Y": _cells(y.T), "Z": _cells(0 * x.T),
                "head_tangent": _cells(tangent), "head_normal": _cells(normal),
                "head_binormal": _cells(np.cross(tangent.T, normal.T).T),
                "head_spin_angle": _cells(spin), "sperm_timePointsAnalyzed": _cells(frames)}
    sio.savemat(tmp_path / "cell.mat", contents)
    ds = load_waveform(tmp_path / "cell.mat", frame_rate=90.0)
    np.testing.assert_allclose(ds.head_tangent.values, tangent.T)
    np.testing.assert_allclose(ds.head_roll_angle.values, 270.0 - spin[:, 1])
    assert ds.head_roll_angle.attrs["units"] == "degree"
    np.testing.assert_allclose(ds.time.values, np.arange(n) / 90.0)
    gap = dict(contents, sperm_timePointsAnalyzed=_cells(
        np.where(np.arange(n) > 5, frames[:, 0] + 3, frames[:, 0])[:, None]))
    sio.savemat(tmp_path / "gap.mat", gap)
    with pytest.raises(WaveformError, match="gap in time"):
        load_waveform(tmp_path / "gap.mat", frame_rate=90.0)
    bent = dict(contents, head_normal=_cells(1.5 * normal))
    sio.savemat(tmp_path / "bent.mat", bent)
    with pytest.raises(WaveformError, match="'head_normal' is not a unit vector"):
        load_waveform(tmp_path / "bent.mat", frame_rate=90.0)
    skew = dict(contents, head_normal=_cells(tangent))
    sio.savemat(tmp_path / "skew.mat", skew)
    with pytest.raises(WaveformError, match="not orthogonal"):
        load_waveform(tmp_path / "skew.mat", frame_rate=90.0)
    short = dict(contents, head_spin_angle=_cells(spin[:, :1]))
    sio.savemat(tmp_path / "spin.mat", short)
    with pytest.raises(WaveformError, match="'head_spin_angle' must be"):
        load_waveform(tmp_path / "spin.mat", frame_rate=90.0)


def test_the_public_raw_records_head_vectors_are_its_frame():
    """The shipped raw head-fixed record: its points are the laboratory record's, minus
    the junction, in the axes of its head vectors (265 of 272 frames to 1e-9 um; the
    other seven use other axes: data/human_sperm/README.md), and its roll angle is the
    angle of the head normal about the tangent from the laboratory z axis, exactly."""
    from helpers.workflow import HUMAN_SPERM_DATA

    folder = HUMAN_SPERM_DATA.parent
    head = load_waveform(folder / "head_fixed_frame_raw.mat", frame_rate=90.0)
    lab = load_waveform(folder / "lab_frame_raw.mat", frame_rate=90.0)
    axes = np.stack([head[k].values for k in ("head_tangent", "head_normal", "head_binormal")],
                    axis=-1)  # (time, component, axis)
    rel = np.stack([lab[k].values for k in "xyz"], axis=-1)
    rel = rel - rel[:, :1]
    body = np.einsum("tpi,tij->tpj", rel, axes)
    error = np.abs(body - np.stack([head[k].values for k in "xyz"], axis=-1)).max(axis=(1, 2))
    assert list(np.flatnonzero(error > 1e-9)) == [56, 57, 62, 64, 82, 105, 148]
    t, n = head.head_tangent.values, head.head_normal.values
    z = np.array([0.0, 0.0, 1.0])
    ref = z - (t @ z)[:, None] * t
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    angle = np.degrees(np.arctan2(np.sum(np.cross(ref, n) * t, axis=1), np.sum(n * ref, axis=1)))
    wrapped = np.mod(head.head_roll_angle.values - angle + 180.0, 360.0) - 180.0
    assert np.abs(wrapped).max() < 1e-9
    np.testing.assert_array_equal(head.head_roll_angle.values, lab.head_roll_angle.values)


def test_a_frame_rate_turns_frame_numbers_into_seconds(tmp_path):
    """A NetCDF record whose time counts frames (no unit of seconds) takes the frame
    rate given; one in seconds must agree with it."""
    from helpers.cli import beat

    path = beat(tmp_path / "w.nc")  # 100 frames per second, time in s
    ds = xr.load_dataset(path)
    frames = ds.assign_coords(time=("time", np.arange(ds.sizes["time"]) + 5.0))
    frames.to_netcdf(tmp_path / "frames.nc")
    read = load_waveform(tmp_path / "frames.nc", frame_rate=100.0)
    assert read.time.attrs["units"] == "s"
    np.testing.assert_allclose(np.diff(read.time.values), 0.01)
    assert load_waveform(tmp_path / "frames.nc").time.attrs.get("units") != "s"
    np.testing.assert_allclose(load_waveform(path, frame_rate=100.5).time, ds.time)
    with pytest.raises(WaveformError, match="100 frames per second, and the frame rate given "
                                            "is 90"):
        load_waveform(path, frame_rate=90.0)
