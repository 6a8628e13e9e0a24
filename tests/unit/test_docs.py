"""Every Python example of the README and docs/ runs as written (the one in
docs/waveform_formats.md once failed with an ImportError nobody saw), and every test
they name (the errata's evidence) exists."""

import re

import pytest
from helpers.workflow import ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
EXAMPLES = [pytest.param(code, id=f"{page.name}:{k}") for page in PAGES
            for k, code in enumerate(re.findall(r"^```python\n(.*?)^```", page.read_text(),
                                                re.M | re.S))]


def test_the_docs_have_examples():
    assert len(EXAMPLES) >= 2


@pytest.mark.parametrize("code", EXAMPLES)
def test_every_python_example_runs(code, tmp_path, monkeypatch):
    """Run in a folder holding the file the examples read (``my_cell.nc``: a synthetic
    record like the public cell's)."""
    from oddehd.data.synthetic import microscopy_record

    monkeypatch.chdir(tmp_path)
    record = microscopy_record(frame_rate=90.0, n_frames=180, tracking_noise_um=0.1, seed=4)
    record.drop_vars("q_true").to_netcdf("my_cell.nc")
    namespace = {}
    exec(compile(code, "example", "exec"), namespace)
    assert "modulus" in namespace  # each example ends with the modulus it promises
    assert namespace["modulus"].modulus_imag.notnull().any()


def test_every_test_the_docs_name_exists():
    """``tests/....py`` and ``tests/....py::test_name`` in the README and docs/ (the
    errata's "test" column, the figure table) are files and functions of the suite (the
    README named a moved test file for a while)."""
    named = [(page.name, path, name) for page in PAGES
             for path, name in re.findall(r"(tests/[\w/]+\.py)(?:::(\w+))?", page.read_text())]
    assert len(named) > 50
    missing = [(page, path, name) for page, path, name in named
               if not (ROOT / path).is_file() or (name and not re.search(
                   rf"^\s*def {name}\b", (ROOT / path).read_text(), re.M))]
    assert not missing
