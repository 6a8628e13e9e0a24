"""Fig. 17: the human sperm cell's swimming in 3-D, predicted from its beat and measured."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.swimming_3d import plot_fig17
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_fig17(read_netcdf(input["swimming"]), note=params["note"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
