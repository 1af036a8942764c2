"""``resusfoam ramp``: write a linear velocity ramp into a case, touching only the entries it needs.

The inlet patch of ``0/U`` becomes (or stays) ``uniformFixedValue`` with a time table::

    uniformValue table ((0 (U0 0 0)) (hold (U0 0 0)) (hold+T (U1 0 0)));

(``hold`` = 0 drops the middle point). ``system/controlDict`` gets ``endTime hold+T`` and
``writeInterval T/writes``. The hold is a spin-up of the carrier flow: ``resusfoam run`` runs the flow alone
(``pimpleFoam``) until ``hold`` before the particles are laid, so the monolayer first sees a developed flow.
Only those values change; the rest of each file, comments included, is kept (see :mod:`.dictedit`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from . import dictedit as de
from .case import check_case


@dataclass(frozen=True)
class Ramp:
    """Linear ramp of the inlet speed [m/s] from ``start`` to ``end`` over ``duration`` [s] after ``hold`` [s]."""

    start: float
    end: float
    duration: float
    hold: float = 0.0
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        import math

        for name, v in (("--start", self.start), ("--end", self.end), ("--duration", self.duration),
                        ("--hold", self.hold), *(("--direction", c) for c in self.direction)):
            if not math.isfinite(float(v)):
                raise InputError(name, f"must be a finite number, got {v!r}")
        if not self.duration > 0:
            raise InputError("--duration", f"must be > 0 s, got {self.duration!r}")
        if self.start < 0:
            raise InputError("--start", f"must be >= 0 m/s, got {self.start!r}")
        if self.end < 0:
            raise InputError("--end", f"must be >= 0 m/s, got {self.end!r}")
        if self.hold < 0:
            raise InputError("--hold", f"must be >= 0 s, got {self.hold!r}")
        n = sum(c * c for c in self.direction) ** 0.5
        if n == 0:
            raise InputError("--direction", "must not be the zero vector")
        object.__setattr__(self, "direction", tuple(float(c) / n for c in self.direction))

    @property
    def end_time(self) -> float:
        return self.hold + self.duration

    def speed_at(self, t: float) -> float:
        if t <= self.hold:
            return self.start
        return self.start + (self.end - self.start) * min(1.0, (t - self.hold) / self.duration)

    def table(self) -> str:
        n = sum(c * c for c in self.direction) ** 0.5
        e = [c / n for c in self.direction]

        def vec(u: float) -> str:
            return "(" + " ".join(_fmt(u * c) for c in e) + ")"

        pts = [(0.0, self.start)]
        if self.hold > 0:
            pts.append((self.hold, self.start))
        pts.append((self.end_time, self.end))
        return "table (" + " ".join(f"({_fmt(t)} {vec(u)})" for t, u in pts) + ")"


def _fmt(x: float) -> str:
    s = f"{x:.10g}"
    return "0" if s == "-0" else s


def read_ramp(case: str | Path, patch: str = "inlet") -> Ramp | None:
    """The ramp currently in ``0/U`` (None if the patch has no 2- or 3-point linear table)."""
    u = Path(case) / "0" / "U"
    if not u.is_file():
        return None
    raw = de.get_value(de.read_text(u, "0/U"), f"boundaryField/{patch}/uniformValue", where="0/U")
    if raw is None or not raw.strip().startswith("table"):
        return None
    nums = [float(x) for x in de.parse_words(raw.strip()[len("table"):])]
    if len(nums) % 4:
        return None
    pts = [(nums[i], nums[i + 1:i + 4]) for i in range(0, len(nums), 4)]
    mag = [sum(c * c for c in v) ** 0.5 for _, v in pts]
    d = pts[-1][1] if mag[-1] > 0 else [1.0, 0.0, 0.0]
    if len(pts) == 2:
        return Ramp(mag[0], mag[1], pts[1][0] - pts[0][0], 0.0, tuple(d))
    if len(pts) == 3 and abs(mag[0] - mag[1]) <= 1e-12 * max(1.0, mag[0]):
        return Ramp(mag[0], mag[2], pts[2][0] - pts[1][0], pts[1][0], tuple(d))
    return None


def _direction_of(raw_entry: str | None) -> tuple[float, float, float] | None:
    if not raw_entry:
        return None
    nums = []
    for w in de.parse_words(raw_entry):
        try:
            nums.append(float(w))
        except ValueError:
            pass
    if len(nums) >= 3:
        v = nums[-3:]
        if any(v):
            return (v[0], v[1], v[2])
    return None


def apply_ramp(case: str | Path, start: float, end: float, duration: float, *, patch: str = "inlet",
               hold: float = 0.0, writes: int = 5, direction: tuple[float, float, float] | None = None) -> Ramp:
    """Write the ramp into ``case`` (0/U and system/controlDict); returns the :class:`Ramp`."""
    case = check_case(case)
    r0 = Ramp(float(start), float(end), float(duration), float(hold), tuple(direction or (1.0, 0.0, 0.0)))
    del r0  # checks the numbers before any file is read
    if int(writes) < 1:
        raise InputError("--writes", f"must be >= 1, got {writes!r}")
    ufile = case / "0" / "U"
    if not ufile.is_file():
        raise InputError("CASE", f"{case}: no 0/U")
    text = de.read_text(ufile, "0/U")
    entry = de.find_entry(text, f"boundaryField/{patch}", where="0/U")
    if entry is None or not entry.is_dict:
        names = de.list_entries(text, "boundaryField", where="0/U")
        raise InputError("--patch", f"no boundary entry {patch!r} in {ufile} (entries: {', '.join(names)})")
    typ = (de.get_value(text, f"boundaryField/{patch}/type", where="0/U") or "").strip()
    if direction is None:
        old = de.get_value(text, f"boundaryField/{patch}/uniformValue") or de.get_value(
            text, f"boundaryField/{patch}/value")
        direction = _direction_of(old) or (1.0, 0.0, 0.0)
    r = Ramp(float(start), float(end), float(duration), float(hold), tuple(direction))
    if typ == "uniformFixedValue":
        de.edit_file(ufile, [("value", f"boundaryField/{patch}/uniformValue", r.table())])
    else:
        de.edit_file(ufile, [("block", f"boundaryField/{patch}",
                              f"type            uniformFixedValue;\nuniformValue    {r.table()};")])
    cd = case / "system" / "controlDict"
    edits = [("value", "endTime", _fmt(r.end_time)),
             ("value", "writeInterval", _fmt(r.duration / int(writes)))]
    ctext = de.read_text(cd, "system/controlDict")
    wc = (de.get_value(ctext, "writeControl") or "").strip()
    if wc not in ("runTime", "adjustableRunTime", "adjustable"):
        adjust = (de.get_value(ctext, "adjustTimeStep") or "no").strip() in ("yes", "on", "true")
        edits.append(("value", "writeControl", "adjustableRunTime" if adjust else "runTime"))
    de.edit_file(cd, edits)
    return r
