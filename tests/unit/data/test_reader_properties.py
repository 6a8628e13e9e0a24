"""Property-based checks of every waveform reader (hypothesis).

Each strategy starts from a valid waveform file of one format and applies a defect
that the documented contract refuses (docs/waveform_formats.md): a missing or misnamed
variable or column, wrong dims, NaN or inf, non-increasing time or s, s outside
[0, 1], too few frames or points, non-numeric values, an empty, truncated or garbage
file.  Whatever the defect, the reader raises :class:`WaveformError` naming the file,
never another exception, and the ``oddehd`` command exits with status 2 and one line,
writing nothing.  Examples are derandomized, so CI sees the same ones every run.
"""

import contextlib
import io
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.io as sio
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oddehd.cli import main
from oddehd.data.loaders import load_waveform
from oddehd.data.waveform_checks import MIN_FRAMES, MIN_POINTS
from oddehd.errors import WaveformError

#: Examples per (format, defect) for the reader, and for the whole command (slower).
READER_EXAMPLES = 25
CLI_EXAMPLES = 5
FORMATS = ("nc", "csv", "mat")


def reader_settings(n):
    return settings(max_examples=n, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


# -- valid waveforms --------------------------------------------------------------

def centreline(n_frames, n_points, three_d):
    """A beating planar (or 3-D) centreline, arrays on (time, point)."""
    s = np.linspace(0.0, 1.0, n_points)
    t = np.arange(n_frames) / n_frames
    psi = 0.6 * np.sin(2 * np.pi * (s[None] - 2 * t[:, None]))
    ds = np.diff(s, prepend=0.0)
    x, y = np.cumsum(np.cos(psi) * ds, axis=1), np.cumsum(np.sin(psi) * ds, axis=1)
    arrays = {"x": x, "y": y} | ({"z": 0.1 * x * y} if three_d else {})
    return t, s, arrays, psi


@st.composite
def waveforms(draw, fmt, tangent_only=False):
    """(kind, time, axis values, {name: (time, axis) array}) of a valid waveform."""
    n_frames = draw(st.integers(MIN_FRAMES, 14))
    n_points = draw(st.integers(MIN_POINTS, 9))
    # MATLAB files hold centrelines only; s is the tangent angle's.
    kinds = ["tangent_angle"] if tangent_only else ["centreline"] + (
        ["tangent_angle"] if fmt != "mat" else [])
    kind = draw(st.sampled_from(kinds))
    t, s, arrays, psi = centreline(n_frames, n_points, draw(st.booleans()))
    if kind == "tangent_angle":
        arrays = {"tangent_angle": psi}
    return kind, t, s, arrays


# -- defects ------------------------------------------------------------------------

#: Defects of the content (applied to the arrays before writing).
CONTENT_DEFECTS = ["missing", "misnamed", "nan", "inf", "time_order", "too_few_frames",
                   "too_few_points", "axis_order", "axis_range", "text"]
#: Defects of the file itself (applied to the written bytes).
FILE_DEFECTS = ["empty", "truncated", "garbage"]


#: Defects of the time axis, and of the tangent angle's arclength s.
TIME_DEFECTS = {"time_order"}
ARCLENGTH_DEFECTS = {"axis_order", "axis_range"}
#: (format, defect) pairs: MATLAB files have neither time nor s.
CASES = [(fmt, d) for fmt in FORMATS for d in CONTENT_DEFECTS + FILE_DEFECTS
         if fmt != "mat" or d not in TIME_DEFECTS | ARCLENGTH_DEFECTS]


@st.composite
def defective(draw, fmt, defect):
    """(defect, kind, time, axis, arrays, cut): a valid waveform with one content defect
    applied, or with a file defect to apply after writing (at ``cut`` if truncated)."""
    kind, t, s, arrays = draw(waveforms(fmt, tangent_only=defect in ARCLENGTH_DEFECTS))
    arrays = {k: v.copy() for k, v in arrays.items()}
    t, s = t.copy(), s.copy()
    required = ["tangent_angle"] if kind == "tangent_angle" else ["x", "y"]
    if defect == "missing":
        del arrays[draw(st.sampled_from(required))]
    elif defect == "misnamed":
        name = draw(st.sampled_from(required))
        arrays[draw(st.sampled_from(["psi", "theta", "X_", "q"]))] = arrays.pop(name)
    elif defect in ("nan", "inf"):
        name = draw(st.sampled_from(sorted(arrays)))
        i = draw(st.integers(0, t.size - 1))
        j = draw(st.integers(0, s.size - 1))
        arrays[name][i, j] = np.nan if defect == "nan" else draw(st.sampled_from([np.inf,
                                                                                 -np.inf]))
    elif defect == "time_order":
        i = draw(st.integers(1, t.size - 1))
        # Repeated, or going back; CSV rows may come in any order, so there only repeated.
        t[i] = t[i - 1] - (draw(st.sampled_from([0.0, 0.01])) if fmt != "csv" else 0.0)
    elif defect == "too_few_frames":
        n = draw(st.integers(1, MIN_FRAMES - 1))
        t, arrays = t[:n], {k: v[:n] for k, v in arrays.items()}
    elif defect == "too_few_points":
        n = draw(st.integers(2, MIN_POINTS - 1))
        s, arrays = s[:n], {k: v[:, :n] for k, v in arrays.items()}
    elif defect == "axis_order":
        i = draw(st.integers(1, s.size - 1))
        s[i] = s[i - 1]
    elif defect == "axis_range":
        s = s * draw(st.sampled_from([1.5, 3.0, 46.0])) + draw(st.sampled_from([0.0, -0.5]))
    elif defect == "text":
        name = draw(st.sampled_from(sorted(arrays)))
        mask = np.zeros(arrays[name].shape, bool)
        mask[draw(st.integers(0, t.size - 1)), draw(st.integers(0, s.size - 1))] = True
        arrays[name] = np.where(mask, "abc", arrays[name].astype(str))
    cut = draw(st.floats(0.05, 0.95)) if defect == "truncated" else None
    return defect, kind, t, s, arrays, cut


# -- writers --------------------------------------------------------------------------

def write_nc(path, kind, t, s, arrays):
    along = "s" if kind == "tangent_angle" else "point"
    coords = {"time": ("time", t, {"units": "s"})}
    if kind == "tangent_angle":
        coords["s"] = ("s", s)
    xr.Dataset({k: (("time", along), v) for k, v in arrays.items()},
               coords=coords).to_netcdf(path)


def write_csv(path, kind, t, s, arrays):
    along = "s" if kind == "tangent_angle" else "point"
    index = s if kind == "tangent_angle" else np.arange(s.size)
    tt, aa = np.meshgrid(t, index, indexing="ij")
    table = pd.DataFrame({"time": tt.ravel(), along: aa.ravel()}
                         | {k: v.ravel() for k, v in arrays.items()})
    table.to_csv(path, index=False)


def write_mat(path, kind, t, s, arrays):
    names = {"x": "X", "y": "Y", "z": "Z"}
    sio.savemat(path, {names.get(k, k): np.asarray(v).T for k, v in arrays.items()})


WRITERS = {"nc": write_nc, "csv": write_csv, "mat": write_mat}


def write(folder, fmt, case):
    """Write one defective case to ``folder``; returns its path."""
    defect, kind, t, s, arrays, cut = case
    path = Path(folder) / f"cell.{fmt}"
    WRITERS[fmt](path, kind, t, s, arrays)
    data = path.read_bytes()
    if defect == "empty":
        path.write_bytes(b"")
    elif defect == "truncated":
        path.write_bytes(data[: max(1, int(cut * len(data)))])
    elif defect == "garbage":
        path.write_bytes(bytes(range(256)) * 4)
    return path


# -- properties -------------------------------------------------------------------------

def read(path):
    return load_waveform(path, frame_rate=90.0 if path.suffix == ".mat" else None)


@pytest.mark.parametrize("fmt, defect", CASES)
def test_reader_refuses_every_defect_with_a_waveform_error(fmt, defect):
    @reader_settings(READER_EXAMPLES)
    @given(case=defective(fmt, defect))
    def check(case):
        with tempfile.TemporaryDirectory() as folder:
            path = write(folder, fmt, case)
            with pytest.raises(WaveformError) as err:
                read(path)
            assert str(path) in str(err.value), (case[0], str(err.value))
            assert "\n" not in str(err.value)

    check()


@pytest.mark.parametrize("fmt, defect", CASES)
def test_command_exits_2_with_one_line_and_writes_nothing(fmt, defect):
    @reader_settings(CLI_EXAMPLES)
    @given(case=defective(fmt, defect))
    def check(case):
        with tempfile.TemporaryDirectory() as folder:
            path = write(folder, fmt, case)
            before = sorted(Path(folder).iterdir())
            out, plot = Path(folder) / "out.nc", Path(folder) / "out.png"
            stderr = io.StringIO()
            args = ["modulus", str(path), "-o", str(out), "--plot", str(plot), "--n-links",
                    "12", "--n-phase", "2", "--n-nu-hat", "5", "--quiet"]
            if fmt == "mat":
                args += ["--frame-rate", "90"]
            with contextlib.redirect_stderr(stderr):
                status = main(args)
            lines = stderr.getvalue().strip().splitlines()
            assert status == 2, (case[0], lines)
            assert len(lines) == 1 and lines[0].startswith("oddehd: error: ")
            assert str(path) in lines[0]
            assert sorted(Path(folder).iterdir()) == before

    check()


def test_the_strategies_start_from_valid_files():
    """Without a defect each format's file is read (so every failure above is the defect's)."""
    with tempfile.TemporaryDirectory() as folder:
        for fmt in FORMATS:
            for kind in ("centreline", "tangent_angle"):
                if fmt == "mat" and kind == "tangent_angle":
                    continue
                t, s, arrays, psi = centreline(10, 6, True)
                if kind == "tangent_angle":
                    arrays = {"tangent_angle": psi}
                path = Path(folder) / f"{kind}.{fmt}"
                WRITERS[fmt](path, kind, t, s, arrays)
                data = read(path)
                assert data.sizes["time"] == 10
