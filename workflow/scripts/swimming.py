"""Free swimming of the filament along its limit cycle over whole beats."""

from oddehd.io import read_netcdf, write_netcdf
from oddehd.models import swimming_dataset
from oddehd.provenance import with_provenance
from oddehd.script import run


def main(input, output, params, commit):
    basis = read_netcdf(input["basis"])
    ds = swimming_dataset(basis, **params)
    ds.attrs["basis_parameters"] = basis.attrs.get("parameters", "")
    write_netcdf(with_provenance(ds, params, "free swimming", commit), output["swimming"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
