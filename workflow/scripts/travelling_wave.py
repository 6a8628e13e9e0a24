"""Sample a travelling-wave waveform sigma = C0 + C1 sin(nu s - omega t)."""

import numpy as np

from oddehd.io import write_netcdf
from oddehd.script import run
from oddehd.data.waveforms import travelling_wave


def main(input, output, params, stamp):
    wave = params["waveform"]
    sigma = travelling_wave(
        params["n_links"],
        nu=2.0 * np.pi * wave["wavenumber_over_2pi"],
        amplitude=wave["amplitude"],
        mean=wave["mean"],
        n_frames=wave["n_frames"],
    )
    ds = stamp(sigma.to_dataset(), "travelling-wave waveform")
    write_netcdf(ds, output["waveform"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
