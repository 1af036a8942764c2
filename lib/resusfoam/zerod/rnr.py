"""Quasi-static Rock'n'Roll resuspension model (Reeks & Hall 2001), with the Biasi et al. (2001) adhesion fit.

A particle rocks about a surface asperity; it is released when the aerodynamic moment, expressed as the
equivalent force ``f = FL/2 + (r/a)·Fd`` (``r/a``: ratio of particle radius to asperity half-spacing,
``lever_ratio``), exceeds the resisting force ``Fa + Fg``. The aerodynamic force is Gaussian about its mean
``<f>`` with rms ``cv·<f>`` (Reeks & Hall: rms/mean ≈ 0.2). In the quasi-static limit the release rate of a
particle with resisting force ``fr = Fa + Fg`` is

    p(fr) = n·exp(-(fr - <f>)²/(2·s²)) / (½·[1 + erf((fr - <f>)/(s·√2))]),      s = cv·<f>

with the burst frequency ``n = 0.00658·u*²/nu`` [Hz], and ``p = 0`` when ``<f> = 0``. A particle whose
resisting force the mean moment beats (``fr < <f>``) leaves at once (short-term resuspension, Reeks, Reed & Hall
1988): with no flow that is a tangential weight beating the adhesion on a wall that is not a floor. The fraction still
attached is ``f_R(t) = ∫ φ(Fa)·exp(-∫_0^t p dt') dFa``, computed by quadrature over ``ln Fa`` (1601 nodes on
±8 std) and a fine time grid (same log-linear hazard integration as the exact KMC sampler). Deterministic.

Adhesion ``φ``: log-normal in the normalised variable ``f' = Fa/F_JKR``:

* ``lognormal`` (default): the same distribution as the KMC, arithmetic mean ``F_JKR/f_r``, std of
  ``ln Fa`` = ``adhesion_spread``;
* ``biasi``: Biasi et al. (2001) fit, median ``f' = 0.016 - 0.0023·r^0.545`` and geometric spread
  ``σ' = 1.8 + 0.136·r^1.4`` (r: particle radius in µm; std of ln Fa = ln σ'). Fitted for small particles:
  the median is not positive above r ≈ 34 µm, which is an error.

Project choices (documented departures/conventions): the weight ``Fg`` is added to the resisting force (as in
the KMC; negligible for the 10–20 µm particles RnR was built on, 6 % of the mean adhesion for ``ss70``); drag is
O'Neill's (same as the KMC) and the lift is selectable (default Hall 1988, as Reeks & Hall); ``lever_ratio``
defaults to Reeks & Hall's r/a = 100, or ``contact`` uses the KMC's geometry 1.4·Rp/a0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .. import physics
from ..errors import InputError, require_positive
from ..materials import Material
from ..curves import ResuspensionCurve
from ..physics import AIR, Fluid
from .drive import Drive
from .hazard import cumulative_hazard
from .kmc_params import DEFAULT_ADHESION_SPREAD, DEFAULT_AERO_CV

__all__ = [
    "DEFAULT_LEVER_RATIO",
    "RnrParams",
    "RnrResult",
    "adhesion_quadrature",
    "biasi_parameters",
    "rnr_rate",
    "run_rnr",
]

#: Reeks & Hall (2001) ratio r/a of particle radius to asperity half-spacing [-]
DEFAULT_LEVER_RATIO: float = 100.0
ADHESION_MODELS: tuple[str, ...] = ("lognormal", "biasi")


@dataclass(frozen=True)
class RnrParams:
    """Rock'n'Roll options (CLI option in brackets).

    adhesion         'lognormal' (mean F_JKR/f_r, spread ``adhesion_spread``) or 'biasi' (--rnr-adhesion)
    adhesion_spread  std of ln Fa [-] for 'lognormal' (--adhesion-spread, default 1.77)
    aero_cv          rms/mean of the aerodynamic force [-] (--aero-cv, default 0.2), > 0
    lever_ratio      r/a [-] (--lever-ratio, default 100), or None for 'contact' = 1.4·Rp/a0
    lift             'none' | 'leighton-acrivos' | 'hall' (--lift, default hall)
    """

    adhesion: str = "lognormal"
    adhesion_spread: float = DEFAULT_ADHESION_SPREAD
    aero_cv: float = DEFAULT_AERO_CV
    lever_ratio: float | None = DEFAULT_LEVER_RATIO
    lift: str = "hall"

    def __post_init__(self) -> None:
        if self.adhesion not in ADHESION_MODELS:
            raise InputError("adhesion", f"must be one of {', '.join(ADHESION_MODELS)}, got {self.adhesion!r}")
        require_positive("adhesion_spread", self.adhesion_spread, allow_zero=True)
        require_positive("aero_cv", self.aero_cv)
        if self.lever_ratio is not None:
            require_positive("lever_ratio", self.lever_ratio)
        if self.lift not in physics.LIFT_MODELS:
            raise InputError("lift", f"must be one of {', '.join(physics.LIFT_MODELS)}, got {self.lift!r}")

    def lever(self, material: Material) -> float:
        """r/a [-] for ``material``."""
        if self.lever_ratio is None:
            return physics.ROLLING_LEVER * material.radius / material.contact_radius
        return float(self.lever_ratio)


def biasi_parameters(radius: float, parameter: str = "adhesion") -> tuple[float, float]:
    """Biasi et al. (2001): (median of Fa/F_JKR, geometric spread σ') for a radius [m] (fit uses r in µm).

    A radius outside the fit is an error naming ``parameter``, the input that asked for the fit (default
    :attr:`RnrParams.adhesion`)."""
    r_um = require_positive("radius", radius) * 1e6
    median = 0.016 - 0.0023 * r_um**0.545
    spread = 1.8 + 0.136 * r_um**1.4
    if median <= 0.0:
        raise InputError(
            parameter,
            f"the Biasi fit gives a non-positive median adhesion ({median:.3g} F_JKR) for radius {r_um:g} µm "
            "(valid for small particles only, r < ~34 µm)" + ("; use `adhesion` lognormal" if parameter == "adhesion"
                                                              else ""),
        )
    return median, spread


def adhesion_quadrature(material: Material, params: RnrParams, nodes: int = 1601) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(Fa [N], weights summing to 1) discretising the adhesion distribution on ±8 std of ln Fa."""
    if params.adhesion == "biasi":
        median, gspread = biasi_parameters(material.radius)
        mu, sigma = math.log(median * material.jkr_force), math.log(gspread)
    else:
        mu, sigma = physics.adhesion_lognormal_parameters(material.mean_adhesion_force, params.adhesion_spread)
    if sigma == 0.0:
        return np.array([math.exp(mu)]), np.array([1.0])
    z = np.linspace(-8.0, 8.0, nodes)
    w = np.exp(-0.5 * z * z)
    return np.exp(mu + sigma * z), w / w.sum()


def rnr_rate(
    resisting: NDArray[np.float64] | float,
    mean_force: NDArray[np.float64] | float,
    aero_cv: float,
    frequency: NDArray[np.float64] | float,
) -> NDArray[np.float64] | float:
    """Quasi-static RnR rate p [1/s]: n·exp(-x²/2)/Φ(x), x = (fr - <f>)/(cv·<f>); 0 where <f> <= 0.

    ``resisting`` fr = Fa + Fg [N], ``mean_force`` <f> [N], ``frequency`` n [Hz]. Φ is the standard normal CDF
    (= ½[1 + erf(x/√2)]), evaluated in log form so that large |x| neither overflows nor underflows early.
    """
    fr = np.asarray(resisting, dtype=np.float64)
    f = np.asarray(mean_force, dtype=np.float64)
    n = np.asarray(frequency, dtype=np.float64)
    pos = f > 0.0
    s = aero_cv * np.where(pos, f, 1.0)
    x = (fr - np.where(pos, f, 0.0)) / s
    with np.errstate(divide="ignore", over="ignore"):
        # imported here, not at the top: scipy.special costs 0.3 s of start-up of every `resusfoam kmc`, whose
        # command module needs this module's defaults (scripts/bench_startup.py)
        from scipy.special import log_ndtr

        p = np.where(pos & (n > 0.0), np.exp(np.log(np.where(n > 0.0, n, 1.0)) - 0.5 * x * x - log_ndtr(x)), 0.0)
    return float(p) if p.ndim == 0 else p


def mean_aerodynamic_force(
    material: Material, u_tau: NDArray[np.float64], fluid: Fluid, params: RnrParams
) -> NDArray[np.float64]:
    """<f> = FL/2 + (r/a)·|Fd·e + B| [N] at friction velocities u* [m/s]; B = m·g_t the tangential body force of a
    wall that is not a floor (``fluid.gravity_along``/``gravity_across``), at the centre like the drag (0 on a
    floor: FL/2 + (r/a)·Fd)."""
    fd = np.asarray(physics.drag_force(material.radius, u_tau, fluid.density, fluid.kinematic_viscosity))
    fl = np.asarray(physics.lift_force(material.radius, u_tau, fluid.density, fluid.kinematic_viscosity, params.lift))
    if fluid.tangential:
        b_along, b_across = fluid.body_force((4.0 / 3.0) * math.pi * material.radius**3 * material.density)
        fd = np.hypot(fd + b_along, b_across)
    return 0.5 * fl + params.lever(material) * fd


@dataclass
class RnrResult(ResuspensionCurve):
    """RnR output at the output times: time [s], u_tau [m/s], fraction_remaining [-] (the CSV columns), and the
    inputs."""

    material: Material
    fluid: Fluid
    params: RnrParams


def run_rnr(
    drive: Drive,
    material: Material,
    params: RnrParams | None = None,
    *,
    fluid: Fluid = AIR,
    output_times: NDArray[np.float64] | None = None,
    output_points: int = 301,
    grid_points: int = 2000,
) -> RnrResult:
    """Fraction remaining of the quasi-static RnR model over ``drive`` (deterministic; see module docstring)."""
    params = params or RnrParams()
    t_out = drive.output_times(output_points, parameter="output_points") if output_times is None else np.asarray(output_times, dtype=np.float64)
    fa, w = adhesion_quadrature(material, params)
    t = drive.grid(grid_points, extra=t_out)
    u = drive.u_tau_at(t)
    mean_f = mean_aerodynamic_force(material, u, fluid, params)
    n = np.asarray(physics.burst_frequency(u, fluid.kinematic_viscosity))
    fr = (fa + material.weight(fluid.gravity))[:, None]
    rate = np.asarray(rnr_rate(fr, mean_f[None, :], params.aero_cv, n[None, :]))
    h = cumulative_hazard(rate, t)
    # short-term resuspension (Reeks, Reed & Hall 1988): a particle whose resisting force the mean moment already
    # beats (fr < <f>) leaves at once, whatever the burst frequency -- with no flow (n = 0) that is a tangential
    # weight that beats the adhesion on a wall that is not a floor; in a flow it is the weak tail, which the
    # quasi-static rate would release within ~1/(n|x|) anyway
    # (strictly: at the balance fr = <f>, within rounding, the quasi-static rate is 2n, Reeks & Hall's limit)
    beaten = np.maximum.accumulate(fr * (1.0 + 1e-9) < mean_f[None, :], axis=1)
    h = np.where(beaten, np.inf, h)
    f_grid = 1.0 - w @ -np.expm1(-h)  # 1 - released fraction: exactly 1 while nothing is released
    frac = np.interp(t_out, t, f_grid)
    return RnrResult(t_out, drive.u_tau_at(t_out), frac, material, fluid, params)
