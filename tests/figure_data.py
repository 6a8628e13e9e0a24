"""The data behind each figure, extracted small enough to commit, and its comparison.

``FIGURES`` maps a figure to the NetCDF files it is drawn from, the variables
taken from each, a subsampling, and a tolerance per variable:

- ``EXACT``: deterministic computations (linear algebra, ODEs): relative 1e-6
  of each value plus 1e-9 of the variable's largest magnitude, far above
  rounding differences between BLAS builds, far below a 1 % change;
- ``STAT``: simulated (SDE) histograms: 5 % of the variable's largest magnitude,
  several times their sampling noise;
- ``STAT_CURRENT``: the simulated probability current per bin, far noisier (two
  realizations of Fig. 9 differ by 2.6 % of the largest value in r.m.s., by up to
  14 % in one of the 1600 bins): 20 % of the largest magnitude;
- ``("stderr", name)``: simulated scalars, 5 standard errors (``name`` holds it).
"""

from pathlib import Path

import numpy as np
import xarray as xr

BASELINE = Path(__file__).parent / "baseline"
EXACT = (1e-6, 1e-9)
STAT = (0.0, 0.05)
STAT_CURRENT = (0.0, 0.2)

_MODULUS = {"modulus_real": EXACT, "modulus_imag": EXACT}
_SNAPSHOTS = ({"x_node": EXACT, "y_node": EXACT}, {"node": slice(None, None, 4)})


def _model(model):
    return [(f"{model}/modulus.nc", _MODULUS, {"nu_hat": slice(None, None, 2)}),
            (f"{model}/swimming.nc", *_SNAPSHOTS)]


def _noise(kind):
    scalars = {f"{n}_sim": ("stderr", f"{n}_sim_stderr") for n in ("r2", "r4", "J")}
    theory = {f"{n}_theory": EXACT for n in ("r2", "r4", "J", "entropy_production")}
    return (f"noise/{kind}.nc", scalars | theory | {
        "radial_density_sim": STAT, "radial_density_theory": EXACT,
        "areal_density_sim": STAT, "J_theory_sweep": EXACT,
        **({"areal_density_theory": EXACT, "j1_sim": STAT_CURRENT, "j2_sim": STAT_CURRENT}
           if kind == "multiplicative" else {}),
    }, {})


FIGURES = {
    "fig2_human_sperm_pca": [("human_sperm/data/shape_basis.nc",
                              {"W": EXACT, "q": EXACT}, {"mode": slice(0, 2)})],
    "fig3_elastic_matrix": [("verification/elastic_matrix.nc",
                             {"K": EXACT, "K_spectrum": EXACT}, {})],
    "fig5_limit_cycle": [("normal_form/trajectory.nc", {"q": EXACT},
                          {"time": slice(None, None, 20)})],
    "fig6_sinusoidal": _model("sinusoidal"),
    "fig7_chlamydomonas": _model("chlamydomonas"),
    "fig8_human_sperm_model": _model("human_sperm/model"),
    "fig8_human_sperm_data": _model("human_sperm/data"),
    "fig9_noise": [_noise("multiplicative")],
    "fig10_noise_moments": [_noise("additive"), ("noise/multiplicative.nc", {
        "J_theory_sweep": EXACT, "entropy_production_theory_sweep": EXACT,
        "J_sim_sweep_multiplicative": ("stderr", "J_sim_sweep_multiplicative_stderr"),
        "J_sim_sweep_literal": ("stderr", "J_sim_sweep_literal_stderr")}, {})],
    "fig11_swimming_formula": [("verification/swimming_formula.nc",
                                {"velocity_sim": EXACT, "velocity_formula": EXACT}, {})],
    "sweep_sinusoidal": [("sweeps/sinusoidal.nc", {
        "odd_position": EXACT, "odd_height": EXACT, "even_height": EXACT}, {})],
    "fig13_noise_from_data": [("human_sperm/data/noise_fit.nc", {
        **{n: ("stderr", f"{n}_stderr") for n in ("ke", "ko", "kn", "kno", "D", "D_r", "D_theta",
                                                   "entropy_production_normal_form")},
        "J": EXACT, "entropy_production_sfi": ("stderr", "entropy_production_sfi_stderr"),
        "pastis_kept": EXACT, "radial_density_data": EXACT, "radial_density_theory": STAT,
        "radial_density_sim": STAT}, {})],
    "fig14_hydrodynamics": [(f"hydrodynamics/{m}.nc", {
        "modulus_real": EXACT, "modulus_imag": EXACT, "odd_height": EXACT,
        "odd_position": EXACT}, {"nu_hat": slice(None, None, 2)})
        for m in ("sinusoidal", "human_sperm/model")],
    "fig12_convergence": [(f"verification/convergence_{m}.nc",
                           {"modulus_real": EXACT, "modulus_imag": EXACT},
                           {"nu_hat": slice(None, None, 4)})
                          for m in ("sinusoidal", "chlamydomonas")],
}


def _key(path, name):
    return f"{path.replace('/', '.').removesuffix('.nc')}.{name}"


def extract(results, figure):
    """The figure's data from ``results`` (a results/ folder) as one small Dataset."""
    out = {}
    for path, variables, subset in FIGURES[figure]:
        with xr.open_dataset(Path(results) / path) as ds:
            ds = ds.isel({k: v for k, v in subset.items() if k in ds.dims}).load()
        # Dims are named per file, so that two files of one figure may differ in size.
        prefix = _key(path, "")
        ds = ds.rename_dims({d: prefix + d for d in ds.dims})
        for name, tol in variables.items():
            out[_key(path, name)] = ds[name].drop_vars(list(ds[name].coords)).variable
            if isinstance(tol, tuple) and tol[0] == "stderr":
                out[_key(path, tol[1])] = ds[tol[1]].drop_vars(list(ds[tol[1]].coords)).variable
    return xr.Dataset(out, attrs={"figure": figure})


def tolerances(figure):
    """Variable key -> tolerance; a standard-error name becomes its key too."""
    return {_key(path, name): (("stderr", _key(path, tol[1])) if tol[0] == "stderr" else tol)
            for path, variables, _ in FIGURES[figure] for name, tol in variables.items()}


def compare(actual, baseline, figure):
    """Differences between ``actual`` and ``baseline`` beyond tolerance, as messages."""
    problems = []
    for key, tol in tolerances(figure).items():
        if key not in actual or key not in baseline:
            problems.append(f"{figure}: {key} missing")
            continue
        a, b = actual[key].values, baseline[key].values
        if a.shape != b.shape:
            problems.append(f"{figure}: {key} has shape {a.shape}, baseline {b.shape}")
            continue
        if tol[0] == "stderr":
            allowed = 5 * np.hypot(actual[tol[1]].values, baseline[tol[1]].values)
        else:
            rtol, atol = tol
            allowed = rtol * np.abs(b) + atol * np.nanmax(np.abs(b))
        diff = np.abs(a - b)
        bad = ~(diff <= allowed) & ~(np.isnan(a) & np.isnan(b))
        if np.any(bad):
            problems.append(f"{figure}: {key} differs from the baseline at {int(bad.sum())} of "
                            f"{bad.size} values (largest difference {np.nanmax(diff):.3g})")
    return problems
