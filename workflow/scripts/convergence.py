"""Fig. 12 data: the modulus against n_links and the number of phase samples."""

from oddehd.io import write_netcdf
from oddehd.analysis.verification import convergence_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    ds = convergence_dataset(**params)
    write_netcdf(stamp(ds, "convergence of the modulus"),
                 output["convergence"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
