"""Trajectory of the normal form from a point near the origin (Fig. 5 inset)."""

from oddehd.io import write_netcdf
from oddehd.models import trajectory_dataset
from oddehd.provenance import with_provenance
from oddehd.script import run


def main(input, output, params, commit):
    ds = trajectory_dataset(**params)
    write_netcdf(with_provenance(ds, params, "normal-form trajectory", commit), output["trajectory"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
