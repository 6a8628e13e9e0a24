"""The samples sheet (oddehd.config_checks.read_samples): every row checked before any job,
each problem named by sheet, line and column."""

import hashlib
import shutil

import pytest

from helpers.workflow import HUMAN_SPERM_DATA, ROOT
from oddehd.config_checks import read_samples

SCHEMA = ROOT / "workflow" / "schemas" / "samples.schema.json"
HEADER = "sample\tfile\tsha256\tcell\tframe_rate\tframe\tviscosity_pa_s\n"
FIG16 = {"cell": "c1", "reference": "a", "frame_sample": "a", "frame": 0}


@pytest.fixture
def record(tmp_path):
    path = tmp_path / "cell.mat"
    shutil.copy(HUMAN_SPERM_DATA, path)
    return path, hashlib.sha256(path.read_bytes()).hexdigest()


def sheet(tmp_path, *lines):
    path = tmp_path / "samples.tsv"
    path.write_text(HEADER + "".join(line + "\n" for line in lines))
    return path


def test_rows_with_defaults(tmp_path, record):
    path, digest = record
    rows = read_samples(sheet(tmp_path, f"a\t{path}\t{digest}\tc1\t90\tauto\t0.001",
                              f"b\t{path}\t\tc2\t90\tlab\t0.0007"), SCHEMA, FIG16)
    assert list(rows) == ["a", "b"]
    assert rows["a"]["denoise"] == "spline" and rows["a"]["noise"] == "multiplicative"
    assert rows["a"]["viscosity_pa_s"] == 0.001 and rows["b"]["sha256"] is None
    assert rows["b"]["frame"] == "lab" and rows["a"]["mat_cell"] is None


@pytest.mark.parametrize("line, message", [
    ("a\t{path}\t{digest}\tc1\t-90\tauto\t0.001", r"line 2: frame_rate: -90.0 is less than"),
    ("a\t{path}\t{digest}\tc1\tninety\tauto\t0.001",
     r"line 2: frame_rate: 'ninety' is not a number"),
    ("a\t{path}\t{digest}\tc1\tnan\tauto\t0.001", r"line 2: frame_rate: nan is not finite"),
    ("a\t{path}\t{digest}\tc1\t90\tsideways\t0.001", r"line 2: frame: 'sideways' is not one of"),
    ("a b\t{path}\t{digest}\tc1\t90\tauto\t0.001", r"line 2: sample: 'a b' does not match"),
    ("a\t{path}.gone\t\tc1\t90\tauto\t0.001", r"line 2 \(a\): file .*gone: no such file"),
    ("a\t{path}\t{other}\tc1\t90\tauto\t0.001", r"line 2 \(a\): .*SHA-256 .* does not match"),
    ("a\t{path}\t{digest}\tc1\t90", "line 2: not as many fields"),
])
def test_bad_rows_are_named(tmp_path, record, line, message):
    path, digest = record
    text = line.format(path=path, digest=digest, other="0" * 64)
    with pytest.raises(ValueError, match=message):
        read_samples(sheet(tmp_path, text), SCHEMA)


def test_a_sample_named_twice_and_a_fig16_outside_its_cell_are_refused(tmp_path, record):
    path, digest = record
    row = f"a\t{path}\t{digest}\tc1\t90\tauto\t0.001"
    with pytest.raises(ValueError, match="line 3: sample 'a' is named twice"):
        read_samples(sheet(tmp_path, row, row), SCHEMA)
    with pytest.raises(ValueError, match="samples.fig16.reference: 'b' is not a sample of cell"):
        read_samples(sheet(tmp_path, row), SCHEMA, FIG16 | {"reference": "b"})
    with pytest.raises(ValueError, match="samples.fig16.cell: no row .* of cell 'c9'"):
        read_samples(sheet(tmp_path, row), SCHEMA, FIG16 | {"cell": "c9"})
    with pytest.raises(ValueError, match="samples.sheet: .*missing.tsv: no such file"):
        read_samples(tmp_path / "missing.tsv", SCHEMA)
