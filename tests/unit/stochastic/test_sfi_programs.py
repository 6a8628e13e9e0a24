"""SFI's compiled parametric programs shared between fits (oddehd.stochastic._sfi_programs):
a refit of a shape seen before traces none of SFI's chunk programs, and gives the same
numbers, bit for bit, as a fit with programs of its own."""

import types

import jax.monitoring
import numpy as np

from oddehd.stochastic import _sfi_programs
from oddehd.stochastic.inference import fit_constants, fit_normal_form
from oddehd.stochastic.sfi import sfi_bases
from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.normal_form import NormalForm
from oddehd.stochastic.sde import trajectories

STRENGTHS = (0.1, 0.2)  # D_r, D_theta
DT = 2 * np.pi / 1.5 / 16  # 16 samples a period


def _record(seed, n_samples=291):
    """A short multiplicative-noise record (an odd length: its programs are its own)."""
    model = NoisyLimitCycle(NormalForm(-1.0, 1.0, 1.0, 0.5), "multiplicative", *STRENGTHS)
    return trajectories(model, n_samples=n_samples, sample_interval=DT,
                        n_traj=1, seed=seed).isel(trajectory=0)


def _chunk_traces(fit, *args):
    """The result of ``fit(*args)`` and how many of SFI's chunk programs it traced."""
    names = []

    def listen(event, duration, **kwargs):
        if event == "/jax/core/compile/jaxpr_trace_duration":
            names.append(kwargs.get("fun_name", ""))

    jax.monitoring.register_event_duration_secs_listener(listen)
    try:
        out = fit(*args)
    finally:
        jax.monitoring.unregister_event_duration_listener(listen)
    return out, sum(name == "fn" for name in names)  # ExactRuns._get_chunk_fn's closures


def test_a_bootstrap_refit_reuses_the_programs_and_its_numbers():
    first, second = (_record(seed).values for seed in (1, 2))
    args = ("multiplicative", "parametric", STRENGTHS)
    fit_constants(first, DT, *args)
    alone, alone_traces = _chunk_traces(fit_constants.__wrapped__, second, DT, *args)
    shared, shared_traces = _chunk_traces(fit_constants, second, DT, *args)
    assert alone_traces >= 1  # without sharing SFI retraces (and the listener sees it)
    assert shared_traces == 0
    np.testing.assert_array_equal(shared, alone)


def test_a_full_parametric_fit_is_the_same_with_shared_programs():
    q = _record(3)
    kwargs = dict(noise="multiplicative", estimator="parametric", select_model=False)
    alone = fit_normal_form.__wrapped__(q, **kwargs).to_dataset()
    shared = fit_normal_form(q, **kwargs).to_dataset()
    for name in alone.data_vars:
        np.testing.assert_array_equal(shared[name].values, alone[name].values, err_msg=name)


def test_only_runners_of_understood_configurations_share():
    psf = sfi_bases()[0].to_psf()
    assert sfi_bases()[0].to_psf() is psf  # one PSF per shared basis
    runner = types.SimpleNamespace(_F=psf, _aux_models=(), _n_sub=2, _w=0.0,
                                   _integrator="rk4", _coll=object(), _chunk_fn={})
    key = _sfi_programs._config_key(runner)
    assert key is not None and ("_coll", runner._coll) not in key
    assert _sfi_programs._config_key(types.SimpleNamespace(**vars(runner) | {"_n_sub": 4})) != key
    for other in ({"_F": sfi_bases()[0].root}, {"_aux_models": (object(),)},
                  {"_jitter": np.array(1e-7)}):
        assert _sfi_programs._config_key(types.SimpleNamespace(**vars(runner) | other)) is None
