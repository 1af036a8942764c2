"""The one schema of the ``wallResuspension`` dictionary: keyword <-> API field <-> default <-> unit.

Used by ``set``/``attach`` (what may be written, with which default), by :mod:`.case` and ``compare`` (how a
case's entry maps to the 0D model's :class:`~resusfoam.materials.Material` and
:class:`~resusfoam.zerod.kmc.KmcParams`) and by ``study``. The defaults of the model options are *not* typed
here: they are read from the dataclass defaults of :class:`~resusfoam.zerod.kmc.KmcParams` (which take them from
``DEFAULT_FREQUENCY`` etc. of :mod:`resusfoam.zerod.kmc`), so a recalibration there is seen everywhere.

The keyword list is that of the C++ library (``src/resuspension/coeffs/resuspensionCoeffs.H`` and
``src/resuspension/WallResuspension/WallResuspension.H``), which refuses any other keyword with a FatalIOError:
:data:`MODEL_KEYWORDS` and :data:`MONOLAYER_KEYWORDS` are everything ``attach`` may write.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

__all__ = ["Key", "KEYS", "MODEL_KEYWORDS", "MONOLAYER_KEYWORDS", "WALL_DEPOSITION_KEYWORDS", "by_keyword",
           "by_field", "default", "kmc_defaults"]


@dataclass(frozen=True)
class Key:
    """One keyword of the wallResuspension dictionary.

    ``owner``: where the value goes in the Python API — ``material`` (:class:`Material` field), ``kmc``
    (:class:`KmcParams` field), ``model`` (library only) or ``monolayer`` (sub-dictionary ``monolayer``).
    ``kind``: ``scalar`` | ``word`` | ``label`` | ``words`` | ``box``. ``default`` None: no default (required by
    the library, or optional without one)."""

    keyword: str
    field: str
    owner: str
    kind: str
    unit: str
    required: bool = True
    choices: tuple[str, ...] = ()
    doc: str = ""

    @property
    def default(self) -> Any:
        return default(self)

    @property
    def path(self) -> str:
        """Entry path under the model's dictionary (``monolayer/diameter`` for monolayer keys)."""
        return f"monolayer/{self.keyword}" if self.owner == "monolayer" else self.keyword


def kmc_defaults() -> dict[str, Any]:
    """Dataclass defaults of :class:`resusfoam.zerod.kmc.KmcParams` (the calibrated defaults live there)."""
    from ..zerod.kmc import KmcParams

    return {f.name: f.default for f in dataclasses.fields(KmcParams)}


#: library-only defaults (mirrors of the C++ defaults in WallResuspension.C; not model physics)
_MODEL_DEFAULTS = {"releaseMode": "remove", "maxReleaseProbability": 0.2, "faceHistoryInterval": 0.0,
                   "seed": 1, "nParticle": 1}

KEYS: tuple[Key, ...] = (
    Key("patches", "patches", "model", "words", "-", doc="wall patches holding deposits"),
    Key("releaseMode", "release_mode", "model", "word", "-", False, ("remove", "reentrain")),
    Key("maxReleaseProbability", "max_release_probability", "model", "scalar", "-", False,
        doc="warn when 1-exp(-r dt) exceeds it"),
    Key("faceHistoryInterval", "face_history_interval", "model", "scalar", "s", False,
        doc="> 0: write u* of every deposit face at this interval"),
    Key("contactRadius", "contact_radius", "material", "scalar", "m", doc="a0, JKR contact radius"),
    Key("jkrForce", "jkr_force", "material", "scalar", "N", doc="F_JKR, JKR pull-off force"),
    Key("roughnessFactor", "roughness_factor", "material", "scalar", "-", doc="f_r: mean adhesion F_JKR/f_r"),
    Key("adhesionSpread", "adhesion_spread", "kmc", "scalar", "-", doc="std of ln Fa"),
    Key("mechanism", "mechanism", "kmc", "word", "-", choices=("rolling", "sliding", "pulloff", "all")),
    Key("frictionCoefficient", "friction_coefficient", "kmc", "scalar", "-", doc="static friction (sliding)"),
    Key("lift", "lift", "kmc", "word", "-", choices=("none", "leighton-acrivos", "hall")),
    Key("frequencyModel", "frequency_model", "kmc", "word", "-", choices=("constant", "burst")),
    Key("frequency", "frequency", "kmc", "scalar", "Hz", doc="k (frequencyModel constant)"),
    Key("aeroNoise", "aero_noise", "kmc", "word", "-", choices=("none", "quenched", "annealed", "lognormal")),
    Key("aeroCv", "aero_cv", "kmc", "scalar", "-", doc="rms/mean of drag and lift (not with aeroNoise none)"),
    Key("aeroCorrelationTime", "aero_correlation_time", "kmc", "scalar", "s", False,
        doc="tau of the lognormal noise (aeroNoise lognormal only)"),
    Key("burstCoefficient", "burst_coefficient", "kmc", "scalar", "-", False,
        doc="c of k = c u*^2/nu (frequencyModel burst only)"),
    Key("seed", "seed", "model", "label", "-", doc="random stream seed"),
    Key("patch", "patch", "monolayer", "word", "-"),
    Key("nParcels", "n_parcels", "monolayer", "label", "-"),
    Key("diameter", "diameter", "monolayer", "scalar", "m", doc="2 x Material.radius"),
    Key("nParticle", "n_particle", "monolayer", "scalar", "-", doc="particles per parcel"),
    Key("box", "box", "monolayer", "box", "m", False, doc="((xmin ymin zmin) (xmax ymax zmax))"),
)

#: keywords the library reads in the model's dictionary (besides ``type``) and in ``monolayer``
MODEL_KEYWORDS = ("type",) + tuple(k.keyword for k in KEYS if k.owner != "monolayer") + ("monolayer",)
MONOLAYER_KEYWORDS = tuple(k.keyword for k in KEYS if k.owner == "monolayer")
#: keywords of wallDepositionCoeffs and of one patch entry in it
WALL_DEPOSITION_KEYWORDS = ("redeposit", "patches", "U")
WALL_DEPOSITION_PATCH_KEYWORDS = ("type", "e", "mu")

_BY_KEYWORD = {k.path: k for k in KEYS}
_BY_FIELD = {k.field: k for k in KEYS}


def by_keyword(path: str) -> Key:
    return _BY_KEYWORD[path]


def by_field(name: str) -> Key:
    return _BY_FIELD[name]


def default(key: Key | str) -> Any:
    """Default value of a keyword: the KmcParams default for model options, the library's for the rest."""
    k = key if isinstance(key, Key) else by_keyword(key)
    if k.owner == "kmc":
        return kmc_defaults()[k.field]
    return _MODEL_DEFAULTS.get(k.keyword)


def option_to_keyword(parameter: str) -> str | None:
    """``roughness_factor`` (an API name; ``--roughness-factor`` also works) -> ``roughnessFactor``; None if not a
    schema key."""
    name = parameter.lstrip("-").replace("-", "_")
    k = _BY_FIELD.get(name)
    return k.path if k else None
