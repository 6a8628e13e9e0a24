"""Provenance attributes, parameter hashes and atomic writes."""

import os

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


def test_every_format_of_a_figure_has_its_constrained_layout(tmp_path):
    """save_figure computes the layout once (the PNG's) and reuses it for the PDF: the
    axes sit where a constrained draw puts them, not at the default subplot positions,
    and the figure keeps its layout engine."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from oddehd.io import save_figure

    def figure():
        fig, ax = plt.subplots(figsize=(3, 2), layout="constrained")
        ax.set_ylabel("a long label\nover two lines", fontsize=14)
        ax.set_title(r"$\tilde\kappa(\hat\nu)$")
        return fig, ax

    reference, ax_ref = figure()
    reference.set_dpi(50)
    reference.draw_without_rendering()
    fig, ax = figure()
    default = ax.get_position().bounds
    engine = fig.get_layout_engine()
    save_figure(fig, [tmp_path / "f.pdf", tmp_path / "f.png"], dpi=50)
    assert fig.get_layout_engine() is engine
    assert (tmp_path / "f.pdf").read_bytes().startswith(b"%PDF")
    assert (tmp_path / "f.png").read_bytes().startswith(b"\x89PNG")
    assert not np.allclose(ax.get_position().bounds, default, atol=1e-3)
    np.testing.assert_allclose(ax.get_position().bounds, ax_ref.get_position().bounds,
                               atol=1e-9)
    plt.close("all")


def _package(root):
    """A two-module package and a script that imports one of them."""
    pkg = root / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text('"""Package."""\n')
    (pkg / "a.py").write_text('"""A."""\nfrom . import b\n\nX = b.Y + 1\n')
    (pkg / "b.py").write_text('"""B."""\nY = 1\n')
    script = root / "script.py"
    script.write_text("from pkg.a import X\n\nprint(X)\n")
    return pkg, script


def test_code_digests_follow_the_import_closure_and_ignore_docstrings(tmp_path):
    from oddehd.provenance import code_digests

    pkg, script = _package(tmp_path)
    first = code_digests(script, pkg, "pkg")
    assert set(first) == {"script", "pkg/__init__.py", "pkg/a.py", "pkg/b.py"}
    (pkg / "b.py").write_text('"""B, documented differently."""\n# a comment\nY = 1\n')
    assert code_digests(script, pkg, "pkg") == first
    (pkg / "b.py").write_text('"""B."""\nY = 2\n')
    changed = code_digests(script, pkg, "pkg")
    assert [k for k in first if changed[k] != first[k]] == ["pkg/b.py"]


def test_digest_memo_is_never_stale(tmp_path):
    """The memo kept between runs gives the digests a fresh parse gives, and an edited
    file is parsed again even when the memo holds its old entry."""
    from oddehd.provenance import code_digests, read_digest_memo, write_digest_memo

    pkg, script = _package(tmp_path)
    memo_file = tmp_path / "memo" / "digests.json"
    memo = read_digest_memo(memo_file)
    assert memo == {}
    first = code_digests(script, pkg, "pkg", memo=memo)
    write_digest_memo(memo_file, memo)
    stamp = memo_file.stat().st_mtime_ns
    umask = os.umask(0)
    os.umask(umask)
    assert memo_file.stat().st_mode & 0o777 == 0o666 & ~umask  # not mkstemp's 0600
    write_digest_memo(memo_file, read_digest_memo(memo_file))  # unchanged: not rewritten
    assert memo_file.stat().st_mtime_ns == stamp
    assert code_digests(script, pkg, "pkg", memo=read_digest_memo(memo_file)) == first
    (pkg / "b.py").write_text('"""B."""\nY = 2\n')
    stale = read_digest_memo(memo_file)
    assert code_digests(script, pkg, "pkg", memo=stale) == code_digests(script, pkg, "pkg")
    assert code_digests(script, pkg, "pkg", memo=stale)["pkg/b.py"] != first["pkg/b.py"]
    memo_file.write_text("{not json")
    assert read_digest_memo(memo_file) == {}
    assert not list(memo_file.parent.glob("*.tmp"))
