"""A block of points of a parameter sweep, computed in one process: the modulus and its
peaks at each (wavenumber, n_links, hydrodynamic model), on a 'point' dimension."""

from oddehd.io import write_netcdf
from oddehd.analysis.models import sweep_block_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    ds = sweep_block_dataset(**params)
    write_netcdf(stamp(ds, "sweep block"), output["block"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
