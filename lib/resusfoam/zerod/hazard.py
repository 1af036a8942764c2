"""Cumulative hazard of tabulated rates and its exact inversion, shared by the exact KMC sampler and Rock'n'Roll.

On each interval [t_i, t_i + Δt] the rate is taken log-linear, r(t_i + s) = r0·e^{λs} with λ = ln(r1/r0)/Δt.
Its hazard is then, exactly,

    ΔH = ∫_0^Δt r ds = r0·(e^{λΔt} − 1)/λ = Δt·r_max·(1 − e^{−|x|})/|x|,   x = λΔt = ln r1 − ln r0,

written in the second form, which neither overflows nor cancels (``-expm1(-|x|)/|x|`` → 1 as x → 0). The time
at which a fraction φ of ΔH is reached inverts in closed form,

    s/Δt = ln(1 + φ·(e^{x} − 1))/x = log1p(φ·expm1(x))/x   (→ φ as x → 0).

A rate that is exactly zero at one end (u* = 0 there) is taken linear instead (the trapezoid), and inverted as
such: s/Δt = √φ (zero at the start) or 1 − √(1 − φ) (zero at the end).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["cumulative_hazard", "cumulative_hazard_log", "segment_fraction", "segment_hazard"]

#: cells per block of the row-blocked table computations (a few hundred kB per temporary)
CHUNK_CELLS: int = 1 << 16
#: |x| below which the log-linear segment is treated as constant (relative error ~|x|/2 of 1e-12, i.e. none)
_FLAT = 1e-12
#: x above which log1p(φ·expm1(x)) is rewritten as x + ln(φ + (1 − φ)e^{−x}) to avoid overflow
_STEEP = 50.0


def segment_hazard(
    lnr0: NDArray[np.float64], lnr1: NDArray[np.float64], dt: NDArray[np.float64] | float
) -> NDArray[np.float64]:
    """ΔH [-] of log-linear segments from ln r0 to ln r1 [ln(1/s)] over ``dt`` [s] (broadcast; -inf = zero rate)."""
    lnr0 = np.asarray(lnr0, dtype=np.float64)
    lnr1 = np.asarray(lnr1, dtype=np.float64)
    shape = np.broadcast_shapes(lnr0.shape, lnr1.shape, np.shape(dt))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        top = np.maximum(lnr0, lnr1, out=np.empty(shape))
        a = np.subtract(lnr1, lnr0, out=np.empty(shape))
        np.abs(a, out=a)
        f = np.negative(a, out=np.empty(shape))
        np.expm1(f, out=f)
        np.negative(f, out=f)
        f /= a  # (1 - e^{-a})/a: nan at a = 0 and where both ends are zero, 0 at a = inf
        f[a < _FLAT] = 1.0
        zero_end = np.minimum(lnr0, lnr1) == -np.inf
        f[zero_end] = 0.5  # trapezoid: one end (or both) exactly zero
        del a, zero_end
        np.exp(top, out=top)
        top *= f
        top *= dt
    return top


def segment_fraction(
    phi: NDArray[np.float64], lnr0: NDArray[np.float64], lnr1: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Fraction s/Δt in [0, 1] of a segment at which a fraction ``phi`` of its hazard is reached (see module doc).

    Exact inverse of :func:`segment_hazard`: the hazard of [0, s] is ``phi`` times that of the whole segment.
    """
    b = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (phi, lnr0, lnr1)))
    shape = b[0].shape
    phi, lnr0, lnr1 = (np.ravel(v) for v in b)
    phi = np.clip(phi, 0.0, 1.0)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        x = lnr1 - lnr0
        g = np.minimum(x, _STEEP)
        np.expm1(g, out=g)
        g *= phi
        np.log1p(g, out=g)
        g /= x
        odd = ~(np.abs(x) <= _STEEP)  # steep, or a zero rate at an end (x = ±inf or nan)
        odd |= np.abs(x) < _FLAT
        if odd.any():
            k = np.flatnonzero(odd)
            g[k] = _odd_fraction(phi[k], lnr0[k], lnr1[k])
        np.clip(g, 0.0, 1.0, out=g)
    return g.reshape(shape)


def _odd_fraction(
    phi: NDArray[np.float64], lnr0: NDArray[np.float64], lnr1: NDArray[np.float64]
) -> NDArray[np.float64]:
    """:func:`segment_fraction` where |x| > 50, |x| < 1e-12 or an end rate is zero (rare: done on a subset)."""
    x = lnr1 - lnr0
    g = np.array(phi)  # flat segment, and both ends zero
    up = x > _STEEP
    g[up] = 1.0 + np.log(phi[up] + (1.0 - phi[up]) * np.exp(-x[up])) / x[up]
    down = x < -_STEEP
    g[down] = np.log1p(phi[down] * np.expm1(x[down])) / x[down]
    start0 = (lnr0 == -np.inf) & (lnr1 > -np.inf)
    g[start0] = np.sqrt(phi[start0])  # linear rate from zero
    end0 = (lnr1 == -np.inf) & (lnr0 > -np.inf)
    g[end0] = 1.0 - np.sqrt(1.0 - phi[end0])  # linear rate to zero
    return np.nan_to_num(g, nan=1.0, posinf=1.0, neginf=0.0)


def cumulative_hazard_log(lnrate: NDArray[np.float64], time: NDArray[np.float64]) -> NDArray[np.float64]:
    """H[..., i] = ∫_{t_0}^{t_i} r dt [-] for ln rates [ln(1/s)] tabulated at increasing times [s] (last axis).

    Each interval is integrated exactly for a log-linear rate (:func:`segment_hazard`).
    """
    lnrate = np.asarray(lnrate, dtype=np.float64)
    dt = np.diff(np.asarray(time, dtype=np.float64))
    h = np.empty(lnrate.shape)
    rows = lnrate.reshape(-1, lnrate.shape[-1]) if lnrate.ndim > 1 else lnrate[None, :]
    out = h.reshape(rows.shape)
    out[:, 0] = 0.0
    # blocks of rows small enough for the cache: large fresh temporaries cost more in page faults than in flops
    block = max(1, CHUNK_CELLS // max(rows.shape[1], 1))
    for r in range(0, rows.shape[0], block):
        part = rows[r:r + block]
        inc = segment_hazard(part[:, :-1], part[:, 1:], dt)
        np.cumsum(inc, axis=-1, out=out[r:r + block, 1:])
    return h


def cumulative_hazard(rate: NDArray[np.float64], time: NDArray[np.float64]) -> NDArray[np.float64]:
    """H[..., i] = ∫_{t_0}^{t_i} r dt [-] for rates [1/s] (>= 0) tabulated at increasing times [s] (last axis).

    On each interval the rate is taken log-linear (exponential in t), which integrates exactly to
    Δt·(r1 − r0)/ln(r1/r0) (computed without cancellation, :func:`segment_hazard`); where an end is zero the
    trapezoid rule is used.
    """
    with np.errstate(divide="ignore"):
        lnrate = np.log(np.asarray(rate, dtype=np.float64))
    return cumulative_hazard_log(lnrate, time)
