"""Waveforms of the simulated flagellum and its odd-bending modulus (Figs 6, 7, 8)."""

from oddehd.io import read_netcdf, save_figure
from oddehd.figures.model import plot_model_figure
from oddehd.script import run


def main(input, output, params, stamp):
    fig = plot_model_figure(
        read_netcdf(input["modulus"]), read_netcdf(input["swimming"]), note=params["note"]
    )
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
