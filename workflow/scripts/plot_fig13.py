"""Fig. 13: the noisy limit cycle inferred from the human sperm data."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.noise import plot_fig13
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_fig13(read_netcdf(input["fit"]), note=params["note"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
