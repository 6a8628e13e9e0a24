"""Dresdner-Katz human sperm model waveform -> relative angles of the N-link filament."""

from oddehd.io import write_netcdf
from oddehd.data.centreline import dresdner_katz_waveform
from oddehd.script import run


def main(input, output, params, stamp):
    ds = dresdner_katz_waveform(params["n_links"], **params["dresdner_katz"])
    write_netcdf(stamp(ds, "human sperm waveform (Dresdner-Katz model)"), output["waveform"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
