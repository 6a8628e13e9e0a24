"""Refresh the committed figure baselines on purpose.

    python tests/refresh_baselines.py [--data PATH/TO/head_fixed_frame_smoothed.mat]

Runs the whole workflow in a temporary copy at the test resolution and writes
tests/baseline/<figure>.nc (the data behind each figure, see figure_data.py)
and tests/baseline/images/<figure>.png.  Review the change (git diff --stat,
and the figures) before committing it.
"""

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from figure_data import BASELINE, DATA_FIGURES, FIGURES, extract  # noqa: E402
from workflow_helpers import build_copy  # noqa: E402

DEFAULT_DATA = (Path(__file__).resolve().parents[2] / "shared" / "data" / "human_sperm"
                / "head_fixed_frame_smoothed.mat")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA,
                        help="human sperm data (its figures are skipped if absent)")
    args = parser.parse_args()
    data = args.data if args.data.is_file() else None
    with tempfile.TemporaryDirectory() as tmp:
        workdir = build_copy(Path(tmp), data)
        (BASELINE / "images").mkdir(parents=True, exist_ok=True)
        for figure in FIGURES:
            if figure in DATA_FIGURES and data is None:
                print(f"skipped {figure}: no data at {args.data}")
                continue
            extract(workdir / "results", figure).to_netcdf(BASELINE / f"{figure}.nc")
            shutil.copy(workdir / "figures" / f"{figure}.png", BASELINE / "images")
            print(f"refreshed {figure}")


if __name__ == "__main__":
    main()
