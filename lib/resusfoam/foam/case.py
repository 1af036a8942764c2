"""What a ResusFoam case is, read from its dictionaries (read-only; edits go through :mod:`.dictedit`).

A case *uses the library* when ``system/controlDict`` loads ``libresusFoam.so`` and
``constant/<cloud>Properties`` has a ``cloudFunctions`` entry of ``type wallResuspension``. From those entries
this module builds the 0D model's inputs (:class:`~resusfoam.materials.Material`,
:class:`~resusfoam.zerod.kmc.KmcParams`, :class:`~resusfoam.physics.Fluid`) so that ``compare`` runs the 0D
model with exactly the case's physics.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from . import dictedit as de

CLOUD_NAME = "kinematicCloud"
LIBRARY = "libresusFoam.so"


@dataclass
class ResuspensionModel:
    """One ``wallResuspension`` entry of a case (SI units)."""

    name: str
    patches: list[str]
    coeffs: dict[str, str]
    monolayer: dict[str, str] = field(default_factory=dict)

    def scalar(self, key: str) -> float:
        return de.parse_scalar(self.coeffs.get(key), f"cloudFunctions/{self.name}/{key}")

    def word(self, key: str, default: str | None = None) -> str:
        v = self.coeffs.get(key)
        if v is None:
            if default is None:
                raise InputError(f"cloudFunctions/{self.name}/{key}", "entry missing")
            return default
        return v.strip().strip('"')

    @property
    def diameter(self) -> float:
        if "diameter" not in self.monolayer:
            raise InputError(f"cloudFunctions/{self.name}/monolayer/diameter",
                             "entry missing (compare needs the monolayer's particle size)")
        return de.parse_scalar(self.monolayer["diameter"], f"cloudFunctions/{self.name}/monolayer/diameter")

    @property
    def deposit_patch(self) -> str:
        return self.monolayer.get("patch", self.patches[0] if self.patches else "").strip()


def check_case(case: str | Path) -> Path:
    """The case directory, checked to be an OpenFOAM case; InputError('CASE') otherwise."""
    p = Path(case)
    if not p.exists():
        raise InputError("CASE", f"{p}: no such directory")
    if not p.is_dir():
        raise InputError("CASE", f"{p}: not a directory")
    if not (p / "system" / "controlDict").is_file():
        raise InputError("CASE", f"{p}: not an OpenFOAM case (no system/controlDict)")
    return p


def cloud_properties_path(case: Path, cloud: str = CLOUD_NAME) -> Path:
    return case / "constant" / f"{cloud}Properties"


def check_library(case: str | Path, cloud: str = CLOUD_NAME) -> Path:
    """Check the case loads libresusFoam and has a wallResuspension model; InputError naming what is missing."""
    p = check_case(case)
    cd = de.read_text(p / "system" / "controlDict", "system/controlDict")
    libs = de.parse_words(de.get_value(cd, "libs", where="system/controlDict"))
    if LIBRARY not in libs:
        raise InputError("CASE", f"{p}: libresusFoam is not configured: add  libs (\"{LIBRARY}\");  to "
                                 "system/controlDict (see docs/cases.md)")
    cp = cloud_properties_path(p, cloud)
    if not cp.is_file():
        raise InputError("CASE", f"{p}: no constant/{cloud}Properties (the cloud of pimpleKinematicParcelFoam)")
    if not models(p, cloud):
        raise InputError("CASE", f"{p}: constant/{cloud}Properties has no cloudFunctions entry of type "
                                 "wallResuspension (see docs/cases.md)")
    return p


def models(case: str | Path, cloud: str = CLOUD_NAME) -> list[ResuspensionModel]:
    """All wallResuspension entries of the case's cloud, in file order."""
    case = Path(case)
    cp = cloud_properties_path(case, cloud)
    if not cp.is_file():
        return []
    where = f"constant/{cloud}Properties"
    text = de.read_text(cp, where)
    out = []
    for name in de.list_entries(text, "cloudFunctions", where=where):
        base = f"cloudFunctions/{name}"
        typ = de.get_value(text, f"{base}/type", where=where)
        if typ is None or typ.strip() != "wallResuspension":
            continue
        coeffs = {k: de.get_value(text, f"{base}/{k}", where=where) or ""
                  for k in de.list_entries(text, base, where=where) if k != "monolayer"}
        mono = {k: de.get_value(text, f"{base}/monolayer/{k}", where=where) or ""
                for k in de.list_entries(text, f"{base}/monolayer", where=where)}
        out.append(ResuspensionModel(name, de.parse_words(coeffs.get("patches")), coeffs, mono))
    return out


def fluid(case: str | Path):
    """Carrier fluid of the case: rhoInf and nu of constant/transportProperties, |g| of constant/g."""
    from ..physics import Fluid

    case = Path(case)
    tp = case / "constant" / "transportProperties"
    if not tp.is_file():
        raise InputError("CASE", f"{case}: no constant/transportProperties")
    t = de.read_text(tp, "constant/transportProperties")
    nu = de.parse_scalar(de.get_value(t, "nu"), "transportProperties/nu")
    rho = de.parse_scalar(de.get_value(t, "rhoInf"), "transportProperties/rhoInf")
    g = 9.81
    gp = case / "constant" / "g"
    if gp.is_file():
        raw = de.get_value(de.read_text(gp, "constant/g"), "value")
        if raw:
            g = math.sqrt(sum(float(x) ** 2 for x in de.parse_words(raw)))
    return Fluid(density=rho, kinematic_viscosity=nu, gravity=g)


def particle_density(case: str | Path, cloud: str = CLOUD_NAME) -> float:
    t = de.read_text(cloud_properties_path(Path(case), cloud), f"constant/{cloud}Properties")
    return de.parse_scalar(de.get_value(t, "constantProperties/rho0"), "constantProperties/rho0")


def material(case: str | Path, model: ResuspensionModel, cloud: str = CLOUD_NAME):
    """The 0D Material equivalent to a wallResuspension entry (radius from the monolayer diameter)."""
    from ..materials import Material

    return Material(
        name=model.name,
        radius=0.5 * model.diameter,
        density=particle_density(case, cloud),
        contact_radius=model.scalar("contactRadius"),
        jkr_force=model.scalar("jkrForce"),
        roughness_factor=model.scalar("roughnessFactor"),
    )


def kmc_params(model: ResuspensionModel):
    """The 0D KMC options equivalent to a wallResuspension entry."""
    from ..zerod.kmc import KmcParams

    noise = model.word("aeroNoise", "none")
    return KmcParams(
        adhesion_spread=model.scalar("adhesionSpread"),
        aero_cv=model.scalar("aeroCv") if "aeroCv" in model.coeffs else 0.0,
        aero_noise=noise,
        frequency=model.scalar("frequency") if "frequency" in model.coeffs else 100.0,
        frequency_model=model.word("frequencyModel", "constant"),
        mechanism=model.word("mechanism", "rolling"),
        lift=model.word("lift", "none"),
        friction_coefficient=model.scalar("frictionCoefficient") if "frictionCoefficient" in model.coeffs else 0.5,
        aero_correlation_time=(model.scalar("aeroCorrelationTime") if "aeroCorrelationTime" in model.coeffs
                               else None),
    )


def control_value(case: str | Path, key: str) -> str | None:
    return de.get_value(de.read_text(Path(case) / "system" / "controlDict", "system/controlDict"), key,
                        where="system/controlDict")


def time_dirs(case: str | Path) -> list[tuple[float, Path]]:
    """Numeric time directories of the (undecomposed) case, sorted."""
    out = []
    for d in Path(case).iterdir():
        if d.is_dir():
            try:
                out.append((float(d.name), d))
            except ValueError:
                pass
    return sorted(out)
