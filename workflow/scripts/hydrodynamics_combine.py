"""Fig. 14 data: one waveform's modulus under each hydrodynamic model, side by side."""

import xarray as xr

from oddehd.io import read_netcdf, write_netcdf
from oddehd.models import modulus_peaks
from oddehd.script import run


def main(input, output, params, stamp):
    moduli = [read_netcdf(path) for path in input["moduli"]]
    ds = xr.concat([m.drop_attrs().drop_vars("K") for m in moduli], dim="hydrodynamics",
                   combine_attrs="drop")
    ds = ds.assign_coords(hydrodynamics=("hydrodynamics", list(params["names"]),
                                         {"long_name": "hydrodynamic model"}))
    ds = ds.merge(xr.concat([modulus_peaks(m) for m in moduli], dim="hydrodynamics")
                  .assign_coords(hydrodynamics=ds.hydrodynamics))
    ds.attrs["limit_cycle_radius"] = moduli[0].attrs["limit_cycle_radius"]
    write_netcdf(stamp(ds, "odd-bending modulus under each hydrodynamic model",
                       params={"names": params["names"],
                               "moduli": [m.attrs["parameters"] for m in moduli]}),
                 output["combined"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
