"""Fig. 15: the odd-bending modulus of the human sperm data from the record alone."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.from_data import plot_fig15
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_fig15(read_netcdf(input["modulus"]), note=params["note"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
