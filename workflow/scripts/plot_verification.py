"""Figs 3, 11 and 12: elastic matrix, swimming formula, convergence."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.verification import plot_fig3, plot_fig11, plot_fig12
from oddehd.script import run


def main(input, output, params, stamp):
    dpi = params["dpi"]
    save_figure(plot_fig3(read_netcdf(input["matrix"])), [output["fig3_pdf"], output["fig3_png"]],
                dpi=dpi)
    save_figure(plot_fig11(read_netcdf(input["formula"])),
                [output["fig11_pdf"], output["fig11_png"]], dpi=dpi)
    convergence = {"sinusoidal (Fig. 6)": read_netcdf(input["convergence_sinusoidal"]),
                   "Chlamydomonas (Fig. 7)": read_netcdf(input["convergence_chlamydomonas"])}
    save_figure(plot_fig12(convergence), [output["fig12_pdf"], output["fig12_png"]], dpi=dpi)


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
