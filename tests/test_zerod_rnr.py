"""Rock'n'Roll (quasi-static) against values derived by hand."""
from __future__ import annotations

import math

import numpy as np
import pytest

from resusfoam.errors import InputError
from resusfoam.materials import Material, get_material
from resusfoam.zerod.drive import Drive
from resusfoam.zerod.kmc import KmcParams, run_kmc
from resusfoam.zerod.rnr import RnrParams, biasi_parameters, rnr_rate, run_rnr

NU, RHO, G = 1.5e-5, 1.2, 9.81
SS70 = get_material("ss70-table1")


def _weight(m: Material) -> float:
    return 4.0 / 3.0 * math.pi * m.radius**3 * m.density * G


def _drag_coefficient(m: Material) -> float:
    """Fd / u*² for O'Neill drag [N s²/m²]."""
    return 1.7009 * 6 * math.pi * RHO * NU * m.radius * m.radius / NU


def test_rate_at_the_mean_is_twice_the_burst_frequency() -> None:
    # x = 0: exp(0) / (1/2 (1 + erf 0)) = 2
    assert rnr_rate(3.0, 3.0, 0.2, 7.0) == pytest.approx(14.0, rel=1e-14)
    # x = +1: exp(-1/2) / Phi(1), Phi(1) = 0.8413447460685429
    assert rnr_rate(1.2, 1.0, 0.2, 1.0) == pytest.approx(math.exp(-0.5) / 0.8413447460685429, rel=1e-12)
    # x = -2: exp(-2) / Phi(-2), Phi(-2) = 0.022750131948179195
    assert rnr_rate(0.6, 1.0, 0.2, 1.0) == pytest.approx(math.exp(-2) / 0.022750131948179195, rel=1e-12)
    # far below / above: finite, no overflow; zero drive gives zero
    assert 0 < rnr_rate(1e-12, 1.0, 0.2, 1.0) < 1e3
    assert rnr_rate(100.0, 1.0, 0.2, 1.0) == 0.0 or rnr_rate(100.0, 1.0, 0.2, 1.0) < 1e-300
    assert rnr_rate(1.0, 0.0, 0.2, 1.0) == 0.0


def test_constant_u_at_balance_decays_at_twice_burst_frequency() -> None:
    """Monodisperse, no lift, u* chosen so that (r/a)·Fd = Fa + Fg: f_R(t) = exp(-2·0.00658·u*²/nu·t)."""
    lever = 100.0
    fr = SS70.mean_adhesion_force + _weight(SS70)
    u = math.sqrt(fr / (lever * _drag_coefficient(SS70)))  # ≈ 0.238 m/s
    n = 0.00658 * u * u / NU
    drive = Drive.constant(u, 3.0 / (2 * n))
    res = run_rnr(drive, SS70, RnrParams(adhesion_spread=0.0, lift="none", lever_ratio=lever), output_points=50)
    np.testing.assert_allclose(res.fraction_remaining, np.exp(-2 * n * res.time), rtol=1e-9, atol=1e-12)


def test_constant_u_lognormal_population_by_hand() -> None:
    """Two-point check of the adhesion quadrature: f(t) = E[exp(-p(Fa) t)] with Fa log-normal (by scipy quad)."""
    from scipy import integrate, special

    sigma, lever, u, t_end = 0.8, 100.0, 0.2, 0.5
    mean_fa = SS70.mean_adhesion_force
    mu = math.log(mean_fa) - sigma**2 / 2
    f_mean = lever * _drag_coefficient(SS70) * u * u
    s = 0.2 * f_mean
    n = 0.00658 * u * u / NU

    def p(z: float) -> float:
        x = (math.exp(mu + sigma * z) + _weight(SS70) - f_mean) / s
        return n * math.exp(-x * x / 2) / (0.5 * (1 + special.erf(x / math.sqrt(2))))

    expected, _ = integrate.quad(lambda z: math.exp(-p(z) * t_end) * math.exp(-z * z / 2) / math.sqrt(2 * math.pi),
                                 -10, 10, limit=400, epsrel=1e-10)
    res = run_rnr(Drive.constant(u, t_end), SS70, RnrParams(adhesion_spread=sigma, lift="none", lever_ratio=lever),
                  output_points=3)
    assert res.fraction_remaining[-1] == pytest.approx(expected, abs=2e-5)
    assert 0.05 < expected < 0.95


def test_nothing_leaves_at_zero_friction_velocity() -> None:
    res = run_rnr(Drive.constant(0.0, 100.0), SS70)
    assert np.all(res.fraction_remaining == 1.0)


def test_lever_ratio_contact_uses_kmc_geometry() -> None:
    assert RnrParams(lever_ratio=None).lever(SS70) == pytest.approx(1.4 * 35e-6 / 0.435e-6)


def test_biasi_parameters_by_hand() -> None:
    median, spread = biasi_parameters(10e-6)
    assert median == pytest.approx(0.016 - 0.0023 * 10**0.545, rel=1e-12)  # 0.007933
    assert spread == pytest.approx(1.8 + 0.136 * 10**1.4, rel=1e-12)  # 5.216
    assert median == pytest.approx(0.007933, abs=1e-6) and spread == pytest.approx(5.2162, abs=1e-4)
    with pytest.raises(InputError, match="Biasi"):
        biasi_parameters(36e-6)


def test_biasi_adhesion_runs_for_small_particles() -> None:
    small = get_material("glass32-table1").with_overrides(radius=10e-6, contact_radius=0.3e-6)
    res = run_rnr(Drive.ramp(0.1, 3.0), small, RnrParams(adhesion="biasi"))
    assert res.fraction_remaining[0] == 1.0 and res.fraction_remaining[-1] < 0.5
    assert np.all(np.diff(res.fraction_remaining) <= 1e-15)


def test_rnr_and_kmc_release_in_the_same_range_on_a_ramp() -> None:
    """Not the same model, but with the same adhesion both release the bulk between 0.02 and 1 m/s for glass72."""
    drive = Drive.ramp(0.05, 1.5)
    m = get_material("glass72-table1")
    r = run_rnr(drive, m)
    k = run_kmc(drive, m, KmcParams(), particles=5000, seed=0, output_times=r.time)
    for f in (r.fraction_remaining, k.fraction_remaining):
        u50 = r.u_tau[np.argmax(f <= 0.5)]
        assert 0.02 < u50 < 1.0


def test_bad_params() -> None:
    with pytest.raises(InputError, match="^aero_cv: "):
        RnrParams(aero_cv=0.0)
    with pytest.raises(InputError, match="^lever_ratio: "):
        RnrParams(lever_ratio=-1.0)
    with pytest.raises(InputError, match="^adhesion: "):
        RnrParams(adhesion="gamma")


def test_no_flow_gravity_alone_releases_the_particles_whose_adhesion_the_weight_beats() -> None:
    """u* = 0: on a floor nothing leaves; on a vertical wall the tangential weight's moment (r/a)·m·g beats the
    adhesion of the particles with Fa < (r/a)·m·g, which leave at once (short-term resuspension) and no other
    does (no flow, no burst frequency); on a ceiling those with Fa < m·g fall."""
    from scipy.special import ndtr
    from resusfoam.physics import Fluid

    m = SS70
    mg = _weight(m)
    sigma = 1.0
    lever = m.mean_adhesion_force / mg          # (r/a)·m·g = the mean adhesion: half the moment of the mean
    mu = math.log(m.mean_adhesion_force) - 0.5 * sigma**2
    params = RnrParams(adhesion_spread=sigma, lift="none", lever_ratio=lever)
    drive = Drive.constant(0.0, 1.0)
    floor = run_rnr(drive, m, params, output_points=5)
    np.testing.assert_array_equal(floor.fraction_remaining, 1.0)
    wall = run_rnr(drive, m, params, fluid=Fluid(gravity=0.0, gravity_along=G), output_points=5)
    expected = 1.0 - ndtr((math.log(m.mean_adhesion_force) - mu) / sigma)   # P(Fa > mean) = 1 - Phi(sigma/2)
    np.testing.assert_allclose(wall.fraction_remaining[1:], expected, atol=2e-3)   # quadrature on 1601 nodes
    assert 0.25 < expected < 0.35
    np.testing.assert_allclose(wall.fraction_remaining[1:], wall.fraction_remaining[-1])  # at once, then nothing
    ceiling = run_rnr(drive, m, params, fluid=Fluid(gravity=-G), output_points=5)
    np.testing.assert_allclose(ceiling.fraction_remaining[1:], 1.0 - ndtr((math.log(mg) - mu) / sigma), atol=2e-3)
