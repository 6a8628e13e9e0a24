"""The data behind each figure, extracted small enough to commit, and its comparison.

``FIGURES`` maps a figure to the NetCDF files it is drawn from, the variables
taken from each, a subsampling, and a tolerance per variable:

- :class:`Exact`: deterministic computations (linear algebra, ODEs): ``RTOL`` of
  each value plus ``FAMILY_ATOL`` of the scale of the variable's *family* (the
  largest magnitude of the variables of one file that share a family: the real and
  imaginary parts of a modulus, the x and y of the nodes).  A quantity that is zero
  to rounding (the real part of the modulus on the free limit cycle,
  docs/hydrodynamics.md) is so compared with the scale of the modulus, not with its
  own rounding.  Between CPUs and BLAS kernels (AVX-512 against AVX2 and OpenBLAS's
  Zen kernels, one thread against two) the committed baselines differ by at most
  1.4e-14 of a family's scale and 1.8e-12 relative (values above 1e-3 of the
  scale): five orders below the tolerance, which is far below a 1e-6 change;
- :class:`Stat`: simulated (SDE) histograms: a fraction of the variable's largest
  magnitude, several times their sampling noise (5 %; the probability current per
  bin is far noisier: two realizations of Fig. 9 differ by 2.6 % of the largest
  value in r.m.s., by up to 14 % in one of the 1600 bins, so 20 %);
- :class:`StdErr`: simulated scalars, 5 standard errors (``name`` holds it).
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

BASELINE = Path(__file__).resolve().parents[1] / "baseline"
#: Relative tolerance of a deterministic value, and the absolute one as a fraction of its
#: family's scale.
RTOL, FAMILY_ATOL = 1e-7, 1e-9


@dataclass(frozen=True)
class Exact:
    """A deterministic variable; ``family`` names the variables of its file that share
    one scale (default: the variable alone)."""

    family: str = ""


@dataclass(frozen=True)
class Stat:
    """A simulated histogram: ``fraction`` of its largest magnitude."""

    fraction: float


@dataclass(frozen=True)
class StdErr:
    """A simulated scalar: 5 standard errors, held in the variable ``name``."""

    name: str


EXACT = Exact()
STAT, STAT_CURRENT = Stat(0.05), Stat(0.2)
MODULUS = Exact("modulus")

_MODULUS = {"modulus_real": MODULUS, "modulus_imag": MODULUS}
_SNAPSHOTS = ({"x_node": Exact("node"), "y_node": Exact("node")},
              {"node": slice(None, None, 4)})


def _model(model):
    return [(f"{model}/modulus.nc", _MODULUS, {"nu_hat": slice(None, None, 2)}),
            (f"{model}/swimming.nc", *_SNAPSHOTS)]


def _noise(kind):
    scalars = {f"{n}_sim": StdErr(f"{n}_sim_stderr") for n in ("r2", "r4", "J")}
    theory = {f"{n}_theory": Exact(n if n in ("J", "entropy_production") else "")
              for n in ("r2", "r4", "J", "entropy_production")}
    return (f"noise/{kind}.nc", scalars | theory | {
        "radial_density_sim": STAT, "radial_density_theory": EXACT,
        "areal_density_sim": STAT, "J_theory_sweep": Exact("J"),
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
        "J_theory_sweep": Exact("J"), "entropy_production_theory_sweep": EXACT,
        "J_sim_sweep_multiplicative": StdErr("J_sim_sweep_multiplicative_stderr"),
        "J_sim_sweep_literal": StdErr("J_sim_sweep_literal_stderr")}, {})],
    "fig11_swimming_formula": [("verification/swimming_formula.nc",
                                {"velocity_sim": Exact("velocity"),
                                 "velocity_formula": Exact("velocity")}, {})],
    "sweep_sinusoidal": [("sweeps/sinusoidal.nc", {
        "odd_position": EXACT, "odd_height": MODULUS, "even_height": MODULUS}, {})],
    "fig13_noise_from_data": [("human_sperm/data/noise_fit.nc", {
        **{n: StdErr(f"{n}_stderr") for n in ("ke", "ko", "kn", "kno", "D", "D_r", "D_theta",
                                               "entropy_production_normal_form")},
        "J": EXACT, "entropy_production_sfi": StdErr("entropy_production_sfi_stderr"),
        "pastis_kept": EXACT, "radial_density_data": EXACT, "radial_density_theory": STAT,
        "radial_density_sim": STAT}, {})],
    # A fit to data: its values follow the fit's optimiser, so 1 % of the largest
    # magnitude (the band is about 10 %), 2 % for the bands' percentiles; the paper's
    # curve is deterministic.
    "fig15_odd_modulus_from_data": [("human_sperm/data/modulus_from_data.nc", {
        "modulus_real_paper": Exact("paper"), "modulus_imag_paper": Exact("paper"),
        "modulus_real": Stat(0.01), "modulus_imag": Stat(0.01),
        **{f"modulus_{p}_{e}": Stat(0.02) for p in ("real", "imag") for e in ("low", "high")},
        "odd_peak_height": Stat(0.01), "odd_peak_position": Stat(0.01),
        **{f"odd_peak_{n}_{e}": Stat(0.02) for n in ("height", "position")
           for e in ("low", "high")}}, {"nu_hat": slice(None, None, 4)})],
    # Four fits to data (as Fig. 15); the table's lengths, frequencies and noise are
    # deterministic, the frame drawn too.
    "fig16_one_cell": [("samples/one_cell.nc", {
        "modulus_imag": Stat(0.01), "modulus_real": Stat(0.01),
        **{f"modulus_{p}_{e}": Stat(0.02) for p in ("real", "imag") for e in ("low", "high")},
        "odd_peak_height": Stat(0.01), "odd_peak_position": Stat(0.01),
        "odd_peak_height_low": Stat(0.02), "odd_peak_height_high": Stat(0.02),
        "flagellum_length": EXACT, "beat_frequency": EXACT, "tracking_noise": EXACT,
        "frame_x": Exact("frame"), "frame_y": Exact("frame")}, {"nu_hat": slice(None, None, 4)})],
    # Linear algebra and RK4 on a beat fitted by least squares: deterministic.
    "fig17_swimming_3d": [("human_sperm/data/swimming_3d.nc", {
        **{f"{p}{n}{e}": EXACT for p in ("", "measured_")
           for n in ("net_progress", "path_speed", "roll_rate") for e in ("", "_low", "_high")},
        "predicted_position": Exact("position"), "measured_position": Exact("position")},
        {"time": slice(None, None, 8)})],
    "fig14_hydrodynamics": [(f"hydrodynamics/{m}.nc", {
        **_MODULUS, "odd_height": MODULUS, "odd_position": EXACT},
        {"nu_hat": slice(None, None, 2)})
        for m in ("sinusoidal", "human_sperm/model")],
    "fig12_convergence": [(f"verification/convergence_{m}.nc",
                           _MODULUS, {"nu_hat": slice(None, None, 4)})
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
            names = [name] + ([tol.name] if isinstance(tol, StdErr) else [])
            for n in names:
                out[_key(path, n)] = ds[n].drop_vars(list(ds[n].coords)).variable
    return xr.Dataset(out, attrs={"figure": figure})


def tolerances(figure):
    """Variable key -> tolerance, with a standard error's and a family's names as keys."""
    out = {}
    for path, variables, _ in FIGURES[figure]:
        for name, tol in variables.items():
            if isinstance(tol, StdErr):
                tol = StdErr(_key(path, tol.name))
            elif isinstance(tol, Exact):
                tol = Exact(_key(path, tol.family or name))
            out[_key(path, name)] = tol
    return out


def family_scales(baseline, figure):
    """Family key -> its scale: the largest magnitude of its variables in ``baseline``."""
    scales = {}
    for key, tol in tolerances(figure).items():
        if isinstance(tol, Exact) and key in baseline:
            values = np.abs(baseline[key].values.astype(float))
            top = float(np.nanmax(values)) if values.size else 0.0
            scales[tol.family] = max(scales.get(tol.family, 0.0), top)
    return scales


def compare(actual, baseline, figure):
    """Differences between ``actual`` and ``baseline`` beyond tolerance, as messages."""
    problems = []
    scales = family_scales(baseline, figure)
    for key, tol in tolerances(figure).items():
        if key not in actual or key not in baseline:
            problems.append(f"{figure}: {key} missing")
            continue
        a, b = actual[key].values, baseline[key].values
        if a.shape != b.shape:
            problems.append(f"{figure}: {key} has shape {a.shape}, baseline {b.shape}")
            continue
        if isinstance(tol, StdErr):
            allowed = 5 * np.hypot(actual[tol.name].values, baseline[tol.name].values)
        elif isinstance(tol, Stat):
            allowed = tol.fraction * np.nanmax(np.abs(b))
        else:
            allowed = RTOL * np.abs(b) + FAMILY_ATOL * scales[tol.family]
        diff = np.abs(a - b)
        bad = ~(diff <= allowed) & ~(np.isnan(a) & np.isnan(b))
        if np.any(bad):
            problems.append(f"{figure}: {key} differs from the baseline at {int(bad.sum())} of "
                            f"{bad.size} values (largest difference {np.nanmax(diff):.3g})")
    return problems
