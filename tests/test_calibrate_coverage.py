"""Coverage of the profile-likelihood intervals on synthetic data made with the project's own Monte Carlo.

Known parameters (alumina 20 um in the Reeks & Hall fluid, f_r = 40, sigma = 1.2, k = 95 Hz, cv = 0.2); each
curve has 8 points, each point an independent exposure of 1 s of N = 10^4 particles simulated with run_kmc
(exact sampler), so the binomial likelihood is the exact one. k and cv are fixed at their true values: with a
single exposure time k is not identifiable against f_r (only f_r*ln(e*k*t) is), so the identifiable pair
(f_r, sigma) is fitted, with the deterministic quadrature. The true values must fall inside the 95 % intervals
in >= 90 % of 40 seeds (seeds 0-19 alone give 17/20 and 18/20; 0-59 give 56/60 and 57/60).
"""
from __future__ import annotations

import numpy as np

from resusfoam.calibrate import Dataset, Protocol, calibrate
from resusfoam.materials import Material, contact_radius_from_work, jkr_force_from_work
from resusfoam.physics import Fluid
from resusfoam.zerod.drive import Drive
from resusfoam.zerod.kmc import KmcParams, run_kmc

R, W, E = 10e-6, 0.56, 1.4e11
MAT_TRUE = Material("alumina20", R, 3950.0, contact_radius_from_work(W, R, E), jkr_force_from_work(W, R), 40.0, E)
FLUID = Fluid(1.92, 1.96e-5)
TRUE = {"roughness-factor": 40.0, "adhesion-spread": 1.2}
PARAMS = KmcParams(adhesion_spread=1.2, aero_cv=0.2, frequency=95.0)
U = np.array([0.15, 0.25, 0.35, 0.5, 0.7, 1.0, 1.5, 2.5])
N = 10_000
SEEDS = 40


def synthetic(seed: int) -> Dataset:
    f = []
    for j, u in enumerate(U):
        res = run_kmc(Drive.constant(float(u), 1.0), MAT_TRUE, PARAMS, fluid=FLUID, particles=N,
                      seed=1000 * seed + j, output_times=np.array([1.0]), grid_points=2)
        f.append(res.fraction_remaining[0])
    return Dataset(f"seed{seed}", U.copy(), np.array(f))


def test_true_values_inside_95_percent_intervals() -> None:
    inside = {k: 0 for k in TRUE}
    for seed in range(SEEDS):
        cal = calibrate([synthetic(seed)], Protocol("exposure", hold=1.0), model="kmc", material=MAT_TRUE,
                        fluid=FLUID, fit=list(TRUE), fix={"frequency": 95.0, "aero-cv": 0.2},
                        particles_counted=N, starts=1, band_samples=20)
        for name, true in TRUE.items():
            lo, hi = cal.fit.profiles[name].intervals[0.95]
            inside[name] += int(lo <= true <= hi)
    for name, count in inside.items():
        assert count >= 0.9 * SEEDS, (name, count)
