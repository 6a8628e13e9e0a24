"""Refresh the committed figure baselines on purpose.

    python tests/refresh_baselines.py [FIGURE ...]

Runs the whole workflow in a temporary copy at the test resolution and writes
tests/baseline/<figure>.nc (the data behind each figure, see figure_data.py)
and tests/baseline/images/<figure>.png, for every figure or only those named.  Review
the change (git diff --stat, and the figures) before committing it.
"""

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from helpers.figure_data import BASELINE, FIGURES, extract  # noqa: E402
from helpers.workflow import build_copy  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figures", nargs="*", metavar="FIGURE",
                        help=f"figures to refresh (default: all of {', '.join(FIGURES)})")
    figures = parser.parse_args().figures or list(FIGURES)
    unknown = sorted(set(figures) - set(FIGURES))
    if unknown:
        parser.error(f"unknown figures {unknown}")
    with tempfile.TemporaryDirectory() as tmp:
        workdir = build_copy(Path(tmp))
        (BASELINE / "images").mkdir(parents=True, exist_ok=True)
        for figure in figures:
            extract(workdir / "results", figure).to_netcdf(BASELINE / f"{figure}.nc")
            shutil.copy(workdir / "figures" / f"{figure}.png", BASELINE / "images")
            print(f"refreshed {figure}")


if __name__ == "__main__":
    main()
