"""Fig. 2 (a, b): leading PCA modes of the human sperm data and its (q1, q2) orbit."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.model import plot_fig2
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_fig2(read_netcdf(input["basis"]), note=params["note"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
