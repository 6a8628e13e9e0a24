"""The noisy limit cycle inferred from the data's q(t) (StochasticForceInference),
corrected for the record's tracking noise (estimated from its points)."""

from oddehd.data.loaders import load_waveform
from oddehd.data.tracking import record_noise
from oddehd.analysis.noise_fit import noise_fit_dataset
from oddehd.io import read_netcdf, write_netcdf
from oddehd.data.record import prepare_record
from oddehd.script import run
from oddehd.stochastic.sfi import prefer_cpu


def main(input, output, params, stamp):
    prefer_cpu()
    s, d = params["settings"], params["data"]
    basis = read_netcdf(input["basis"])
    waveform = read_netcdf(input["waveform"])
    data = load_waveform(input["data"], frame_rate=d["frame_rate"], cell=d["cell"])
    prepared = prepare_record(data, denoise=d["denoise"], frame=d["frame"], path=input["data"])
    tracking = record_noise(data, prepared.denoised, waveform.sigma, basis,
                            d["smoothing_degree"], path=input["data"],
                            frame=prepared.record.attrs.get("frame", "body"),
                            plane_angle=waveform.attrs.get("projection_angle_deg"))
    ds = noise_fit_dataset(basis.q, s["noise"], s["estimators"], s["select_model"],
                           s["simulation"], s["histogram"], tracking["measurement_noise"])
    ds.attrs["tracking_noise_um"] = tracking["tracking_noise_um"]
    ds.attrs["source_parameters"] = basis.attrs.get("parameters", "")
    write_netcdf(stamp(ds, "noisy limit cycle inferred from the data"), output["fit"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
