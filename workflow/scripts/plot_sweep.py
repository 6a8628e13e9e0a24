"""Summary figure of a parameter sweep: modulus peaks against Sp and the wavenumber."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.model import plot_sweep
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_sweep(read_netcdf(input["sweep"]), params["title"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
