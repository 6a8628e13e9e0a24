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

Measurement noise (tracking errors: ``y_t = q_t + eta_t``, white, covariance
``Lambda``) biases both halves of a fit.  Given ``Lambda`` (estimated independently,
:mod:`oddehd.data.tracking`), the noise strengths are corrected for it: the
local diffusion estimates of SFI's ``WeakNoise`` stencil (linear) and of the
parametric residuals carry ``1.5 Lambda / dt`` and ``Lambda / dt`` respectively,
projected onto the diffusion basis and subtracted (with 10 % of the subtraction
added to the standard error: ``Lambda`` is itself an estimate).  Where it is not small beside
the process noise (``tr Lambda > 0.3 tr(D) dt``) the drift estimators switch to
SFI's noise-robust variants: Stratonovich moments with the shifted Gram (linear
``preset="robust"``) and the errors-in-variables instrument (parametric
``eiv=True``); below that the clean ones stay less biased (docs/noise_inference.md).
A record made of blocks (a bootstrap resample) is passed as one array with a NaN
row between blocks: SFI's mask drops the increments across the joins.
"""

from __future__ import annotations

import contextlib
import functools
import os
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from ..stopping import check_stop
from . import _sfi_programs
from .trajectory import check_trajectory
from ..errors import InferenceError, InferenceWarning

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
#: Measurement-noise ratio ``tr Lambda / (tr(D) dt)`` above which the drift estimators
#: switch to SFI's noise-robust variants.
ROBUST_RATIO = 0.3
#: Above this measurement-noise ratio even the noise-robust linear drift fails (ke about
#: -2200 for -30 at a ratio of 16 on synthetic microscopy; fine at 0.45): a warning.
MAX_LINEAR_RATIO = 3.0
#: Bias of the local diffusion estimates per unit ``Lambda / dt``: SFI's WeakNoise
#: stencil ``(dx_t - dx_{t-1})^2 / (4 dt)`` (linear family) and the one-step residual
#: ``(dx_t - Phi dt)^2 / (2 dt)`` (parametric family).
DIFFUSION_BIAS = {"linear": 1.5, "parametric": 1.0}
#: Relative uncertainty of an estimated measurement noise Lambda (the image of the
#: tracking noise in q agrees with the change that the noise made to within 4-12 % on
#: synthetic records: docs/odd_modulus_from_data.md), carried into the corrected noise
#: strengths' standard errors.
MEASUREMENT_NOISE_RTOL = 0.1
#: Labels of the terms of the general cubic drift (normal form first).
NORMAL_FORM_TERMS = ("q", "Jq", "r2 q", "r2 Jq")
COMPLEMENT_TERMS = ("1 ey", "1 ex", "x ey", "y ey", "x2 ex", "xy ex", "y2 ex", "x2 ey",
                    "xy ey", "y2 ey", "xy2 ex", "y3 ex", "x3 ey", "x2y ey", "xy2 ey", "y3 ey")


def prefer_cpu():
    """Ask JAX for the CPU unless ``$JAX_PLATFORMS`` says otherwise: a fit of two
    coordinates gains nothing from an accelerator, and probing for one costs seconds.
    Call it before the first fit (JAX reads the variable when it starts); the command
    and the workflow's fitting scripts do."""
    os.environ.setdefault("JAX_PLATFORMS", "cpu")


def _sfi():
    """Import SFI (the ``inference`` extra) with double precision and JAX's persistent
    compilation cache (most of a small fit's time is XLA compilation; $ODDEHD_JAX_CACHE,
    default ~/.cache/oddehd/jax, empty to turn it off), at the first fit, not on import.
    The platform is JAX's choice ($JAX_PLATFORMS: :func:`prefer_cpu`)."""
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
    instead of 1.0 s; the results are identical), and each hands out one PSF, whose
    parametric programs later fits share (:mod:`._sfi_programs`)."""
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
    shared = _sfi_programs.shared_basis
    return (shared(normal_form), shared(cubic),
            {name: shared(basis) for name, basis in diffusion.items()})


def _elastic_from_drift(c, cov_c, noise, diff, diff_var):
    """(values, covariance) of ke, ko, kn, kno from the Ito drift coefficients."""
    signs = np.array([-1.0, 1.0, -1.0, 1.0])
    values = signs * c
    cov = cov_c * np.outer(signs, signs)
    if noise == "multiplicative":  # Ito correction (D_r - D_theta) q
        values[0] += diff[0] - diff[1]
        cov[0, 0] += diff_var[0] + diff_var[1]
    return values, cov


@contextlib.contextmanager
def _step(name):
    """Whatever SFI or JAX raises inside becomes an :class:`InferenceError` naming the
    step: the cause is the trajectory (or a limit of SFI's), not our code.  A safe point
    of a stop request before and after (:func:`oddehd.stopping.check_stop`: JAX can
    swallow the signal's exception)."""
    check_stop()
    try:
        yield
        check_stop()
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
    """SFI's inference object on ``x``; NaN rows (joins between blocks) are masked."""
    SFI = _sfi()
    valid = np.all(np.isfinite(x), axis=1)
    if valid.all():
        data = SFI.TrajectoryCollection.from_arrays(X=x, dt=dt)
    else:
        data = SFI.TrajectoryCollection.from_arrays(X=np.where(valid[:, None], x, 0.0), dt=dt,
                                                    mask=valid)
    return SFI.OverdampedLangevinInference(data)


def _steps(x):
    """Start and end points of the increments that do not cross a join (NaN row)."""
    ok = np.all(np.isfinite(x[:-1]), axis=1) & np.all(np.isfinite(x[1:]), axis=1)
    return x[:-1][ok], x[1:][ok]


def _diffusion_fields(noise, x):
    """The diffusion basis of ``noise`` evaluated on ``x``: (time, d, d, term)."""
    if noise == "additive":
        return np.broadcast_to(np.eye(2)[None, :, :, None], (x.shape[0], 2, 2, 1))
    jx = np.stack([-x[:, 1], x[:, 0]], axis=1)
    return np.stack([np.einsum("ti,tj->tij", x, x), np.einsum("ti,tj->tij", jx, jx)], -1)


def measurement_bias(noise, x, bias):
    """Noise strengths that a constant bias ``bias`` (d, d) of the local diffusion
    estimates adds to a least-squares fit on the basis of ``noise`` along ``x``.

    Parameters
    ----------
    noise : {"additive", "multiplicative"}
    x : numpy.ndarray, shape (time, 2)
        Points of the fit (NaN rows ignored).
    bias : numpy.ndarray, shape (2, 2)

    Returns
    -------
    numpy.ndarray
        One value per noise strength (:data:`NOISE_PARAMETERS`).
    """
    x = x[np.all(np.isfinite(x), axis=1)]
    b = _diffusion_fields(noise, x)
    gram = np.einsum("tija,tijb->ab", b, b)
    return np.linalg.solve(gram, np.einsum("tija,ij->a", b, bias))


def _robust(x, dt, measurement_noise):
    """Whether measurement noise is large enough for the noise-robust drift estimators,
    and the ratio ``tr Lambda / (tr(D) dt)`` with ``D`` from second differences
    (corrected for ``Lambda``)."""
    if measurement_noise is None:
        return False, 0.0
    lam = float(np.trace(measurement_noise))
    a, b = _steps(x)
    dx = b - a
    ok = np.all(np.isfinite(dx[1:]), axis=1) & np.all(np.isfinite(dx[:-1]), axis=1)
    dd = (dx[1:] - dx[:-1])[ok]
    d_dt = max(float(np.mean(np.sum(dd**2, axis=1))) / 4 - 1.5 * lam, 1e-300)
    ratio = lam / d_dt
    return ratio > ROBUST_RATIO, ratio


def _diffusion(inf, basis, linear, robust=False):
    """Noise strengths and their variances of one diffusion fit on ``inf`` (with the
    WeakNoise stencil, whose measurement-noise bias is known, when ``robust``)."""
    if linear:
        inf.infer_diffusion_linear(basis, **({"M_mode": "WeakNoise"} if robust else {}))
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
    ``H = sum dt b^T A^-1 (2 D(q)) A^-1 b``, so ``Cov = G^-1 H G^-T``
    (equal to ``G^-1`` for constant noise; the shifted Gram of the noise-robust
    estimator is not symmetric).
    """
    start, _ = _steps(x)  # Ito: start points of the increments used
    b = np.asarray(fields(start), dtype=float)  # (time, d, term)
    d = np.asarray(diffusion.diffusion_inferred(start), dtype=float)
    a_inv = np.asarray(force.A_inv, dtype=float)
    h = 2 * dt * np.einsum("tma,mn,tnp,pq,tqb->ab", b, a_inv, d, a_inv, b, optimize=True)
    g_inv = np.linalg.inv(np.asarray(force.force_G, dtype=float))
    return g_inv @ h @ g_inv.T


def _drift_fit(x, dt, estimator, basis, corrected=False, robust=False):
    """SFI's inference object after its drift fit on ``basis`` with ``estimator``:
    the noise-robust variants when ``robust``; with a known measurement noise
    (``corrected``) the linear family normalises by the WeakNoise diffusion."""
    inf = _collection(x, dt)
    if estimator == "linear":
        inf.compute_diffusion_constant(**({"method": "WeakNoise"} if corrected else {}))
        inf.infer_force_linear(basis, preset="robust" if robust else
                               ("clean" if corrected else "auto"))
    else:
        # Clean (model-generated or smoothed) data at coarse sampling: no
        # measurement-noise instrument (SFI's advice), two RK4 substeps.
        inf.infer_force(basis, eiv=bool(robust), n_substeps=2)
    return inf


def _fit(x, dt, estimator, noise, bases, measurement_noise=None):
    """One SFI fit of the normal-form drift, and of the diffusion of each noise model.

    Returns the drift coefficients, ``{noise model: (drift covariance, strengths,
    variances)}``, for the linear estimator SFI's entropy production (else None),
    and whether the noise-robust drift estimators were used.
    """
    normal_form, _, diffusion = bases
    corrected = measurement_noise is not None
    robust, ratio = _robust(x, dt, measurement_noise)
    linear = estimator == "linear"
    if linear and ratio > MAX_LINEAR_RATIO:
        warnings.warn(f"the measurement noise is {ratio:.3g} times the process noise per step: "
                      "the linear estimator's drift is not reliable there (use the "
                      "parametric estimator)", InferenceWarning, stacklevel=2)
    fits, entropy = {}, None
    with _step(f"SFI's {estimator} drift fit"):
        inf = _drift_fit(x, dt, estimator, normal_form, corrected, robust)
        if not linear:
            inf.compute_force_error()
            cov = np.asarray(inf.force_coefficients_covariance, dtype=float)
        c = np.asarray(inf.force_coefficients, dtype=float)
        # The instrument's own noise profile is not the residuals' (it underestimates
        # Lambda): the parametric strengths come from the plain fit's residuals, whose
        # bias Lambda / dt is known.
        residuals = _drift_fit(x, dt, estimator, normal_form) if robust and not linear else inf
    if linear:
        with _step("SFI's entropy production"):
            entropy = _entropy_production(inf)
    for k, each in enumerate(noise):
        with _step(f"SFI's {estimator} diffusion fit ({each} noise)"):
            if linear:  # SFI fits diffusion once per object
                fit = inf if k == 0 else _collection(x, dt)
                if k:
                    fit.compute_diffusion_constant(**({"method": "WeakNoise"} if corrected
                                                      else {}))
                d, var = _diffusion(fit, diffusion[each], linear=True, robust=corrected)
                drift_cov = _sandwich(inf, fit, normal_form, x, dt)
            else:  # each refit replaces the previous diffusion
                d, var = _diffusion(residuals, diffusion[each], linear=False)
                drift_cov = cov
        if corrected:
            scale = DIFFUSION_BIAS[estimator] / dt
            shift = measurement_bias(each, x, scale * np.asarray(measurement_noise, float))
            d = d - shift
            var = var + (MEASUREMENT_NOISE_RTOL * shift) ** 2  # Lambda is an estimate
            if not np.all(d > 0):
                ratio = _robust(x, dt, measurement_noise)[1]
                warnings.warn(f"the measurement noise (ratio {ratio:.3g} "
                              f"to the process noise per step) leaves no positive {each} noise "
                              f"strength ({estimator} estimator): its strengths are NaN",
                              InferenceWarning, stacklevel=2)
                d = np.full_like(d, np.nan)
        fits[each] = (drift_cov, d, var)
    return c, fits, entropy, robust


def _select_cubic(x, dt, estimator, bases, measurement_noise=None, p=0.05, max_k=10):
    """Terms of the general cubic drift that PASTIS keeps (a boolean per term); the
    beam search stops at ``max_k`` terms (2.5 times the normal form's four)."""
    _, cubic, _ = bases
    robust, _ = _robust(x, dt, measurement_noise)
    with _step("SFI's PASTIS selection among cubic drifts"):
        inf = _drift_fit(x, dt, estimator, cubic, measurement_noise is not None, robust)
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
    a, b = _steps(x)  # the increments that do not cross a gap (NaN row)
    dtheta = np.angle((b[:, 0] + 1j * b[:, 1]) * (a[:, 0] - 1j * a[:, 1]))
    area = 0.5 * np.hypot(*a.T) * np.hypot(*b.T) * dtheta / dt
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


def _estimates(x, dt, noise, estimator, bases, measurement_noise=None):
    """Every fit of one trajectory: the elastic constants, the closed forms at them and
    the noise strengths on (noise, estimator), with standard errors, SFI's entropy
    production (from the linear fit), the elastic constants' covariance matrices
    (noise, estimator, 4, 4) and whether each estimator used its noise-robust variant."""
    shape = (len(noise), len(estimator))
    covariance = np.full(shape + (len(ELASTIC),) * 2, np.nan)
    robust = np.zeros(len(estimator), dtype=bool)
    elastic = {k: np.full(shape, np.nan) for k in ELASTIC}
    elastic_err = {k: np.full(shape, np.nan) for k in ELASTIC}
    forms = {k: np.full(shape, np.nan) for k in ("entropy_production_normal_form",
                                                  "J_normal_form")}
    forms_err = {k: np.full(shape, np.nan) for k in forms}
    strengths = {}
    entropy = None
    for j, est in enumerate(estimator):
        c, fits, ep, robust[j] = _fit(x, dt, est, noise, bases, measurement_noise)
        if ep is not None:
            entropy = ep
        for i, each in enumerate(noise):
            cov_c, d, d_var = fits[each]
            values, cov = _elastic_from_drift(c, cov_c, each, d, d_var)
            if np.any(np.diag(cov) < 0):  # the shifted Gram is not symmetric: rarely
                warnings.warn(f"SFI's {est} drift covariance ({each} noise) has a negative "
                              "variance on this trajectory: its standard errors are NaN",
                              InferenceWarning, stacklevel=2)
                cov = np.full_like(cov, np.nan)
            covariance[i, j] = cov
            for k, name in enumerate(ELASTIC):
                elastic[name][i, j], elastic_err[name][i, j] = values[k], np.sqrt(cov[k, k])
            for k, (value, err) in enumerate(zip(*_closed_forms(values, cov, each, d, d_var))):
                name = list(forms)[k]
                forms[name][i, j], forms_err[name][i, j] = value, err
            for k, name in enumerate(NOISE_PARAMETERS[each]):
                strengths.setdefault(name, (np.full(len(estimator), np.nan),
                                            np.full(len(estimator), np.nan)))
                strengths[name][0][j], strengths[name][1][j] = d[k], np.sqrt(d_var[k])
    return elastic, elastic_err, forms, forms_err, strengths, entropy, covariance, robust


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


def _reusing_programs(fit):
    """``fit`` with SFI's compiled parametric programs shared between its fits and
    those of earlier calls (:mod:`oddehd.stochastic._sfi_programs`)."""
    @functools.wraps(fit)
    def wrapper(*args, **kwargs):
        with _sfi_programs.shared():
            return fit(*args, **kwargs)
    return wrapper


@_reusing_programs
def fit_normal_form(q, noise=FITTED_NOISE_MODELS, estimator=ESTIMATORS, select_model=True,
                    measurement_noise=None):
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
    measurement_noise : array_like, shape (2, 2), optional
        Covariance ``Lambda`` of white measurement noise on (q1, q2) (from
        :func:`oddehd.data.tracking.measurement_noise`); the fit is corrected for it
        (module docstring).  None: the trajectory is taken as exact.

    Returns
    -------
    xarray.Dataset
        ``ke, ko, kn, kno`` on (``noise``, ``estimator``); ``D`` (additive) and
        ``D_r, D_theta`` (multiplicative) on ``estimator``; each with
        ``<name>_stderr``.  ``J`` (the data's areal velocity) and
        ``entropy_production_sfi`` (SFI's estimate from the linear normal-form fit,
        debiased, with the constant average diffusion), with standard errors;
        ``pastis_kept`` on ``term`` and ``n_terms_beyond_normal_form``;
        ``elastic_cov``, the covariance of (ke, ko, kn, kno) on (``noise``,
        ``estimator``, ``parameter``, ``parameter_prime``), and
        ``noise_robust_drift`` on ``estimator``.  Attributes:
        ``samples_per_period``, ``recommended_estimator``,
        ``measurement_noise_variance`` (``tr Lambda / 2``) and
        ``measurement_noise_ratio`` (``tr Lambda / (tr(D) dt)``).
    """
    noise = (noise,) if isinstance(noise, str) else tuple(noise)
    estimator = (estimator,) if isinstance(estimator, str) else tuple(estimator)
    for name, values, allowed in (("noise", noise, FITTED_NOISE_MODELS),
                                  ("estimator", estimator, ESTIMATORS)):
        bad = [v for v in values if v not in allowed]
        if bad or not values:
            raise ValueError(f"{name} must be among {allowed}, got {values}")
    x, dt = check_trajectory(q)
    if measurement_noise is not None:
        measurement_noise = np.asarray(measurement_noise, dtype=float)
        if (measurement_noise.shape != (2, 2) or not np.all(np.isfinite(measurement_noise))
                or np.any(np.linalg.eigvalsh(measurement_noise + measurement_noise.T) < 0)):
            raise ValueError("measurement_noise must be a finite positive semi-definite "
                             f"2 x 2 matrix, got {measurement_noise.tolist()}")
    _sfi()  # the extra is installed, or one line says which to install
    units = q["time"].attrs.get("units", "1")
    rate_units = "s-1" if units == "s" else ("1" if units == "1" else f"({units})-1")
    bases = _bases()
    J, J_err = areal_velocity(x, dt)
    start, end = _steps(x)
    phase_step = np.mean(np.angle((end[:, 0] + 1j * end[:, 1])
                                  * (start[:, 0] - 1j * start[:, 1])))  # no 0 / 0
    samples_per_period = 2 * np.pi / max(abs(phase_step), 1e-300)
    ratio = _robust(x, dt, measurement_noise)[1]
    recommended = recommended_estimator(samples_per_period, ratio)

    elastic, elastic_err, forms, forms_err, strengths, entropy, covariance, robust = _estimates(
        x, dt, noise, estimator, bases, measurement_noise)
    data = _variables(elastic, elastic_err, forms, forms_err, strengths, entropy, rate_units,
                      J, J_err)
    data["elastic_cov"] = (("noise", "estimator", "parameter", "parameter_prime"), covariance,
                           {"long_name": "covariance of the fitted (ke, ko, kn, kno)",
                            "units": f"({rate_units})2"})
    data["noise_robust_drift"] = ("estimator", robust.astype(np.int8), {
        "long_name": "drift fitted with SFI's measurement-noise-robust variant", "units": "1"})
    coords = {"noise": ("noise", list(noise), {"long_name": "noise model"}),
              "estimator": ("estimator", list(estimator),
                            {"long_name": "SFI estimator family"}),
              "parameter": ("parameter", list(ELASTIC)),
              "parameter_prime": ("parameter_prime", list(ELASTIC))}
    if select_model:
        kept = _select_cubic(x, dt, recommended if recommended in estimator else estimator[0],
                             bases, measurement_noise)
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
                "recommended_estimator": recommended,
                "measurement_noise_variance": (0.0 if measurement_noise is None else
                                               float(np.trace(measurement_noise)) / 2),
                "measurement_noise_ratio": ratio}
    return ds


def recommended_estimator(samples_per_period, measurement_noise_ratio):
    """The estimator family to trust: the parametric one for coarse sampling (fewer than
    :data:`COARSE_SAMPLES_PER_PERIOD` samples a beat, SFI's guidance) and wherever the
    measurement noise is above :data:`MAX_LINEAR_RATIO` times the process noise per step
    (where even the noise-robust linear drift fails: docs/odd_modulus_from_data.md);
    the linear one otherwise."""
    if samples_per_period < COARSE_SAMPLES_PER_PERIOD or measurement_noise_ratio > MAX_LINEAR_RATIO:
        return "parametric"
    return "linear"


@_reusing_programs
def fit_constants(x, dt, noise, estimator, strengths, measurement_noise=None):
    """The elastic constants (ke, ko, kn, kno) of a resample, its noise held fixed.

    The lean form of :func:`fit_normal_form` for a bootstrap: only the drift is
    refitted, with the noise strengths of the full fit (``strengths``, in the order
    of :data:`NOISE_PARAMETERS`), which also set the Ito correction of ``ke``
    (multiplicative noise) and, for the parametric estimator, the fixed diffusion
    and measurement noise of SFI's fast path (no noise profile; 0.1-0.25 s a refit of a
    shape seen before, its programs shared, against 3.4 s with the profile).  ``x`` may
    be made of blocks separated by NaN rows (SFI's mask drops the increments across
    them).

    Parameters
    ----------
    x : numpy.ndarray, shape (time, 2)
    dt : float
    noise : {"additive", "multiplicative"}
    estimator : {"linear", "parametric"}
    strengths : sequence of float
    measurement_noise : array_like, shape (2, 2), optional

    Returns
    -------
    numpy.ndarray, shape (4,)
    """
    _sfi()
    x = np.asarray(x, dtype=float)
    lam = None if measurement_noise is None else np.asarray(measurement_noise, dtype=float)
    robust, _ = _robust(x, dt, lam)
    normal_form = _bases()[0]
    strengths = np.asarray(strengths, dtype=float)
    with _step(f"SFI's {estimator} drift fit"):
        if estimator == "linear":
            inf = _drift_fit(x, dt, estimator, normal_form, lam is not None, robust)
        else:
            points = x[np.all(np.isfinite(x), axis=1)]
            mean_d = np.einsum("tija,a->ij", _diffusion_fields(noise, points), strengths)
            inf = _collection(x, dt)
            inf.infer_force(normal_form, eiv=bool(robust), n_substeps=2,
                            D=mean_d / points.shape[0],
                            Lambda=np.zeros((2, 2)) if lam is None else lam)
        c = np.asarray(inf.force_coefficients, dtype=float)
    values, _ = _elastic_from_drift(c, np.zeros((4, 4)), noise, strengths, np.zeros(2))
    return values
