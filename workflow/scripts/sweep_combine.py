"""Combine the points of a sweep into one Dataset on (sperm_number, wavenumber, n_links)."""

import xarray as xr

from oddehd.io import read_netcdf, write_netcdf
from oddehd.script import run


def main(input, output, params, stamp):
    points = [read_netcdf(path) for path in sorted(input["points"])]
    ds = xr.combine_by_coords([p.drop_attrs() for p in points], combine_attrs="drop")
    points_params = [p.attrs["parameters"] for p in points]
    write_netcdf(stamp(ds, "parameter sweep", params={"points": points_params}),
                 output["sweep"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
