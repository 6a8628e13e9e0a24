"""Fig. 16: one cell, several records, side by side."""

from oddehd.figures.from_data import plot_fig16
from oddehd.io import read_netcdf, save_figure
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_fig16(read_netcdf(input["table"]), note=params["note"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
