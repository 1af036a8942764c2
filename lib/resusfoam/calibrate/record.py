"""FIT.toml: the record of one calibration (everything it assumed) and its use by kmc/rnr/predict.

Layout (all SI; the file is written by :func:`write_fit` and read by :func:`read_fit`)::

    [calibration]  format, model (kmc|rnr), objective, weights, data files, command, converged
    [particle]     radius, density, jkr_force, contact_radius, work_of_adhesion, composite_modulus (or absent)
    [fluid]        density, kinematic_viscosity, gravity
    [protocol]     kind (steps|exposure|ramp|series), hold | ramp_rate | series
    [model]        options: mechanism, lift, aero_noise, frequency_model, friction_coefficient (kmc);
                   lever_ratio, lift (rnr)
    [parameters.NAME]  value, status (fitted|fixed|default), unit, lower68, upper68, lower95, upper95, identifiable
    [fit]          objective value, dispersion, n_points, internal coordinates, covariance, correlation, starts
    [identifiability]  identifiable/not lists, notes, ridge tables
    [[residuals]]  one table per dataset: name, u_tau, data, model, residual, pearson
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import InputError
from ..materials import Material, contact_radius_from_work
from .. import physics
from ..physics import Fluid
from ..zerod.kmc import KmcParams
from ..zerod.rnr import RnrParams

__all__ = ["FORMAT", "read_fit", "to_toml", "write_fit", "kmc_inputs", "rnr_inputs", "scaled_material"]

FORMAT = "resusfoam-calibration-1"


# ------------------------------------------------------------------------------------------- TOML writer
def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, np.ndarray):
        return _value(v.tolist())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v)} to TOML")


def _key(k: str) -> str:
    return k if k and all(c.isalnum() or c in "-_" for c in k) else _value(k)


def to_toml(doc: Mapping[str, Any], header: str = "") -> str:
    """Serialise nested dicts (tables), lists of dicts (arrays of tables) and scalars/arrays to TOML text."""
    out: list[str] = [f"# {line}" for line in header.splitlines()] if header else []

    def emit(table: Mapping[str, Any], path: list[str]) -> None:
        scalars = [(k, v) for k, v in table.items() if not isinstance(v, dict) and not _is_aot(v) and v is not None]
        subs = [(k, v) for k, v in table.items() if isinstance(v, dict)]
        aots = [(k, v) for k, v in table.items() if _is_aot(v)]
        if path and (scalars or not subs):
            out.append("")
            out.append("[" + ".".join(_key(p) for p in path) + "]")
        for k, v in scalars:
            out.append(f"{_key(k)} = {_value(v)}")
        for k, v in subs:
            emit(v, path + [k])
        for k, v in aots:
            for item in v:
                out.append("")
                out.append("[[" + ".".join(_key(p) for p in path + [k]) + "]]")
                for kk, vv in item.items():
                    if vv is not None:
                        out.append(f"{_key(kk)} = {_value(vv)}")

    emit(doc, [])
    return "\n".join(out).lstrip("\n") + "\n"


def _is_aot(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def write_fit(path: str | Path, doc: Mapping[str, Any], header: str = "", option: str = "path") -> Path:
    """Write ``doc`` as TOML to ``path`` (parents created); an OS error becomes an InputError on ``option``."""
    p = Path(path)
    try:
        if p.parent and not p.parent.exists():
            p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(to_toml(doc, header))
    except OSError as exc:
        raise InputError(option, f"cannot write {str(p)!r}: {exc.strerror or exc}") from None
    return p


def read_fit(path: str | Path, option: str = "path") -> dict[str, Any]:
    """Read and check a FIT.toml written by ``resusfoam calibrate``; errors name ``option``."""
    p = Path(path)
    if not p.is_file():
        raise InputError(option, f"no such file: {str(p)!r}")
    try:
        doc = tomllib.loads(p.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(option, f"{p}: not valid TOML ({exc})") from None
    cal = doc.get("calibration", {})
    if cal.get("format") != FORMAT:
        raise InputError(option, f"{p}: not a resusfoam calibration (expected [calibration] format = {FORMAT!r})")
    for section in ("particle", "fluid", "model", "parameters"):
        if section not in doc:
            raise InputError(option, f"{p}: missing [{section}]")
    return doc


# -------------------------------------------------------------------------------- use of a calibration
def parameter_values(doc: Mapping[str, Any]) -> dict[str, float]:
    return {k: float(v["value"]) for k, v in doc["parameters"].items()}


def fluid_of(doc: Mapping[str, Any]) -> Fluid:
    f = doc["fluid"]
    return Fluid(float(f["density"]), float(f["kinematic_viscosity"]), float(f.get("gravity", 9.81)))


def scaled_material(doc: Mapping[str, Any], radius: float | None = None, density: float | None = None,
                    roughness_factor: float = 1.0) -> Material:
    """The calibrated particle, carried to ``radius`` [m] by the physics: F_JKR = 1.5·pi·W·R (∝ R), a0 from W, E*
    and R (a0 = (12·pi·W·R²/E*)^(1/3); ∝ R^(2/3) when E* is unknown)."""
    p = doc["particle"]
    r0 = float(p["radius"])
    r = r0 if radius is None else float(radius)
    if r <= 0.0 or not math.isfinite(r):
        raise InputError("radius", f"must be > 0, got {radius!r}")
    rho = float(p["density"]) if density is None else float(density)
    w = float(p["work_of_adhesion"])
    e = p.get("composite_modulus")
    a0 = contact_radius_from_work(w, r, float(e)) if e else float(p["contact_radius"]) * (r / r0) ** (2.0 / 3.0)
    if radius is None:
        a0 = float(p["contact_radius"])
    jkr = float(p["jkr_force"]) * r / r0
    return Material(str(p.get("material", "calibrated")), r, rho, a0, jkr, roughness_factor,
                    float(e) if e else None)


def kmc_inputs(doc: Mapping[str, Any], radius: float | None = None, density: float | None = None,
               option: str = "doc") -> tuple[Material, Fluid, KmcParams]:
    """(Material, Fluid, KmcParams) of a KMC calibration (optionally carried to another radius/density); an RnR
    calibration is an error naming ``option``."""
    if doc["calibration"].get("model") != "kmc":
        raise InputError(option, f"this is a {doc['calibration'].get('model')} calibration, not kmc")
    v = parameter_values(doc)
    m = doc["model"]
    mat = scaled_material(doc, radius, density, v["roughness-factor"])
    params = KmcParams(adhesion_spread=v["adhesion-spread"], aero_cv=v["aero-cv"],
                       aero_noise=str(m.get("aero_noise", "quenched")), frequency=v["frequency"],
                       frequency_model=str(m.get("frequency_model", "constant")),
                       burst_coefficient=float(m.get("burst_coefficient", physics.BURST_FREQUENCY_COEFFICIENT)),
                       mechanism=str(m.get("mechanism", "rolling")), lift=str(m.get("lift", "none")),
                       friction_coefficient=float(m.get("friction_coefficient", 0.5)))
    return mat, fluid_of(doc), params


def rnr_lognormal(median: float, gspread: float) -> tuple[float, float]:
    """(f_r, sigma) of the project's log-normal (mean F_JKR/f_r, std of ln Fa sigma) equal to Biasi's
    (median f', geometric spread sigma'): sigma = ln sigma', f_r = 1/(f'·exp(sigma²/2))."""
    s = math.log(gspread)
    return 1.0 / (median * math.exp(0.5 * s * s)), s


def rnr_inputs(doc: Mapping[str, Any], radius: float | None = None, density: float | None = None,
               option: str = "doc") -> tuple[Material, Fluid, RnrParams]:
    """(Material, Fluid, RnrParams) of an RnR calibration: its median/spread as the equivalent log-normal (a KMC
    calibration is an error naming ``option``)."""
    if doc["calibration"].get("model") != "rnr":
        raise InputError(option, f"this is a {doc['calibration'].get('model')} calibration, not rnr")
    v = parameter_values(doc)
    m = doc["model"]
    fr, s = rnr_lognormal(v["adhesion-median"], v["adhesion-spread"])
    mat = scaled_material(doc, radius, density, fr)
    lever = m.get("lever_ratio", 100.0)
    params = RnrParams(adhesion="lognormal", adhesion_spread=s, aero_cv=v["aero-cv"],
                       lever_ratio=None if lever == "contact" else float(lever), lift=str(m.get("lift", "hall")))
    return mat, fluid_of(doc), params


def wall_resuspension_entries(doc: Mapping[str, Any], option: str = "doc") -> dict[str, str]:
    """The ``wallResuspension`` keywords of a KMC calibration, as dictionary values (SI units): contactRadius [m],
    jkrForce [N], roughnessFactor [-], adhesionSpread [-], mechanism, lift, frequencyModel, frequency [Hz],
    aeroNoise, aeroCv [-], burstCoefficient [-] with frequencyModel burst (what ``resusfoam set CASE --calibration
    FIT.toml`` writes)."""
    mat, _fluid, p = kmc_inputs(doc, option=option)
    return {
        "contactRadius": f"{mat.contact_radius:.10g}",
        "jkrForce": f"{mat.jkr_force:.10g}",
        "roughnessFactor": f"{mat.roughness_factor:.10g}",
        "adhesionSpread": f"{p.adhesion_spread:.10g}",
        "mechanism": p.mechanism,
        "lift": p.lift,
        "frequencyModel": p.frequency_model,
        "frequency": f"{p.frequency:.10g}",
        "aeroNoise": p.aero_noise,
        "aeroCv": f"{p.aero_cv:.10g}",
        **({"burstCoefficient": f"{p.burst_coefficient:.10g}"} if p.frequency_model == "burst" else {}),
    }
