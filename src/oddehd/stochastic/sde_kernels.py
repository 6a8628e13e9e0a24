"""The SDE's compiled kernels (numba): the counter-based random streams (splitmix64,
normals by the ziggurat), the step schemes (stochastic Heun in Cartesian and polar
coordinates) and the per-chunk and per-trajectory loops.  One file, because numba's
cache of a compiled function is invalidated only by changes to its own file: its
inlined callees must live beside it.  The engine that runs them and reduces their
output is :mod:`oddehd.stochastic.sde`.
"""

from __future__ import annotations

from typing import Any

import numba as nb
import numpy as np


__all__ = ["LANES", "STOP_CHECK", "EXP_SMALL", "normal_draws"]

# The kernels' ``noise`` is a model's kernel_code (oddehd.stochastic.noise_models):
# 0 multiplicative, 1 literal, 2 additive.
LANES = 8
#: Steps between two checks of the stop flag (a few microseconds of work).
STOP_CHECK = 1024

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


@nb.njit(inline="always")
def _mix(z: np.uint64) -> np.uint64:
    """splitmix64's output function (a bijection of 64-bit integers that scrambles)."""
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@nb.njit(inline="always")
def _splitmix(state: np.uint64) -> tuple[np.uint64, np.uint64]:
    state = state + _GOLDEN
    return state, _mix(state)


_ZIG_R = 3.6541528853610088  # the base layer's edge for 256 layers (Marsaglia & Tsang)


def _ziggurat_tables(n: int = 256, r: float = _ZIG_R
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Marsaglia & Tsang's ziggurat for the standard normal with ``n`` layers of equal
    area ``v``: layer 0 is the base strip (with the tail beyond ``r``) drawn as a
    rectangle of width ``v / f(r)``; layer ``i >= 1`` is ``[0, x_i] x [f(x_i),
    f(x_{i+1})]`` with ``x_1 = r > x_2 > ... > x_n = 0``.

    Returns ``(k, w, f_lo, f_hi)``: the accept-at-once thresholds ``x_{i+1} / x_i`` of
    a 52-bit integer, the layer widths per unit of it, and each layer's bottom and top
    density (for the wedge test).
    """
    from math import erfc, pi, sqrt

    def f(x: Any) -> Any:
        return np.exp(-0.5 * x * x)

    v = r * f(r) + sqrt(pi / 2) * erfc(r / sqrt(2))
    edges = [v / f(r), r]
    for _ in range(2, n):
        edges.append(np.sqrt(-2.0 * np.log(f(edges[-1]) + v / edges[-1])))
    x = np.array(edges + [0.0])
    scale = 2.0**52
    k = np.floor(x[1:] / x[:-1] * scale).astype(np.uint64)
    return k, x[:-1] / scale, f(x[:-1]), f(x[1:])


_ZIG_K, _ZIG_W, _ZIG_FLO, _ZIG_FHI = _ziggurat_tables()


@nb.njit(inline="always")
def _uniform(state: np.uint64) -> tuple[np.uint64, float]:
    """A uniform double in [0, 1) (53 bits)."""
    state, a = _splitmix(state)
    return state, (a >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@nb.njit(inline="always")
def _normal(state: np.uint64) -> tuple[np.uint64, float]:
    """A standard normal by the ziggurat (one 64-bit draw: 8 bits pick the layer, one the
    sign, 52 the abscissa); 98.5 % of draws return at the first comparison."""
    while True:
        state, a = _splitmix(state)
        i = a & np.uint64(0xFF)
        negative = (a >> np.uint64(8)) & np.uint64(1)
        m = a >> np.uint64(12)
        x = m * _ZIG_W[i]
        if m < _ZIG_K[i]:
            return state, -x if negative else x
        if i == 0:  # the tail beyond r (Marsaglia 1964)
            while True:
                state, u1 = _uniform(state)
                state, u2 = _uniform(state)
                t = -np.log1p(-u1) / _ZIG_R
                if -2.0 * np.log1p(-u2) > t * t:
                    return state, -(_ZIG_R + t) if negative else _ZIG_R + t
        state, u = _uniform(state)
        if _ZIG_FLO[i] + u * (_ZIG_FHI[i] - _ZIG_FLO[i]) < np.exp(-0.5 * x * x):
            return state, -x if negative else x


@nb.njit(inline="always")
def _normal_pair(state: np.uint64) -> tuple[np.uint64, float, float]:
    """Two independent standard normals."""
    state, z1 = _normal(state)
    state, z2 = _normal(state)
    return state, z1, z2


@nb.njit(inline="always")
def _drift(q1: float, q2: float, ke: float, ko: float, kn: float,
           kno: float) -> tuple[float, float]:
    r2 = q1 * q1 + q2 * q2
    a, w = ke + kn * r2, ko + kno * r2
    return -a * q1 - w * q2, -a * q2 + w * q1


@nb.njit(inline="always")
def _literal_noise(q1: float, q2: float, s_r: float, s_t: float, z1: float,
                   z2: float) -> tuple[float, float]:
    """G(q) z with G = s_r r e_r e_r + s_t r e_theta e_theta (s = sqrt(2 D))."""
    r = np.sqrt(q1 * q1 + q2 * q2)
    inv = 1.0 / r if r > 0.0 else 0.0  # G(0) = 0
    zr, zt = (q1 * z1 + q2 * z2) * inv, (q1 * z2 - q2 * z1) * inv
    return s_r * zr * q1 - s_t * zt * q2, s_r * zr * q2 + s_t * zt * q1


@nb.njit(inline="always")
def _step_cartesian(noise: int, q1: float, q2: float, ke: float, ko: float, kn: float,
                    kno: float, s_r: float, s_t: float, w1: float, w2: float,
                    dt: float) -> tuple[float, float]:
    """One stochastic Heun step in Cartesian coordinates (Stratonovich)."""
    f1, f2 = _drift(q1, q2, ke, ko, kn, kno)
    if noise == 1:
        g1, g2 = _literal_noise(q1, q2, s_r, s_t, w1, w2)
    else:
        g1, g2 = s_r * w1, s_r * w2
    p1, p2 = q1 + f1 * dt + g1, q2 + f2 * dt + g2
    h1, h2 = _drift(p1, p2, ke, ko, kn, kno)
    if noise == 1:
        e1, e2 = _literal_noise(p1, p2, s_r, s_t, w1, w2)
    else:
        e1, e2 = g1, g2
    return q1 + 0.5 * (f1 + h1) * dt + 0.5 * (g1 + e1), q2 + 0.5 * (f2 + h2) * dt + 0.5 * (g2 + e2)


#: Largest |argument| of the lanes' polynomial exponential (:func:`_exp_small`).
EXP_SMALL = 0.5
#: 1 / k for k = 1 .. 15: the Horner form of exp's Taylor polynomial to x^15.
_INV_K = 1.0 / np.arange(1, 16)


@nb.njit(inline="always")
def _exp_small(x: float) -> float:
    """exp(x) for |x| <= EXP_SMALL: its Taylor polynomial to x^15 in Horner form,
    1 + x (1 + x/2 (1 + x/3 (...))), truncated 5e-19 relative at x = 0.5 and within
    a few ulp of np.exp (tested); unlike np.exp it vectorises over the lanes."""
    p = 1.0
    for k in range(14, -1, -1):
        p = 1.0 + x * p * _INV_K[k]
    return p


@nb.njit(inline="always")
def _step_polar(u: float, th: float, r: float, ke: float, ko: float, kn: float, kno: float,
                s_r: float, s_t: float, w1: float, w2: float, dt: float,
                exact: bool = True) -> tuple[float, float, float, bool]:
    """One stochastic Heun step of the multiplicative model in (u = ln r, theta), where
    its noise is additive; returns (u, theta, r) and whether the step is exact.

    ``exact=False`` (the lanes): the radii as ``r exp(du)`` with the polynomial
    exponential, and False where a ``|du|`` exceeds its range (the caller then
    repeats the step exactly)."""
    r2 = r * r
    fu, ft = -(ke + kn * r2), ko + kno * r2
    up = u + fu * dt + s_r * w1
    dp = up - u
    rp = np.exp(up) if exact else r * _exp_small(dp)
    r2p = rp * rp
    un = u + 0.5 * (fu - (ke + kn * r2p)) * dt + s_r * w1
    thn = th + 0.5 * (ft + ko + kno * r2p) * dt + s_t * w2
    dn = un - u
    if exact:
        return un, thn, np.exp(un), True
    return un, thn, r * _exp_small(dn), max(abs(dp), abs(dn)) <= EXP_SMALL


@nb.njit(inline="always")
def _seed_state(seed: int, i: int) -> np.uint64:
    """Start of trajectory ``i``'s splitmix64 stream: the seed and then the index
    scrambled (:func:`_mix`), so that streams of neighbouring seeds or indices start
    at unrelated points of the generator's cycle.  (A start linear in the seed,
    ``seed * golden + ...``, made the stream of ``seed + k`` that of ``seed`` shifted
    by ``k`` draws: seeds 0 and 2 gave the same trajectory one step apart.)"""
    return _mix(_mix(np.uint64(seed) + _GOLDEN) + np.uint64(i + 1) * np.uint64(0xD1B54A32D192ED03))


@nb.njit(cache=True)
def normal_draws(seed: int, index: int, n: int) -> np.ndarray:
    """``n`` standard normals from trajectory ``index``'s stream of ``seed`` (the
    generator the simulations use; for its tests)."""
    state = _seed_state(seed, index)
    out = np.empty(n)
    for j in range(n):
        state, out[j] = _normal(state)
    return out


@nb.njit(cache=True, fastmath=True, nogil=True)
def _run_chunk(chunk: int, noise: int, ke: float, ko: float, kn: float, kno: float,
               d_r: float, d_t: float, q0: float, n_traj: int, n_burn: int, n_steps: int,
               dt: float, seed: int, sample_every: int, r_max: float, q_max: float,
               inc: np.ndarray, mom: np.ndarray, n_samples: np.ndarray, hist_r: np.ndarray,
               hist_q: np.ndarray, cur1: np.ndarray, cur2: np.ndarray,
               stop: np.ndarray) -> None:
    """Chunk ``chunk``'s trajectories, accumulated into row ``chunk`` of the outputs;
    returns early once ``stop[0]`` is set (checked every ``STOP_CHECK`` steps)."""
    n_chunks, n_r, n_q = inc.shape[0], hist_r.shape[1], hist_q.shape[1]
    s_r, s_t = np.sqrt(2.0 * d_r), np.sqrt(2.0 * d_t)
    sq = np.sqrt(dt)
    dr_bin, dq_bin = r_max / n_r, 2.0 * q_max / n_q
    # LANES trajectories of the chunk advance in lockstep, one phase at a time
    # (normals; the step; the increments; the samples): the step and the
    # increments have no branches, so they run as vector instructions.
    for first in range(chunk, n_traj, n_chunks * LANES):
        n_l = min(LANES, (n_traj - 1 - first) // n_chunks + 1)
        st = np.empty(n_l, dtype=np.uint64)
        # state: multiplicative (u = ln r, theta, r); the others (q1, q2, -)
        x1, x2, x3 = np.empty(n_l), np.empty(n_l), np.zeros(n_l)
        y1, y2, y3 = np.empty(n_l), np.empty(n_l), np.empty(n_l)  # the state before
        w1, w2 = np.empty(n_l), np.empty(n_l)
        ok = np.empty(n_l, dtype=np.bool_)
        area, work = np.zeros(n_l), np.zeros(n_l)
        for lane in range(n_l):
            st[lane] = _seed_state(seed, first + lane * n_chunks)
            if noise == 0:
                x1[lane], x2[lane], x3[lane] = np.log(q0), 0.0, q0
            else:
                x1[lane], x2[lane] = q0, 0.0
        for k in range(n_burn + n_steps):
            if k % STOP_CHECK == 0 and stop[0]:
                return
            for lane in range(n_l):
                state, z1, z2 = _normal_pair(st[lane])
                st[lane] = state
                w1[lane], w2[lane] = z1 * sq, z2 * sq
            for lane in range(n_l):  # not y1[:] = x1: its shape check adds 2 s of compiling
                y1[lane], y2[lane], y3[lane] = x1[lane], x2[lane], x3[lane]
            if noise == 0:
                for lane in range(n_l):
                    x1[lane], x2[lane], x3[lane], ok[lane] = _step_polar(
                        y1[lane], y2[lane], y3[lane], ke, ko, kn, kno, s_r, s_t, w1[lane],
                        w2[lane], dt, False)
                for lane in range(n_l):  # the rare large steps, with np.exp
                    if not ok[lane]:
                        x1[lane], x2[lane], x3[lane], _ = _step_polar(
                            y1[lane], y2[lane], y3[lane], ke, ko, kn, kno, s_r, s_t, w1[lane],
                            w2[lane], dt)
            else:
                for lane in range(n_l):
                    x1[lane], x2[lane] = _step_cartesian(
                        noise, y1[lane], y2[lane], ke, ko, kn, kno, s_r, s_t, w1[lane],
                        w2[lane], dt)
            if k < n_burn:
                continue
            # Stratonovich increments (midpoint rule) of the area and the work.
            if noise == 0:
                for lane in range(n_l):
                    ra, rb, dth = y3[lane], x3[lane], x2[lane] - y2[lane]
                    rm = 0.5 * (ra + rb)
                    area[lane] += 0.25 * (ra * ra + rb * rb) * dth
                    work[lane] += (-(ke + kn * rm * rm) * rm * (rb - ra)
                                   + (ko + kno * rm * rm) * rm * rm * dth)
            else:
                for lane in range(n_l):
                    q1, q2, n1, n2 = y1[lane], y2[lane], x1[lane], x2[lane]
                    fm1, fm2 = _drift(0.5 * (q1 + n1), 0.5 * (q2 + n2), ke, ko, kn, kno)
                    area[lane] += 0.5 * (q1 * n2 - q2 * n1)
                    work[lane] += fm1 * (n1 - q1) + fm2 * (n2 - q2)
            if (k - n_burn) % sample_every:
                continue
            for lane in range(n_l):
                if noise == 0:
                    ra, th, rb, thn = y3[lane], y2[lane], x3[lane], x2[lane]
                    q1, q2 = ra * np.cos(th), ra * np.sin(th)
                    n1, n2 = rb * np.cos(thn), rb * np.sin(thn)
                else:
                    q1, q2, n1, n2 = y1[lane], y2[lane], x1[lane], x2[lane]
                r2 = q1 * q1 + q2 * q2
                ftheta = ko + kno * r2
                n_samples[chunk] += 1.0
                mom[chunk, 0] += r2
                mom[chunk, 1] += r2 * r2
                mom[chunk, 2] += 0.5 * (ko * r2 + kno * r2 * r2)
                mom[chunk, 3] += ftheta * ftheta
                mom[chunk, 4] += r2 * ftheta * ftheta
                rb_ = int(np.sqrt(r2) / dr_bin)
                if rb_ < n_r:
                    hist_r[chunk, rb_] += 1.0
                a = int((q1 + q_max) / dq_bin)
                b = int((q2 + q_max) / dq_bin)
                if 0 <= a < n_q and 0 <= b < n_q:
                    hist_q[chunk, a, b] += 1.0
                # Current: increments binned at the step midpoint.
                a = int((0.5 * (q1 + n1) + q_max) / dq_bin)
                b = int((0.5 * (q2 + n2) + q_max) / dq_bin)
                if 0 <= a < n_q and 0 <= b < n_q:
                    cur1[chunk, a, b] += n1 - q1
                    cur2[chunk, a, b] += n2 - q2
        for lane in range(n_l):
            inc[chunk, 0] += area[lane]
            inc[chunk, 1] += work[lane]


@nb.njit(cache=True, fastmath=True, nogil=True)
def _trajectory(i: int, noise: int, ke: float, ko: float, kn: float, kno: float, d_r: float,
                d_t: float, q0: float, n_burn: int, dt: float, seed: int, sample_every: int,
                out: np.ndarray, stop: np.ndarray) -> None:
    """Trajectory ``i``, sampled into ``out[i]`` (early return once ``stop[0]`` is set)."""
    n_samples = out.shape[1]
    s_r, s_t = np.sqrt(2.0 * d_r), np.sqrt(2.0 * d_t)
    sq = np.sqrt(dt)
    state = _seed_state(seed, i)
    u, th, r = np.log(q0), 0.0, q0
    q1, q2 = q0, 0.0
    for k in range(n_burn + n_samples * sample_every):
        if k % STOP_CHECK == 0 and stop[0]:
            return
        j = k - n_burn
        if j >= 0 and j % sample_every == 0:
            if noise == 0:
                q1, q2 = r * np.cos(th), r * np.sin(th)
            out[i, j // sample_every, 0] = q1
            out[i, j // sample_every, 1] = q2
        state, z1, z2 = _normal_pair(state)
        w1, w2 = z1 * sq, z2 * sq
        if noise == 0:
            u, th, r, _ = _step_polar(u, th, r, ke, ko, kn, kno, s_r, s_t, w1, w2, dt)
        else:
            q1, q2 = _step_cartesian(noise, q1, q2, ke, ko, kn, kno, s_r, s_t, w1, w2, dt)
