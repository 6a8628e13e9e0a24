"""The public human sperm data shipped in data/human_sperm/: complete, pinned, readable."""

import hashlib
import json

import yaml

from helpers.workflow import HUMAN_SPERM_DATA, ROOT
from oddehd.data.loaders import load_waveform

FOLDER = HUMAN_SPERM_DATA.parent


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_checksums_licence_and_readme():
    sums = dict(line.split()[::-1] for line in (FOLDER / "SHA256SUMS").read_text().splitlines())
    assert set(sums) == {"head_fixed_frame_smoothed.mat", "head_fixed_frame_raw.mat",
                         "lab_frame_raw.mat", "lab_frame_smoothed.mat", "beat_frequencies.mat",
                         "LICENSE-CC0"}
    readme = (FOLDER / "README.md").read_text()
    for name, digest in sums.items():
        assert sha256(FOLDER / name) == digest, name
        assert digest in readme, name
    assert "CC0" in (FOLDER / "LICENSE-CC0").read_text()


def test_default_config_and_schema_pin_the_shipped_file():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["human_sperm"]
    schema = json.loads((ROOT / "workflow" / "schemas" / "config.schema.json").read_text())
    defaults = schema["properties"]["human_sperm"]["properties"]
    assert (ROOT / config["data_path"]).resolve() == HUMAN_SPERM_DATA.resolve()
    assert defaults["data_path"]["default"] == config["data_path"]
    assert config["data_sha256"] == defaults["data_sha256"]["default"] == sha256(HUMAN_SPERM_DATA)


def test_shipped_data_load():
    data = load_waveform(HUMAN_SPERM_DATA, frame_rate=90.0)
    assert dict(data.sizes) == {"time": 272, "point": 100}
    assert set(data.data_vars) == {"x", "y", "z"}
    raw = load_waveform(FOLDER / "head_fixed_frame_raw.mat", frame_rate=90.0)
    assert set(raw.data_vars) == {"x", "y", "z", "head_tangent", "head_normal",
                                  "head_binormal", "head_roll_angle"}
    lab = load_waveform(FOLDER / "lab_frame_raw.mat", frame_rate=90.0)
    assert set(lab.data_vars) == {"x", "y", "z", "head_roll_angle"}
    assert dict(load_waveform(FOLDER / "lab_frame_smoothed.mat", frame_rate=90.0).sizes) == {
        "time": 272, "point": 100}


def test_the_samples_sheet_pins_the_shipped_records():
    """The default sheet's four rows are the four records shipped, with their checksums."""
    from oddehd.config_checks import read_samples

    sums = dict(line.split()[::-1] for line in (FOLDER / "SHA256SUMS").read_text().splitlines())
    rows = read_samples(ROOT / "config" / "samples.tsv",
                        ROOT / "workflow" / "schemas" / "samples.schema.json")
    assert len(rows) == 4
    for row in rows.values():
        name = row["file"].split("/")[-1]
        assert row["file"].startswith("data/human_sperm/") and row["sha256"] == sums[name]


def test_the_authors_smoothing_recipe_makes_the_shipped_smoothed_lab_record():
    """Upstream's Smooth_Spline_Data.m (csaps, p = 0.1, 0.1, 0.01, against the raw
    arclength) turns lab_frame_raw.mat into lab_frame_smoothed.mat: the recipe that
    docs/raw_records.md applies to the cell's twin to measure its bias."""
    from oddehd.data.denoise import csaps_centrelines

    raw, smoothed = (load_waveform(FOLDER / f"lab_frame_{kind}.mat", frame_rate=90.0)
                     for kind in ("raw", "smoothed"))
    remade = csaps_centrelines(raw)
    assert max(float(abs(remade[c] - smoothed[c]).max()) for c in "xyz") < 1e-8  # um
    # Its points are equally spaced in the raw arclength, not in their own.
    assert float(abs(csaps_centrelines(raw, (0.5, 0.5, 0.5)).x - smoothed.x).max()) > 0.1
