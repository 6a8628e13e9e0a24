"""Fig. 9 (steady distribution and current) and Fig. 10 (J and entropy production)."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.noise import plot_fig9, plot_fig10
from oddehd.script import run


def main(input, output, params, stamp):
    multiplicative = read_netcdf(input["multiplicative"])
    save_figure(plot_fig9(multiplicative), [output["fig9_pdf"], output["fig9_png"]],
                dpi=params["dpi"])
    save_figure(plot_fig10(multiplicative, read_netcdf(input["additive"])),
                [output["fig10_pdf"], output["fig10_png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
