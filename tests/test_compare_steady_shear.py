"""`compare`'s summary reports removal by time when u* is steady (a u* at which a fraction is reached is then
meaningless: every fraction is reached at the same u*), and by u* on a ramp."""
from __future__ import annotations

import numpy as np

from resusfoam.foam.case_vs_0d import Comparison, summary


def _comparison(u_tau: np.ndarray) -> Comparison:
    t = np.linspace(0.0, 4.0, 41)
    rate = 1.0                                    # 1/s: an exponential decay, exp(-t)
    f = np.exp(-rate * t)
    zeros = np.zeros_like(t)
    return Comparison(time=t, u_tau=u_tau, fraction_cfd=f, fraction_kmc=f, fraction_rnr=f, sigma=zeros + 0.01,
                      z=zeros, n_cfd=1000, n_kmc=1000, model="rolling", material=None)


def test_steady_shear_reports_time_at_removal() -> None:
    cmp = _comparison(np.full(41, 0.5))
    assert cmp.steady_shear
    text = summary(cmp)
    assert "u* steady at 0.5 m/s" in text and "u* at 50 % removal" not in text
    line = next(l for l in text.splitlines() if l.startswith("time at 50 % removal"))
    # exp(-t) = 0.5 at t = ln 2 (linear interpolation between rows 0.1 s apart: within 3e-3 s)
    assert abs(float(line.split("CFD ")[1].split(",")[0]) - np.log(2.0)) < 3e-3


def test_ramp_reports_u_at_removal() -> None:
    u = np.linspace(0.1, 1.1, 41)
    cmp = _comparison(u)
    assert not cmp.steady_shear
    text = summary(cmp)
    line = next(l for l in text.splitlines() if l.startswith("u* at 50 % removal"))
    expected = 0.1 + np.log(2.0) / 4.0            # u*(t = ln 2) on the linear ramp
    assert abs(float(line.split("CFD ")[1].split(",")[0]) - expected) < 1e-3
