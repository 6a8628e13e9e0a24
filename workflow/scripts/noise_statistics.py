"""Closed forms and SDE statistics of the noisy limit cycle (Figs 9 and 10)."""

from oddehd.io import write_netcdf
from oddehd.analysis.noise_statistics import noise_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    ds = noise_dataset(**params)
    write_netcdf(stamp(ds, f"noisy limit cycle ({params['noise']} noise)"), output["noise"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
