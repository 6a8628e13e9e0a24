"""One point of a parameter sweep: the modulus and its peaks."""

from oddehd.io import write_netcdf
from oddehd.figures.models import sweep_point_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    ds = sweep_point_dataset(**params)
    write_netcdf(stamp(ds, "sweep point"), output["point"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
