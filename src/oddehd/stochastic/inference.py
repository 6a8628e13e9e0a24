"""The stochastic normal form inferred from a trajectory q(t) (StochasticForceInference).

The paper's noisy limit cycle (Appendix A), in the (q1, q2) plane, Stratonovich::

    dq = [-(ke + kn r^2) q + (ko + kno r^2) J q] dt + noise,   J q = (-q2, q1),

(``q_dot = -K_hat(q) q`` with ``epsilon_12 = +1``: the phase turns
counter-clockwise for ``ko > 0``), with one of two noise models:

``"additive"``
    ``sqrt(2 D) dW`` (Appendix B);
``"multiplicative"``
    noise on the parameters, ``ke -> ke + sqrt(2 D_r) zeta_r``,
    ``ko -> ko + sqrt(2 D_theta) zeta_theta`` (the parametric reading of Eq. A02a
    adopted in docs/errata.md).

StochasticForceInference (SFI; Frishman & Ronceray 2020, Amiri et al. 2024)
infers the *Ito* drift ``F(q)`` and the diffusion tensor ``D(q) = G G^T / 2``.
For both models ``F`` lies in the span of the four rotation-invariant fields
``q, J q, r^2 q, r^2 J q`` (SFI's custom basis), with coefficients
``(c1, c2, c3, c4)``, and ``D(q)`` is linear in the noise strengths:

- additive: ``F`` is the Stratonovich drift (constant noise), ``D = D I``;
- multiplicative: ``G = [-sqrt(2 D_r) q, sqrt(2 D_theta) J q]``, whose Ito
  correction ``(1/2) sum_k (dG_k) G_k = (D_r - D_theta) q`` shifts the linear
  even term, and ``D(q) = D_r q q^T + D_theta (J q)(J q)^T``.

Hence ``ke = -c1 + (D_r - D_theta)`` (multiplicative; ``-c1`` additive),
``ko = c2``, ``kn = -c3``, ``kno = c4``.  Both of SFI's estimator families are
used: the linear (closed-form) estimators, exact for fine sampling, and the
parametric one (an RK4 flow step per sampling interval), for coarse sampling.
A general cubic drift (20 terms, the four normal-form fields among them) is
sparsified with SFI's PASTIS criterion to ask whether the data support terms
beyond the normal form.  The rest of the project sees xarray in and out.
"""

from __future__ import annotations

import contextlib
import functools
import os
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from .trajectory import check_trajectory

#: The noise models a fit can infer (the literal A02 tensor is simulated only).
FITTED_NOISE_MODELS = ("additive", "multiplicative")
ESTIMATORS = ("linear", "parametric")
#: Normal-form parameters, in the order of SFI's coefficients c1..c4.
ELASTIC = ("ke", "ko", "kn", "kno")
#: Noise strengths of each model.
NOISE_PARAMETERS = {"additive": ("D",), "multiplicative": ("D_r", "D_theta")}
#: Below this many samples per beat period, the recommended estimator is the
#: parametric one (SFI's guidance: linear for fine sampling, parametric for large dt).
COARSE_SAMPLES_PER_PERIOD = 20
#: Labels of the terms of the general cubic drift (normal form first).
NORMAL_FORM_TERMS = ("q", "Jq", "r2 q", "r2 Jq")
COMPLEMENT_TERMS = ("1 ey", "1 ex", "x ey", "y ey", "x2 ex", "xy ex", "y2 ex", "x2 ey",
                    "xy ey", "y2 ey", "xy2 ex", "y3 ex", "x3 ey", "x2y ey", "xy2 ey", "y3 ey")


def _sfi():
    """Import SFI (the ``inference`` extra) with double precision and JAX's persistent
    compilation cache (most of a small fit's time is XLA compilation; $ODDEHD_JAX_CACHE,
    default ~/.cache/oddehd/jax, empty to turn it off), at the first fit, not on import.
    The platform is JAX's choice ($JAX_PLATFORMS: the workflow's noise-fit script and
    ``oddehd noise`` ask for the CPU)."""
    try:
        import jax
        import SFI
    except ImportError as err:
        raise InferenceError(f"the noise fit needs StochasticForceInference and JAX ({err}): "
                             "pip install 'oddehd[inference]'") from None
    jax.config.update("jax_enable_x64", True)
    cache = os.environ.get("ODDEHD_JAX_CACHE",
                           str(Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
                               / "oddehd" / "jax"))
    if cache:
        jax.config.update("jax_compilation_cache_dir", cache)
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    return SFI


@functools.cache
def _bases():
    """SFI bases: the normal form's four fields, the general cubic drift (normal form
    first, then a complement spanning the other cubic fields), and the diffusion
    tensors of each noise model.  Built once per process: SFI's traced programs hang
    on the basis objects, so later fits reuse them (a second linear fit takes 0.4 s
    instead of 1.0 s; the results are identical)."""
    import jax.numpy as jnp

    from SFI.bases import identity_matrix_basis, ones_basis, unit_axes, x_components
    from SFI.statefunc import make_basis

    x, y = x_components(2)
    ex, ey = unit_axes(2)
    r2 = x * x + y * y
    q, jq = x * ex + y * ey, x * ey - y * ex
    normal_form = q & jq & (r2 * q) & (r2 * jq)
    one = ones_basis(2)
    complement = [one * ey, one * ex, x * ey, y * ey,
                  x * x * ex, x * y * ex, y * y * ex, x * x * ey, x * y * ey, y * y * ey,
                  x * y * y * ex, y * y * y * ex, x * x * x * ey, x * x * y * ey,
                  x * y * y * ey, y * y * y * ey]
    cubic = normal_form
    for term in complement:
        cubic = cubic & term

    def multiplicative(X):
        jx = jnp.stack([-X[1], X[0]])
        return jnp.stack([jnp.outer(X, X), jnp.outer(jx, jx)], axis=-1)

    diffusion = {"additive": identity_matrix_basis(2),
                 "multiplicative": make_basis(multiplicative, dim=2, rank=2, n_features=2)}
    return normal_form, cubic, diffusion


def _elastic_from_drift(c, cov_c, noise, diff, diff_var):
    """(values, covariance) of ke, ko, kn, kno from the Ito drift coefficients."""
    signs = np.array([-1.0, 1.0, -1.0, 1.0])
    values = signs * c
    cov = cov_c * np.outer(signs, signs)
    if noise == "multiplicative":  # Ito correction (D_r - D_theta) q
        values[0] += diff[0] - diff[1]
        cov[0, 0] += diff_var[0] + diff_var[1]
    return values, cov


class InferenceError(ValueError):
    """SFI or JAX failed on a trajectory: the step and the cause, in one line."""


class InferenceWarning(UserWarning):
    """An estimate that cannot be formed from this trajectory (it is NaN)."""


@contextlib.contextmanager
def _step(name):
    """Whatever SFI or JAX raises inside becomes an :class:`InferenceError` naming the
    step: the cause is the trajectory (or a limit of SFI's), not our code."""
    try:
        yield
    except Exception as err:
        raise InferenceError(f"{name} failed ({type(err).__name__}: "
                             f"{' '.join(str(err).split())})") from err


def _entropy_production(inf):
    """SFI's entropy production of a linear fit, or NaN with an :class:`InferenceWarning`
    where SFI cannot form it (its error bar is the square root of ``2 DeltaS + (2
    N_b)^2``, complex when an ill-conditioned Gram matrix makes ``DeltaS`` very negative:
    seen with strong tracking noise)."""
    try:
        return inf.compute_entropy_production()
    except (TypeError, ValueError, ArithmeticError) as err:
        warnings.warn("SFI's entropy production cannot be formed from this trajectory "
                      f"({type(err).__name__}: {' '.join(str(err).split())}); "
                      "entropy_production_sfi is NaN", InferenceWarning, stacklevel=2)
        return {"Sdot_debiased": np.nan, "Sdot_error": np.nan}


def _collection(x, dt):
    SFI = _sfi()
    return SFI.OverdampedLangevinInference(SFI.TrajectoryCollection.from_arrays(X=x, dt=dt))


def _diffusion(inf, basis, linear):
    """Noise strengths and their variances of one diffusion fit on ``inf``."""
    if linear:
        inf.infer_diffusion_linear(basis)
    else:
        inf.infer_diffusion(basis, n_substeps=2)
    inf.compute_diffusion_error()
    d = np.asarray(inf.diffusion_coefficients, dtype=float)
    cov = inf.diffusion_inferred.param_cov
    var = np.full(d.shape, np.nan) if cov is None else np.diag(np.asarray(cov, dtype=float))
    return d, var


def _sandwich(force, diffusion, fields, x, dt):
    """Covariance of linear drift coefficients under state-dependent noise.

    SFI's ``G^-1`` assumes the constant mean diffusion; the moments
    ``M = sum dx . A^-1 b`` (``A = 2 D_mean``) have the variance
    ``H = sum dt b^T A^-1 (2 D(q)) A^-1 b``, so ``Cov = G^-1 H G^-1``
    (equal to ``G^-1`` for constant noise).
    """
    b = np.asarray(fields(x), dtype=float)[:-1]  # (time, d, term), Ito: start points
    d = np.asarray(diffusion.diffusion_inferred(x), dtype=float)[:-1]
    a_inv = np.asarray(force.A_inv, dtype=float)
    h = 2 * dt * np.einsum("tma,mn,tnp,pq,tqb->ab", b, a_inv, d, a_inv, b, optimize=True)
    g_inv = np.linalg.inv(np.asarray(force.force_G, dtype=float))
    return g_inv @ h @ g_inv


def _drift_fit(x, dt, estimator, basis):
    """SFI's inference object after its drift fit on ``basis`` with ``estimator``."""
    inf = _collection(x, dt)
    if estimator == "linear":
        inf.compute_diffusion_constant()
        inf.infer_force_linear(basis)
    else:
        # Clean (model-generated or smoothed) data at coarse sampling: no
        # measurement-noise instrument (SFI's advice), two RK4 substeps.
        inf.infer_force(basis, eiv=False, n_substeps=2)
    return inf


def _fit(x, dt, estimator, noise, bases):
    """One SFI fit of the normal-form drift, and of the diffusion of each noise model.

    Returns the drift coefficients, ``{noise model: (drift covariance, strengths,
    variances)}`` and, for the linear estimator, SFI's entropy production.
    """
    normal_form, _, diffusion = bases
    fits, entropy = {}, None
    with _step(f"SFI's {estimator} drift fit"):
        inf = _drift_fit(x, dt, estimator, normal_form)
        if estimator != "linear":
            inf.compute_force_error()
            cov = np.asarray(inf.force_coefficients_covariance, dtype=float)
        c = np.asarray(inf.force_coefficients, dtype=float)
    if estimator == "linear":
        with _step("SFI's entropy production"):
            entropy = _entropy_production(inf)
    for k, each in enumerate(noise):
        with _step(f"SFI's {estimator} diffusion fit ({each} noise)"):
            if estimator == "linear":  # SFI fits diffusion once per object
                fit = inf if k == 0 else _collection(x, dt)
                if k:
                    fit.compute_diffusion_constant()
                d, var = _diffusion(fit, diffusion[each], linear=True)
                fits[each] = (_sandwich(inf, fit, normal_form, x, dt), d, var)
            else:  # each refit replaces the previous diffusion
                fits[each] = (cov, *_diffusion(inf, diffusion[each], linear=False))
    return c, fits, entropy


def _select_cubic(x, dt, estimator, bases, p=0.05, max_k=10):
    """Terms of the general cubic drift that PASTIS keeps (a boolean per term); the
    beam search stops at ``max_k`` terms (2.5 times the normal form's four)."""
    _, cubic, _ = bases
    with _step("SFI's PASTIS selection among cubic drifts"):
        inf = _drift_fit(x, dt, estimator, cubic)
        inf.sparsify_force(criterion="PASTIS", p=p, max_k=max_k)
    kept = np.zeros(len(NORMAL_FORM_TERMS) + len(COMPLEMENT_TERMS), dtype=bool)
    kept[np.asarray(inf.force_support, dtype=int)] = True
    return kept


def areal_velocity(x, dt, n_blocks=16):
    """Areal velocity ``J = <oint q1 dq2>`` per unit time of sampled data.

    Each step contributes the area of the circular sector between consecutive
    samples, ``r_t r_{t+1} dtheta_t / 2`` (unwrapped ``dtheta``): the polygon
    estimator ``(q1 dq2 - q2 dq1) / 2`` would lose the factor
    ``sin(dtheta) / dtheta`` (8 % at 8.8 samples per beat); both converge to the
    Stratonovich integral as ``dt -> 0``.  Standard error from ``n_blocks``
    consecutive blocks (at most one per step).

    Returns
    -------
    (float, float)
    """
    r = np.hypot(x[:, 0], x[:, 1])
    dtheta = np.diff(np.unwrap(np.arctan2(x[:, 1], x[:, 0])))
    area = 0.5 * r[:-1] * r[1:] * dtheta / dt
    n_blocks = min(n_blocks, area.size)  # a short record: blocks of one step, none empty
    blocks = np.array([b.mean() for b in np.array_split(area, n_blocks)])
    return float(area.mean()), float(blocks.std(ddof=1) / np.sqrt(n_blocks))


def _closed_forms(values, cov, noise, strengths, strength_var):
    """Entropy production and areal velocity of the normal form (oddehd.stochastic.noise) at the
    inferred parameters, with standard errors by the delta method; NaN where the
    parameters have no steady limit cycle (ke >= 0 or kn <= 0)."""
    from .noise import NoisyLimitCycle
    from .normal_form import NormalForm

    p = np.concatenate([values, strengths])
    p_cov = np.zeros((p.size, p.size))
    p_cov[:4, :4] = cov
    p_cov[4:, 4:] = np.diag(strength_var)

    def forms(p):
        d = tuple(p[4:]) * (2 if noise == "additive" else 1)
        try:
            nlc = NoisyLimitCycle(NormalForm(*p[:4]), noise, d[0], d[1])
            return np.array([nlc.entropy_production, nlc.areal_velocity])
        except ValueError:
            return np.full(2, np.nan)

    central = forms(p)
    if not (np.all(np.isfinite(central)) and p[0] < 0):
        return np.full(2, np.nan), np.full(2, np.nan)
    steps = 1e-6 * np.maximum(np.abs(p), 1e-3)
    grad = np.array([(forms(p + h * e) - forms(p - h * e)) / (2 * h)
                     for h, e in zip(steps, np.eye(p.size))])  # (param, form)
    return central, np.sqrt(np.einsum("pi,pq,qi->i", grad, p_cov, grad))


def _estimates(x, dt, noise, estimator, bases):
    """Every fit of one trajectory: the elastic constants, the closed forms at them and
    the noise strengths on (noise, estimator), with standard errors, and SFI's entropy
    production (from the linear fit)."""
    shape = (len(noise), len(estimator))
    elastic = {k: np.full(shape, np.nan) for k in ELASTIC}
    elastic_err = {k: np.full(shape, np.nan) for k in ELASTIC}
    forms = {k: np.full(shape, np.nan) for k in ("entropy_production_normal_form",
                                                  "J_normal_form")}
    forms_err = {k: np.full(shape, np.nan) for k in forms}
    strengths = {}
    entropy = None
    for j, est in enumerate(estimator):
        c, fits, ep = _fit(x, dt, est, noise, bases)
        if ep is not None:
            entropy = ep
        for i, each in enumerate(noise):
            cov_c, d, d_var = fits[each]
            values, cov = _elastic_from_drift(c, cov_c, each, d, d_var)
            for k, name in enumerate(ELASTIC):
                elastic[name][i, j], elastic_err[name][i, j] = values[k], np.sqrt(cov[k, k])
            for k, (value, err) in enumerate(zip(*_closed_forms(values, cov, each, d, d_var))):
                name = list(forms)[k]
                forms[name][i, j], forms_err[name][i, j] = value, err
            for k, name in enumerate(NOISE_PARAMETERS[each]):
                strengths.setdefault(name, (np.full(len(estimator), np.nan),
                                            np.full(len(estimator), np.nan)))
                strengths[name][0][j], strengths[name][1][j] = d[k], np.sqrt(d_var[k])
    return elastic, elastic_err, forms, forms_err, strengths, entropy


def _variables(elastic, elastic_err, forms, forms_err, strengths, entropy, rate_units, J,
               J_err):
    """The fit's variables (Dataset entries) with their CF attributes."""

    def rate(long_name):
        return {"long_name": long_name, "units": rate_units}

    names = {"ke": "even linear elasticity", "ko": "odd linear elasticity",
             "kn": "even nonlinear elasticity", "kno": "odd nonlinear elasticity",
             "D": "additive noise strength", "D_r": "amplitude (radial) noise strength",
             "D_theta": "phase noise strength"}
    data = {}
    for name in ELASTIC:
        data[name] = (("noise", "estimator"), elastic[name], rate(names[name]))
        data[f"{name}_stderr"] = (("noise", "estimator"), elastic_err[name],
                                  rate(f"standard error of {name}"))
    for name, (value, err) in strengths.items():
        data[name] = ("estimator", value, rate(names[name]))
        data[f"{name}_stderr"] = ("estimator", err, rate(f"standard error of {name}"))
    form_names = {"entropy_production_normal_form": "entropy production rate of the normal "
                  "form at the inferred parameters (closed form), k_B per unit time",
                  "J_normal_form": "areal velocity of the normal form at the inferred "
                  "parameters (closed form)"}
    for name, long_name in form_names.items():
        data[name] = (("noise", "estimator"), forms[name], rate(long_name))
        data[f"{name}_stderr"] = (("noise", "estimator"), forms_err[name],
                                  rate(f"standard error of {name} (delta method)"))
    data["J"] = ((), J, rate("areal velocity <oint q1 dq2> per unit time of the data"))
    data["J_stderr"] = ((), J_err, rate("standard error of J (block means)"))
    if entropy is not None:
        data["entropy_production_sfi"] = ((), entropy["Sdot_debiased"], rate(
            "entropy production rate, SFI (linear normal-form fit, constant mean D, "
            "debiased), k_B per unit time"))
        data["entropy_production_sfi_stderr"] = ((), entropy["Sdot_error"],
                                                 rate("standard error of the SFI estimate"))
    return data


def fit_normal_form(q, noise=FITTED_NOISE_MODELS, estimator=ESTIMATORS, select_model=True):
    """Fit the stochastic normal form to a trajectory in the (q1, q2) plane.

    Parameters
    ----------
    q : xarray.DataArray
        Apparent coordinates on (``time``, ``mode``), uniformly sampled; the first
        two modes are used.  Rates come out in the inverse unit of ``time``.
    noise : str or sequence of {"additive", "multiplicative"}
        Noise models to fit.
    estimator : str or sequence of {"linear", "parametric"}
        SFI estimator families.
    select_model : bool
        Also sparsify a general cubic drift with PASTIS (recommended estimator).

    Returns
    -------
    xarray.Dataset
        ``ke, ko, kn, kno`` on (``noise``, ``estimator``); ``D`` (additive) and
        ``D_r, D_theta`` (multiplicative) on ``estimator``; each with
        ``<name>_stderr``.  ``J`` (the data's areal velocity) and
        ``entropy_production_sfi`` (SFI's estimate from the linear normal-form fit,
        debiased, with the constant average diffusion), with standard errors;
        ``pastis_kept`` on ``term`` and ``n_terms_beyond_normal_form``.
        Attributes: ``samples_per_period``, ``recommended_estimator``.
    """
    noise = (noise,) if isinstance(noise, str) else tuple(noise)
    estimator = (estimator,) if isinstance(estimator, str) else tuple(estimator)
    for name, values, allowed in (("noise", noise, FITTED_NOISE_MODELS),
                                  ("estimator", estimator, ESTIMATORS)):
        bad = [v for v in values if v not in allowed]
        if bad or not values:
            raise ValueError(f"{name} must be among {allowed}, got {values}")
    x, dt = check_trajectory(q)
    _sfi()  # the extra is installed, or one line says which to install
    units = q["time"].attrs.get("units", "1")
    rate_units = "s-1" if units == "s" else ("1" if units == "1" else f"({units})-1")
    bases = _bases()
    J, J_err = areal_velocity(x, dt)
    phase_step = np.mean(np.diff(np.unwrap(np.arctan2(x[:, 1], x[:, 0]))))
    samples_per_period = 2 * np.pi / max(abs(phase_step), 1e-300)
    recommended = "parametric" if samples_per_period < COARSE_SAMPLES_PER_PERIOD else "linear"

    elastic, elastic_err, forms, forms_err, strengths, entropy = _estimates(
        x, dt, noise, estimator, bases)
    data = _variables(elastic, elastic_err, forms, forms_err, strengths, entropy, rate_units,
                      J, J_err)
    coords = {"noise": ("noise", list(noise), {"long_name": "noise model"}),
              "estimator": ("estimator", list(estimator),
                            {"long_name": "SFI estimator family"})}
    if select_model:
        kept = _select_cubic(x, dt, recommended if recommended in estimator else estimator[0],
                             bases)
        data["pastis_kept"] = ("term", kept.astype(np.int8),
                               {"long_name": "term of the general cubic drift kept by PASTIS",
                                "units": "1"})
        data["n_terms_beyond_normal_form"] = ((), int(kept[len(NORMAL_FORM_TERMS):].sum()), {
            "long_name": "cubic drift terms outside the normal form kept by PASTIS",
            "units": "1"})
        coords["term"] = ("term", list(NORMAL_FORM_TERMS + COMPLEMENT_TERMS),
                          {"long_name": "drift term (vector field)"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs = {"samples_per_period": float(samples_per_period),
                "sampling_interval": dt, "time_units": units, "n_samples": int(x.shape[0]),
                "recommended_estimator": recommended}
    return ds
