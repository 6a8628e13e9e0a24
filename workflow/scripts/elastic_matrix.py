"""Fig. 3 data: intrinsic elastic matrix of the sinusoidal model at a small n_links."""

from oddehd.io import write_netcdf
from oddehd.analysis.config import filament_of
from oddehd.analysis.models import travelling_wave_basis
from oddehd.analysis.verification import elastic_matrix_dataset
from oddehd.script import run


def main(input, output, params, stamp):
    model, settings = params["model"], params["settings"]
    n = settings["n_links"]
    ds = elastic_matrix_dataset(
        travelling_wave_basis(model, n),
        filament_of(model) | {"n_links": n},
        model["clamped"], model["elasticity"], settings["n_phase"],
        model["modulus"]["nu_hat_max_over_2pi"], model["modulus"]["n_nu_hat"],
    )
    write_netcdf(stamp(ds, "elastic matrix (Fig. 3)"), output["matrix"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
