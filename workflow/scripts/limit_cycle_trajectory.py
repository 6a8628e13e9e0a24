"""Trajectory of the normal form from a point near the origin (Fig. 5 inset)."""

from oddehd.io import write_netcdf
from oddehd.analysis.limit_cycle import trajectory_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    ds = trajectory_dataset(**params)
    write_netcdf(stamp(ds, "normal-form trajectory"), output["trajectory"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
