"""The odd-bending modulus of a record's flagellum in pN um2, from the record alone (the
human sperm data of Fig. 15, and each row of the samples sheet)."""

from oddehd.analysis.records import modulus_from_data_file
from oddehd.io import read_netcdf, write_netcdf
from oddehd.script import run
from oddehd.stochastic.sfi import prefer_cpu


def main(input, output, params, stamp):
    prefer_cpu()
    s, data = params["settings"], params["data"]
    ds = modulus_from_data_file(
        input["data"], viscosity_pa_s=s["viscosity_pa_s"],
        flagellum_radius_um=s["flagellum_radius_um"], noise=s["noise"],
        estimator=s["estimator"], n_bootstrap=s["n_bootstrap"], block_beats=s["block_beats"],
        kd=s["kd"], n_links=params["n_links"], frame_rate=data["frame_rate"],
        cell=data["cell"], smoothing_degree=data["smoothing_degree"],
        plane_angle=data["plane_angle"], n_phase=s["n_phase"],
        nu_hat_max_over_2pi=s["nu_hat_max_over_2pi"], n_nu_hat=s["n_nu_hat"],
        n_draws=s["n_draws"], seed=s["seed"], denoise=data["denoise"], frame=data["frame"],
        # Fig. 15's record has its waveform and basis files (a sample's has not)
        **{name: read_netcdf(input[name]) for name in ("waveform", "basis") if name in input})
    low, high = s["bending_rigidity_pn_um2"]
    ds.attrs |= {"bending_rigidity_low_pn_um2": float(low),
                 "bending_rigidity_high_pn_um2": float(high)}
    ds.attrs |= {f"sample_{k}": v for k, v in params.get("sample", {}).items()
                 if v is not None}
    write_netcdf(stamp(ds, "odd-bending modulus from the record alone"), output["modulus"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
