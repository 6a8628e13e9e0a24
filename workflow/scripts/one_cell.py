"""Fig. 16's data: the records of one cell side by side (their moduli, a table, one frame)."""

from oddehd.figures.one_cell import one_cell_dataset
from oddehd.io import read_netcdf, write_netcdf
from oddehd.script import run


def main(input, output, params, stamp):
    names = params["samples"]
    moduli = {n: read_netcdf(p) for n, p in zip(names, input["moduli"])}
    records = {n: read_netcdf(p) for n, p in zip(names, input["records"])}
    settings = params["fig16"]
    ds = one_cell_dataset(moduli, records, settings["reference"], settings["frame_sample"],
                          settings["frame"], params["descriptions"])
    ds.attrs["cell"] = settings["cell"]
    write_netcdf(stamp(ds, f"one cell, {len(names)} records: {settings['cell']}"),
                 output["table"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
