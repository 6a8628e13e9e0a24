"""Measured human sperm centreline -> relative angles of the N-link filament (denoised
and in the cell's frame first)."""

from oddehd.io import write_netcdf
from oddehd.data.loaders import load_waveform
from oddehd.data.centreline import data_waveform
from oddehd.data.record import prepare_record
from oddehd.script import run


def main(input, output, params, stamp):
    opts = params["data"]
    data = load_waveform(input["data"], frame_rate=opts["frame_rate"], cell=opts["cell"])
    record = prepare_record(data, denoise=opts["denoise"], frame=opts["frame"],
                            path=input["data"]).record
    ds = data_waveform(record, params["n_links"], opts["smoothing_degree"], opts["plane_angle"],
                       path=input["data"])
    ds.attrs["source_file"] = str(input["data"])
    write_netcdf(stamp(ds, "human sperm waveform (data)"),
                 output["waveform"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
