"""PCA shape basis (sigma0, W) of a waveform."""

from oddehd.io import read_netcdf, write_netcdf
from oddehd.provenance import with_provenance
from oddehd.script import run
from oddehd.shape_basis import pca_basis, project


def main(input, output, params, commit):
    waveform = read_netcdf(input["waveform"])
    basis = pca_basis(waveform.sigma)
    basis["q"] = project(waveform.sigma, basis)
    basis.attrs["waveform_parameters"] = waveform.attrs.get("parameters", "")
    write_netcdf(with_provenance(basis, params, "PCA shape basis", commit), output["basis"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
