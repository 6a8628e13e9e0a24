"""Odd-bending modulus averaged over circles in the (q1, q2) plane."""

from oddehd.io import read_netcdf, write_netcdf
from oddehd.models import modulus_dataset
from oddehd.provenance import with_provenance
from oddehd.script import run


def main(input, output, params, commit):
    basis = read_netcdf(input["basis"])
    ds = modulus_dataset(basis, **params)
    ds.attrs["basis_parameters"] = basis.attrs.get("parameters", "")
    write_netcdf(with_provenance(ds, params, "odd-bending modulus", commit), output["modulus"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
