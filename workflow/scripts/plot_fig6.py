"""Fig. 6: waveforms of the swimming sinusoidal flagellum and its odd-bending modulus."""

from oddehd.io import read_netcdf, save_figure
from oddehd.plotting import plot_fig6
from oddehd.script import run


def main(input, output, params, commit):
    fig = plot_fig6(read_netcdf(input["modulus"]), read_netcdf(input["swimming"]))
    save_figure(fig, [output["pdf"], output["png"]], dpi=params["dpi"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
