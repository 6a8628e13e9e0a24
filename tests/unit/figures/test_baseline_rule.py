"""The comparison rule of the figure baselines (tests/helpers/figure_data.py) on the committed
baselines themselves: rounding passes, a change of one part in a million does not.

Rounding is noise of 1e-12 of a family's scale (between CPUs and BLAS kernels the
baselines differ by at most 1.4e-14 of it); the tolerance is RTOL of each value plus
FAMILY_ATOL of its family's scale.  Loosen either (to 1e-6 or more) and the change tests
fail; measure a variable's absolute part against its own scale again (the rule before
families) and the rounding test fails for the variables that are zero to rounding.
"""

import numpy as np
import pytest
import xarray as xr

from helpers.figure_data import (BASELINE, FAMILY_ATOL, FIGURES, RTOL, Exact, compare,
                                 family_scales, tolerances)

#: Noise that rounding may put on a deterministic value, as a fraction of its family's scale.
ROUNDING = 1e-12
#: The smallest change the comparison must report.
CHANGE = 1e-6


def _deterministic():
    return [(figure, key) for figure in sorted(FIGURES)
            for key, tol in tolerances(figure).items() if isinstance(tol, Exact)]


def _baseline(figure):
    return xr.load_dataset(BASELINE / f"{figure}.nc")


def _with(baseline, key, values):
    out = baseline.copy(deep=True)
    out[key] = (out[key].dims, values)
    return out


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_rounding_noise_on_every_deterministic_variable_passes(figure):
    baseline = _baseline(figure)
    scales = family_scales(baseline, figure)
    noisy = baseline.copy(deep=True)
    rng = np.random.default_rng(0)
    for key, tol in tolerances(figure).items():
        if isinstance(tol, Exact):
            b = baseline[key].values.astype(float)
            noisy[key] = (baseline[key].dims,
                          b + ROUNDING * scales[tol.family] * rng.choice([-1.0, 1.0], b.shape))
    assert not compare(noisy, baseline, figure)


@pytest.mark.parametrize(("figure", "key"), _deterministic())
def test_a_one_in_a_million_change_of_one_variable_is_reported(figure, key):
    """Each deterministic variable moved by 1e-6 of its family's scale is reported, by
    figure and variable (also one that is zero to rounding); moved by 1e-6 of its own
    values, too, unless it is zero to rounding (then there is nothing to move)."""
    baseline = _baseline(figure)
    tol = tolerances(figure)[key]
    scale = family_scales(baseline, figure)[tol.family]
    assert scale > 0, f"{figure}: the family {tol.family} is zero throughout"
    b = baseline[key].values.astype(float)
    changes = [b + CHANGE * scale]
    if np.nanmax(np.abs(b)) > 1e-3 * scale:
        changes.append(b * (1 + CHANGE))
    for changed in changes:
        problems = compare(_with(baseline, key, changed), baseline, figure)
        assert len(problems) == 1, problems
        assert problems[0].startswith(f"{figure}: {key} differs"), problems


def test_a_variable_zero_to_rounding_is_compared_with_its_familys_scale():
    """The real part of the modulus on the free limit cycle (Fig. 12's sinusoid) vanishes
    (docs/hydrodynamics.md): the baseline holds rounding; another CPU's rounding (1.3e-15,
    the difference that failed on an AMD EPYC) passes, a change at 1e-6 of |modulus|
    does not."""
    figure, key = "fig12_convergence", "verification.convergence_sinusoidal.modulus_real"
    baseline = _baseline(figure)
    b = baseline[key].values
    scale = family_scales(baseline, figure)[tolerances(figure)[key].family]
    assert np.abs(b).max() < 1e-10 * scale  # zero to rounding
    assert not compare(_with(baseline, key, b + 1.34e-15), baseline, figure)
    assert compare(_with(baseline, key, b + CHANGE * scale), baseline, figure)


def test_the_tolerances_are_between_rounding_and_a_one_in_a_million_change():
    assert ROUNDING < FAMILY_ATOL < CHANGE and RTOL < CHANGE / 2


def test_a_one_percent_change_is_reported():
    baseline = _baseline("fig6_sinusoidal")
    key = "sinusoidal.modulus.modulus_imag"
    problems = compare(_with(baseline, key, baseline[key].values * 1.01), baseline,
                       "fig6_sinusoidal")
    assert len(problems) == 1 and problems[0].startswith(f"fig6_sinusoidal: {key}")
