"""The noisy limit cycle inferred from the data's q(t) (StochasticForceInference)."""

import os

from oddehd.io import read_netcdf, write_netcdf
from oddehd.figures.noise_fit import noise_fit_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    os.environ.setdefault("JAX_PLATFORMS", "cpu")  # no accelerator probing: a small fit
    s = params["settings"]
    basis = read_netcdf(input["basis"])
    ds = noise_fit_dataset(basis.q, s["noise"], s["estimators"], s["select_model"],
                           s["simulation"], s["histogram"])
    ds.attrs["source_parameters"] = basis.attrs.get("parameters", "")
    write_netcdf(stamp(ds, "noisy limit cycle inferred from the data"), output["fit"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
