"""Log-linear hazard segments: integral and closed-form inversion against quadrature and root finding."""
from __future__ import annotations

import math
from decimal import Decimal, localcontext

import numpy as np
import pytest
from scipy import integrate, optimize

from resusfoam.zerod.hazard import cumulative_hazard, segment_fraction, segment_hazard

SLOPES = [0.0, 1e-14, 1e-9, 1e-4, 0.1, -0.1, 3.0, -3.0, 49.0, 51.0, 200.0, -60.0, -200.0]


@pytest.mark.parametrize("x", SLOPES)
def test_segment_hazard_is_the_integral_of_the_log_linear_rate(x: float) -> None:
    lnr0, dt = -2.0, 0.7
    got = float(segment_hazard(np.array(lnr0), np.array(lnr0 + x), dt))
    ref = integrate.quad(lambda s: math.exp(lnr0 + x * s / dt), 0.0, dt, epsabs=0.0, epsrel=1e-13, limit=200)[0]
    assert got == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize("x", SLOPES)
def test_segment_fraction_inverts_the_segment_hazard(x: float) -> None:
    """s/Δt with ∫_0^s r = φ·∫_0^Δt r, for r log-linear (λ -> 0 limit included).

    Reference: ln(1 + φ(e^x - 1))/x in 120-digit decimal arithmetic and, for moderate slopes, the root of the
    quadrature of the rate.
    """
    phi = np.array([0.0, 1e-9, 0.01, 0.3, 0.5, 0.9, 1.0 - 1e-9, 1.0])
    lnr0 = np.full(phi.size, -2.0)
    g = segment_fraction(phi, lnr0, lnr0 + x)
    with localcontext() as ctx:
        ctx.prec = 120
        for p, got in zip(phi, g):
            dp, dx = Decimal(float(p)), Decimal(x)
            ref = dp if x == 0.0 else (1 + dp * (dx.exp() - 1)).ln() / dx
            assert got == pytest.approx(float(ref), rel=1e-12, abs=1e-15), (x, p)

    def hazard(s: float) -> float:
        return integrate.quad(lambda v: math.exp(-2.0 + x * v), 0.0, s, epsabs=0.0, epsrel=1e-13, limit=200)[0]

    if abs(x) <= 3.0:
        total = hazard(1.0)
        for p, got in zip(phi[2:6], g[2:6]):
            ref_q = optimize.brentq(lambda s: hazard(s) - p * total, 0.0, 1.0, xtol=1e-14)
            assert got == pytest.approx(ref_q, abs=1e-11), (x, p)


def test_zero_rate_ends_are_linear_and_the_trapezoid() -> None:
    """A rate exactly zero at one end is taken linear: hazard = trapezoid, inverse = its quadratic root."""
    ninf = -np.inf
    h = segment_hazard(np.array([ninf, 0.0, ninf]), np.array([0.0, ninf, ninf]), 2.0)
    np.testing.assert_allclose(h, [1.0, 1.0, 0.0])
    g = segment_fraction(np.array([0.25, 0.25, 0.3]), np.array([ninf, 0.0, ninf]), np.array([0.0, ninf, ninf]))
    np.testing.assert_allclose(g, [0.5, 1.0 - math.sqrt(0.75), 0.3])


def test_cumulative_hazard_of_an_exponential_rate_is_exact_on_a_coarse_grid() -> None:
    t = np.array([0.0, 0.5, 2.0, 2.1, 5.0])
    rate = 3.0 * np.exp(0.8 * t)
    np.testing.assert_allclose(cumulative_hazard(rate, t), 3.0 / 0.8 * np.expm1(0.8 * t), rtol=1e-13)
    flat = cumulative_hazard(np.full((2, t.size), 2.0), t)
    np.testing.assert_allclose(flat, np.broadcast_to(2.0 * t, (2, t.size)), rtol=1e-15)
