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
    assert set(sums) == {"head_fixed_frame_smoothed.mat", "beat_frequencies.mat", "LICENSE-CC0"}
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
