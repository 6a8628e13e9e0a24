"""Fig. 5 inset: a q1-q2 trajectory spiralling onto the limit cycle."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.noise import plot_fig5
from oddehd.script import run


def main(input, output, params, stamp):
    ds = read_netcdf(input["trajectory"])
    fig = plot_fig5(ds, ds.attrs["limit_cycle_radius"])
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
