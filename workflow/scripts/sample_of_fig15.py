"""A row of the samples sheet that is Fig. 15's record with Fig. 15's settings: Fig. 15's
modulus, with the row's name (the same computation is not run twice)."""

from oddehd.io import read_netcdf, write_netcdf
from oddehd.script import run


def main(input, output, params, stamp):
    ds = read_netcdf(input["modulus"])
    ds.attrs |= {f"sample_{k}": v for k, v in params["sample"].items() if v is not None}
    write_netcdf(stamp(ds, f"odd-bending modulus from the record alone: sample "
                           f"{params['sample']['sample']} (Fig. 15's)"), output["modulus"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
