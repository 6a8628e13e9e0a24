"""Whether two built copies of the workflow hold the same results: every NetCDF file
identical (``xarray.testing.assert_identical``) but for the attributes that name the
code (its commit and digests), every figure byte-identical.  A refactoring must not
move a number::

    python tests/helpers/compare_results.py BEFORE AFTER

prints one line per difference and exits 1 if there is any.
"""

import sys
from pathlib import Path

import xarray as xr

#: Global attributes that say which code ran, not what it computed (also with a prefix:
#: an input's, such as ``waveform_code_sha256``).
CODE_ATTRIBUTES = ("git_commit", "code_sha256")


def _outputs(root):
    root = Path(root)
    return {p.relative_to(root) for folder in ("results", "figures") if (root / folder).is_dir()
            for p in (root / folder).rglob("*") if p.suffix in (".nc", ".png")}


def _without_code(ds):
    ds.attrs = {k: v for k, v in ds.attrs.items() if not k.endswith(CODE_ATTRIBUTES)}
    return ds


def differences(before, after):
    """One line for each output of ``before`` or ``after`` (workflow directories) that
    is missing from the other or differs from it."""
    before, after = Path(before), Path(after)
    old, new = _outputs(before), _outputs(after)
    lines = [f"{p}: only in {before}" for p in sorted(old - new)]
    lines += [f"{p}: only in {after}" for p in sorted(new - old)]
    for path in sorted(old & new):
        if path.suffix == ".png":
            if (before / path).read_bytes() != (after / path).read_bytes():
                lines.append(f"{path}: the images differ")
            continue
        with xr.open_dataset(before / path) as a, xr.open_dataset(after / path) as b:
            try:
                xr.testing.assert_identical(_without_code(a.load()), _without_code(b.load()))
            except AssertionError as err:
                detail = " ".join(str(err).split())[:300]
                lines.append(f"{path}: {detail}")
    return lines


def main(argv):
    if len(argv) != 2:
        print("usage: compare_results.py BEFORE AFTER", file=sys.stderr)
        return 2
    lines = differences(*argv)
    print("\n".join(lines) if lines else f"{len(_outputs(argv[0]))} outputs identical")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
