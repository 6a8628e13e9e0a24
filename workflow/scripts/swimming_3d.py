"""The human sperm cell's swimming in 3-D: predicted from its beat (the record in the
cell's frame), against the path and roll measured in its laboratory-frame record."""

from oddehd.analysis.swimming_3d import swimming_3d_dataset
from oddehd.data.loaders import load_waveform
from oddehd.data.record import prepare_record
from oddehd.io import write_netcdf
from oddehd.script import run


def main(input, output, params, stamp):
    data, s = params["data"], params["settings"]

    def read(path):
        return load_waveform(path, frame_rate=data["frame_rate"], cell=data["cell"])

    record = prepare_record(read(input["data"]), denoise=data["denoise"], frame=data["frame"],
                            path=input["data"]).record
    lab = prepare_record(read(input["lab"]), denoise=data["denoise"], frame="lab",
                         path=input["lab"]).denoised if input.get("lab") else None
    ds = swimming_3d_dataset(
        record, lab, frame_rate=data["frame_rate"], models=s["models"],
        head_scales=s["head_scales"], n_blocks=s["n_blocks"],
        flagellum_radius_um=params["flagellum_radius_um"], head_axes_um=s["head_axes_um"],
        n_harmonics=s["n_harmonics"], n_phase=s["n_phase"], substeps=s["substeps"],
        head_points=s["head_points"], path=input["data"])
    ds.attrs["source_file"] = str(input["data"])
    if lab is not None:
        ds.attrs["lab_file"] = str(input["lab"])
    write_netcdf(stamp(ds, "3-D swimming, predicted and measured"), output["swimming"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
