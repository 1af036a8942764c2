"""Reading numbers off resuspension curves (fraction remaining vs friction velocity)."""
from __future__ import annotations

import numpy as np


def u_at_fraction(u: np.ndarray, f: np.ndarray, level: float) -> float:
    """First friction velocity [m/s] at which the fraction remaining ``f`` falls to ``level`` [-].

    Linear interpolation between the two rows that bracket the first crossing; ``u[0]`` if the first row is
    already at or below ``level``; nan if it is never reached.
    """
    u = np.asarray(u, dtype=float)
    f = np.asarray(f, dtype=float)
    below = np.nonzero(f <= level)[0]
    if below.size == 0:
        return float("nan")
    i = int(below[0])
    if i == 0:
        return float(u[0])
    f0, f1, u0, u1 = f[i - 1], f[i], u[i - 1], u[i]
    return float(u0 + (level - f0) * (u1 - u0) / (f1 - f0)) if f1 != f0 else float(u1)


def dean_bulk_velocity(u_tau: float, height: float, kinematic_viscosity: float) -> float:
    """Bulk velocity Ub [m/s] of a plane channel of full height ``height`` [m] whose friction velocity is ``u_tau``
    [m/s] by Dean's (1978) correlation Cf = 0.073 Re_m^-1/4, Re_m = Ub·H/nu, u* = Ub·sqrt(Cf/2):
    Ub = (u*/sqrt(0.0365)·(H/nu)^(1/8))^(8/7)."""
    return float((u_tau / 0.0365 ** 0.5 * (height / kinematic_viscosity) ** 0.125) ** (8.0 / 7.0))
