"""A record of the samples sheet on its way to the pipeline: denoised and in the cell's
frame, beside its points as read (the data of Fig. 16's frame panel and table)."""

from oddehd.data.centreline import data_waveform
from oddehd.data.loaders import load_waveform
from oddehd.io import write_netcdf
from oddehd.data.record import prepare_record
from oddehd.script import run


def main(input, output, params, stamp):
    data_opts = params["data"]
    data = load_waveform(input["data"], frame_rate=data_opts["frame_rate"],
                         cell=data_opts["cell"])
    prepared = prepare_record(data, denoise=data_opts["denoise"], frame=data_opts["frame"],
                              path=input["data"])
    record = prepared.record
    waveform = data_waveform(record, params["n_links"], data_opts["smoothing_degree"],
                             data_opts["plane_angle"], path=input["data"])
    out = record[[k for k in ("x", "y", "z") if k in record]].copy()
    for k in ("x", "y", "z"):
        if k in data:
            out[f"raw_{k}"] = data[k].assign_attrs(
                long_name=f"centreline coordinate {k} as read (the record's frame)")
    out.attrs = dict(record.attrs)
    out.attrs["projection_angle_deg"] = waveform.attrs.get("projection_angle_deg", 0.0)
    out.attrs["source_file"] = str(input["data"])
    write_netcdf(stamp(out, f"record {params['sample']}, denoised, in the cell's frame"),
                 output["record"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
