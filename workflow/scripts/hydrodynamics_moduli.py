"""Fig. 14 data: one waveform's modulus under each hydrodynamic model, side by side."""

import xarray as xr

from oddehd.io import read_netcdf, write_netcdf
from oddehd.analysis.config import modulus_arguments
from oddehd.analysis.models import modulus_dataset
from oddehd.analysis.peaks import modulus_peaks
from oddehd.script import run


def main(input, output, params, stamp):
    basis = read_netcdf(input["basis"])
    settings = params["filament_settings"]  # hydrodynamic model name -> filament settings
    names = list(settings)
    moduli = [modulus_dataset(basis, **modulus_arguments(
        settings[name], params["clamped"], params["elasticity"], params["modulus"]))
        for name in names]
    ds = xr.concat([m.drop_vars("K") for m in moduli], dim="hydrodynamics",
                   combine_attrs="override")
    ds = ds.assign_coords(hydrodynamics=("hydrodynamics", names,
                                         {"long_name": "hydrodynamic model"}))
    ds = ds.merge(xr.concat([modulus_peaks(m) for m in moduli], dim="hydrodynamics")
                  .assign_coords(hydrodynamics=ds.hydrodynamics))
    ds.attrs["source_parameters"] = basis.attrs.get("parameters", "")
    write_netcdf(stamp(ds, "odd-bending modulus under each hydrodynamic model"),
                 output["combined"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
