"""Fig. 14: the odd-bending modulus under four hydrodynamic models."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.model import plot_fig14
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_fig14(read_netcdf(input["sinusoidal"]), read_netcdf(input["sperm"]))
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
