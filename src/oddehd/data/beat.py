"""The beat's frequency and the wave's direction of travel, from the whole record.

Two independent reads of the frequency: the slope of the unwrapped phase of (q1, q2)
against time (:func:`oddehd.data.shape_basis.phase_frequency`, the record's mean rate),
and the peak of the periodogram of q1 (zero-padded, refined by a parabola).  They
differ when the phase does not advance steadily (a noisy record whose orbit passes
near the origin unwraps to a wrong slope: the public raw record once read -3.60 Hz).

The direction of travel is read twice too.  From the data alone (the kymograph): the
complex amplitude ``A(s) = sum_t (sigma(s, t) - sigma0(s)) e^{-2 pi i f t}`` at the
beat frequency ``f`` has the phase ``-k s`` for a wave ``cos(k s - 2 pi f t)``, so a
phase that falls along the flagellum is a wave from the base to the tip.  From the
shape basis: the modes turn counter-clockwise by convention
(:mod:`oddehd.data.shape_basis`), ``sigma - sigma0 = Re[(W1 - i W2) e^{i phi}]``, so
the phase of ``W1 - i W2`` along s gives the direction in which a positive phase
frequency carries the wave.  The two agree on a record whose phase advances; they
disagree when its sign came out wrong.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..filament.shape_basis import ShapeBasis

__all__ = ["DIRECTIONS", "MAX_FREQUENCY_DISAGREEMENT", "spectral_frequency",
           "wave_direction", "mode_direction", "beat_diagnostics"]

#: Directions of travel of the wave along the flagellum.
DIRECTIONS = ("base_to_tip", "tip_to_base")
#: The two reads of the beat frequency disagreeing by more than this fraction: a warning.
MAX_FREQUENCY_DISAGREEMENT = 0.05
#: Zero padding of the periodogram.
PADDING = 16


def spectral_frequency(q: xr.DataArray) -> float:
    """The frequency of the highest peak of the periodogram of q1 (cycles per unit of
    ``time``), refined by the parabola through the peak and its neighbours in log power.

    Parameters
    ----------
    q : xarray.DataArray
        On (``time``, ``mode``), uniformly sampled; NaN frames count as zero.

    Returns
    -------
    float
    """
    x = np.nan_to_num(q.sel(mode=q.mode.values[0]).values.astype(float))
    x = x - x.mean()
    dt = float(np.median(np.diff(q.time.values)))
    n = x.size * PADDING
    power = np.abs(np.fft.rfft(x, n=n)) ** 2
    freq = np.fft.rfftfreq(n, dt)
    i = int(np.argmax(power[1:])) + 1
    if 0 < i < power.size - 1 and power[i - 1] > 0 and power[i + 1] > 0:
        lp = np.log(power[i - 1:i + 2])
        curvature = lp[0] - 2 * lp[1] + lp[2]
        if curvature < 0:
            return float(freq[i] + 0.5 * (lp[0] - lp[2]) / curvature * (freq[1] - freq[0]))
    return float(freq[i])


def _phase_slope(values: np.ndarray, s: np.ndarray) -> float:
    """Least-squares slope of the unwrapped phase of complex ``values`` along ``s``,
    weighted by their magnitude (the wave's amplitude)."""
    phase = np.unwrap(np.angle(values))
    w = np.abs(values)
    return float(np.polyfit(s, phase, 1, w=w / w.max())[0])


def wave_direction(sigma: xr.DataArray, frequency: float) -> tuple[str, float]:
    """Direction of travel of the wave from the kymograph alone, and its wavenumber.

    Parameters
    ----------
    sigma : xarray.DataArray
        Relative angles on (``time``, ``s``); NaN frames are left out.
    frequency : float
        The beat frequency, cycles per unit of ``time`` (its magnitude is used).

    Returns
    -------
    (str, float)
        :data:`DIRECTIONS` entry and ``|d phase / ds|`` (radians per flagellum length).
    """
    data = sigma.transpose("time", "s")
    ok = np.all(np.isfinite(data.values), axis=1)
    values = data.values[ok]
    t = data.time.values[ok]
    amplitude = np.exp(-2j * np.pi * abs(frequency) * t) @ (values - values.mean(axis=0))
    slope = _phase_slope(amplitude, data.s.values)
    return ("base_to_tip" if slope < 0 else "tip_to_base"), abs(slope)


def mode_direction(basis: ShapeBasis | xr.Dataset) -> str:
    """The direction in which a counter-clockwise turn in (q1, q2) carries the wave:
    the phase of ``W1 - i W2`` along s (module docstring)."""
    w = basis.W.values
    slope = _phase_slope(w[:, 0] - 1j * w[:, 1], basis.s.values)
    return "base_to_tip" if slope < 0 else "tip_to_base"


def beat_diagnostics(sigma: xr.DataArray, basis: xr.Dataset) -> dict[str, Any]:
    """Both reads of the beat frequency and of the direction of travel (module
    docstring), and whether they agree.

    Parameters
    ----------
    sigma : xarray.DataArray
        Relative angles on (``time``, ``s``).
    basis : xarray.Dataset
        Their basis with ``q`` and the ``phase_frequency`` attribute
        (:func:`oddehd.data.shape_basis.basis_dataset`).

    Returns
    -------
    dict
        ``beat_frequency`` (the phase slope), ``beat_frequency_spectrum``,
        ``beat_frequency_disagreement`` (relative), ``wave_direction`` (kymograph),
        ``wavenumber`` (radians per flagellum length), ``mode_wave_direction`` (the
        basis with the fitted sign) and ``beat_consistent`` (1 when the frequencies
        agree within :data:`MAX_FREQUENCY_DISAGREEMENT` and the two directions agree).
    """
    slope = float(basis.attrs["phase_frequency"])
    spectrum = spectral_frequency(basis.q)
    direction, wavenumber = wave_direction(sigma, spectrum)
    by_modes = mode_direction(basis)
    if slope < 0:  # the phase ran clockwise: the modes carry the wave the other way
        by_modes = DIRECTIONS[1 - DIRECTIONS.index(by_modes)]
    disagreement = abs(abs(slope) - spectrum) / spectrum if spectrum > 0 else np.inf
    return {"beat_frequency": slope, "beat_frequency_spectrum": spectrum,
            "beat_frequency_disagreement": float(disagreement), "wave_direction": direction,
            "wavenumber": float(wavenumber), "mode_wave_direction": by_modes,
            "beat_consistent": int(disagreement <= MAX_FREQUENCY_DISAGREEMENT
                                   and direction == by_modes and slope > 0)}
