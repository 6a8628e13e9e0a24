# Software of every rule (for --software-deployment-method conda).  The pinned
# versions are those of environment.txt at the repository root.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - scipy==1.17.1
      - xarray==2026.9.0
      - netCDF4==1.7.5.1.post1
      - cftime==1.6.6.1
      - matplotlib==3.11.2
      - numba==0.68.1
      - llvmlite==0.50.0
      - pandas==3.1.2
      - StochasticForceInference==2.0.4
      - jax==0.10.2
      - jaxlib==0.10.2
      - equinox==0.13.8
      - jaxtyping==0.3.11
      - opt_einsum==3.4.0
      - ml_dtypes==0.6.0  # not 0.7.0: see environment.txt
      - wadler_lindig==0.1.8
      - -e ../..
