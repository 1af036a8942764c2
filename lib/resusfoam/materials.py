"""Particle/surface parameter sets and the Table 1 presets of the review (SI units).

Contact mechanics convention
----------------------------
The JKR pull-off force is ``F_JKR = 1.5·pi·W·Rp`` (W: thermodynamic work of adhesion [J/m2]).
The contact radii of Table 1 follow

    a0 = (12·pi·W·Rp² / E*)^(1/3)                                   (:func:`contact_radius_from_work`)

with E* the composite Young's modulus of Table 1. This is NOT the textbook JKR zero-load radius
``a0 = (6·pi·W·Rp²/K)^(1/3)`` with ``K = 4·E*/3``, i.e. ``(4.5·pi·W·Rp²/E*)^(1/3)``
(:func:`contact_radius_textbook`), which is smaller by the factor ``(8/3)^(1/3) ≈ 1.387``. The project follows the
review's convention so that the presets are self-consistent (tests check this to a few per cent).

Presets (Table 1; radius and density from the particle description):

=======  ======  ========  =========  =======  ====  ========
name     Rp [m]  rho_p     a0 [m]     F_JKR    f_r   E* [Pa]
=======  ======  ========  =========  =======  ====  ========
ss70     35e-6   8000      0.435e-6   2.47e-5  100   8.41e10
glass72  36e-6   2500      0.685e-6   6.59e-5  200   5.76e10
glass32  16e-6   2500      0.406e-6   3.02e-5  43    5.76e10
=======  ======  ========  =========  =======  ====  ========

The mean adhesion force of a particle is ``F_JKR / f_r`` (f_r: roughness reduction factor of the review).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .errors import InputError, require_positive
from .physics import GRAVITY, weight

__all__ = [
    "Material",
    "PRESETS",
    "contact_radius_from_work",
    "contact_radius_textbook",
    "get_material",
    "jkr_force_from_work",
    "work_from_jkr_force",
]


@dataclass(frozen=True)
class Material:
    """A mono-sized particle on a surface.

    radius [m], density [kg/m3], contact_radius a0 [m], jkr_force F_JKR [N], roughness_factor f_r [-] (> 0),
    youngs_modulus composite E* [Pa] (informative, optional). Validated on construction; errors name the field.
    """

    name: str
    radius: float
    density: float
    contact_radius: float
    jkr_force: float
    roughness_factor: float
    youngs_modulus: float | None = None

    def __post_init__(self) -> None:
        require_positive("radius", self.radius)
        require_positive("density", self.density)
        require_positive("contact_radius", self.contact_radius)
        require_positive("jkr_force", self.jkr_force)
        require_positive("roughness_factor", self.roughness_factor)
        if self.youngs_modulus is not None:
            require_positive("youngs_modulus", self.youngs_modulus)

    @property
    def mean_adhesion_force(self) -> float:
        """Arithmetic mean adhesion F_JKR / f_r [N]."""
        return self.jkr_force / self.roughness_factor

    @property
    def work_of_adhesion(self) -> float:
        """W = F_JKR / (1.5·pi·Rp) [J/m2]."""
        return work_from_jkr_force(self.jkr_force, self.radius)

    def weight(self, gravity: float = GRAVITY) -> float:
        """Weight (4/3)·pi·Rp³·rho_p·g [N]."""
        return float(weight(self.radius, self.density, gravity))

    def with_overrides(self, **changes: float | str | None) -> "Material":
        """Copy with some fields replaced (``None`` values are ignored); re-validated."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


def jkr_force_from_work(work_of_adhesion: float, radius: float) -> float:
    """JKR pull-off force F_JKR = 1.5·pi·W·Rp [N]; W [J/m2], radius [m]."""
    w = require_positive("work_of_adhesion", work_of_adhesion)
    return 1.5 * math.pi * w * require_positive("radius", radius)


def work_from_jkr_force(jkr_force: float, radius: float) -> float:
    """Work of adhesion W = F_JKR / (1.5·pi·Rp) [J/m2]."""
    return require_positive("jkr_force", jkr_force) / (1.5 * math.pi * require_positive("radius", radius))


def contact_radius_from_work(work_of_adhesion: float, radius: float, youngs_modulus: float) -> float:
    """Contact radius with the review's (Table 1) convention a0 = (12·pi·W·Rp²/E*)^(1/3) [m]."""
    w = require_positive("work_of_adhesion", work_of_adhesion)
    r = require_positive("radius", radius)
    e = require_positive("youngs_modulus", youngs_modulus)
    return (12.0 * math.pi * w * r * r / e) ** (1.0 / 3.0)


def contact_radius_textbook(work_of_adhesion: float, radius: float, youngs_modulus: float) -> float:
    """Textbook JKR zero-load radius a0 = (6·pi·W·Rp²/K)^(1/3), K = 4E*/3 [m] (for comparison only)."""
    w = require_positive("work_of_adhesion", work_of_adhesion)
    r = require_positive("radius", radius)
    k = 4.0 * require_positive("youngs_modulus", youngs_modulus) / 3.0
    return (6.0 * math.pi * w * r * r / k) ** (1.0 / 3.0)


#: Table 1 of the review (70 µm stainless steel, 72 µm and 32 µm glass, on glass)
PRESETS: dict[str, Material] = {
    "ss70": Material("ss70", 35e-6, 8000.0, 0.435e-6, 2.47e-5, 100.0, 8.41e10),
    "glass72": Material("glass72", 36e-6, 2500.0, 0.685e-6, 6.59e-5, 200.0, 5.76e10),
    "glass32": Material("glass32", 16e-6, 2500.0, 0.406e-6, 3.02e-5, 43.0, 5.76e10),
}


def get_material(name: str) -> Material:
    """Preset by name (case-insensitive); :class:`InputError` on ``material`` if unknown."""
    key = str(name).strip().lower()
    if key not in PRESETS:
        raise InputError("material", f"unknown material {name!r} (known: {', '.join(PRESETS)})")
    return PRESETS[key]
