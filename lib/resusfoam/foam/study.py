"""``resusfoam study SPEC``: a scripted ramp study over cloned cases, parallel, resumable, results never lost.

Spec (TOML; YAML if PyYAML is installed), paths relative to the spec file::

    base = "../channelRANS"          # case to clone (0/, constant/, system/ are copied)
    directory = "study-output"       # study directory (default: <spec stem>)
    np = 1                           # MPI ranks per point
    jobs = 2                         # points at once (default: cores // np; slurm: every point)
    executor = "local"               # or "slurm": every point is a batch job (--executor overrides)
    [slurm]                          # optional, executor "slurm" only
    partition = "debug"              # sbatch --partition (default: the cluster's default)
    time = "01:00:00"                # sbatch --time
    mpi = "pmix"                     # MPI ranks start with srun --mpi=<mpi> -n np (default pmix)
    cpu_bind = "cores"               # srun --cpu-bind (default cores)
    sbatch_args = ["--exclusive"]    # anything else for sbatch
    [ramp]                           # defaults of the ramp parameters below
    start = 1.5                      # inlet speed at t = 0 [m/s]
    end = 12.0                       # inlet speed at the end of the ramp [m/s]
    duration = 2.5                   # ramp duration [s]
    hold = 1.0                       # spin-up of the flow alone [s]
    patch = "inlet"
    [set]                            # fixed entries for every point, "FILE:ENTRY" = value
    "constant/kinematicCloudProperties:cloudFunctions/resuspension/monolayer/nParcels" = 500
    [grid]                           # cartesian product of the lists (or [[points]] tables: an explicit list)
    duration = [1.0, 2.0, 4.0]
    material = ["glass72", "ss70"]

Point parameters: ``start end duration hold`` (ramp), ``material`` (Table 1 preset: a0, F_JKR, f_r, diameter,
rho0), ``roughness_factor`` (f_r), ``frequency`` (k [Hz]), ``mechanism``, ``lift``, ``aero_noise``, ``aero_cv``,
``adhesion_spread``, ``n_parcels``, ``seed``, or any ``"FILE:ENTRY"`` (e.g. the ``blocks`` of
``system/blockMeshDict`` for a mesh level). An unknown name is an error naming it.

Each point lives in ``<directory>/points/<NNN>_<slug>/`` with ``point.json`` (parameters, status
``pending|running|done|failed|interrupted``, error, timings, results), written atomically, and, while it runs,
``lock.json`` (the study's pid and start time, and every solver process group it started). A finished point is
never redone while it and the spec's [ramp]/[set] (DEM: the resolved [dem] settings; point.json ``settings``) are
unchanged; a point found ``running`` or ``interrupted`` is cloned afresh and rerun, but only after its lock
shows that no earlier study still runs it and that no solver group of it is alive (those are stopped first);
a failed point is recorded and the others go on (``--retry-failed`` reruns it).

DEM points (``kind = "dem"``, :mod:`resusfoam.dem.sweep`): every point is a ``resusfoam dem vibrate`` run
instead of a cloned case; the ``[dem]`` table holds the parameters of every point (in place of ``base``,
``[ramp]`` and ``[set]``), ``[grid]``/``[[points]]`` the swept ones (substrate, coverage, size_ratio or
grain_diameter, amplitudes, seed, ...). Same point directories, locks, restart, executors and results.csv (one
value per amplitude, joined by ';'); ``<directory>/omega.csv`` collects every point's omega_c rows, and
``omega.png``, ``fig8.png``, ``fig9.png`` plot them (see cases/vibratingBed/fig89.toml).

Executors. ``local`` runs the points here, ``jobs`` at once. ``slurm`` (see :mod:`.slurm` and docs/slurm.md)
clones and edits each point here, then submits it as one batch job (``sbatch --ntasks=np``) that runs the
solver, with its MPI ranks through ``srun``, and the collect/compare step, and writes ``result.json`` into the
point directory; the study waits for the jobs and records every status itself (the point directory must be on
a file system the compute nodes see). All pending points are submitted at once unless ``jobs`` is given. The
lock file records the job id: an interrupted study cancels its jobs (``scancel``), and a resumed one cancels a
job left by a study that died and redoes its point, or takes the result of a job that finished meanwhile. Status is written in one place
(point.json, then results.csv from the same state), so the two never disagree. ``<directory>/results.csv``
(rewritten atomically at every status change)
has one row per point: parameters, status, u* at 10/50/90 % removal for the CFD and the 0D KMC, final fraction,
max |z| of CFD - KMC, wall time. Summary plots: ``curves.png`` (fraction vs u*, all points) and ``u50.png``.
"""
from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import os
import platform
import re
import signal
import sys
import threading
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError, RunFailure
from ..input_files import read_text
from ..materials import get_material
from ..plots import Curve, plot_curves
from ..process import groups
from ..process.groups import group_alive, kill_group, pid_alive, process_stat, start_time, tail
from ..signals import Interrupted, install_signal_handlers
from ..dem import sweep as dem_sweep
from . import dicts as de, schema
from .case import check_library, fluid as case_fluid, material as case_material, models
from .case_vs_0d import compare_case, deterministic_threshold, pick_model
from .clone import clone_case
from .collect import collect_case
from .ramp import apply_ramp
from .run import run_case
from .slurm import FINISHED, cancel_jobs, check_slurm_options, job_alive, job_state, submit_point
from .syntax import foam_value

__all__ = ["Study", "StudyResult", "load_spec", "run_study"]

RAMP_KEYS = ("start", "end", "duration", "hold")
#: study parameter -> wallResuspension keyword: the particle/surface and model keys of the one schema
COEFF_KEYS = {k.field: k.keyword for k in schema.KEYS if k.owner in ("material", "kmc") or k.field == "seed"}
OTHER_KEYS = ("material", "n_parcels")
RESULT_COLUMNS = ("u10_cfd", "u50_cfd", "u90_cfd", "u10_kmc", "u50_kmc", "u90_kmc", "final_fraction_cfd",
                  "final_fraction_kmc", "max_abs_z", "wall_time")


@dataclass
class Study:
    spec_path: Path
    base: Path
    directory: Path
    np: int
    jobs: int
    ramp: dict[str, Any]
    fixed: dict[str, Any]
    points: list[dict[str, Any]]
    executor: str = "local"
    slurm: dict[str, Any] = field(default_factory=dict)
    jobs_given: bool = True
    kind: str = "foam"


@dataclass
class StudyResult:
    directory: Path
    csv: Path
    done: int = 0
    failed: int = 0
    skipped: int = 0
    wall_time: float = 0.0
    point_time: float = 0.0
    rows: list[dict[str, Any]] = field(default_factory=list)

    @property
    def speedup(self) -> float:
        """Sum of the points' wall times over the study's wall time (points run this call only)."""
        return self.point_time / self.wall_time if self.wall_time > 0 else float("nan")


def _check_param(name: str, where: str) -> None:
    if name in RAMP_KEYS or name in COEFF_KEYS or name in OTHER_KEYS:
        return
    if ":" in name:
        return
    raise InputError(where, f"unknown parameter {name!r} (known: {', '.join(RAMP_KEYS + tuple(COEFF_KEYS) + OTHER_KEYS)},"
                            " or \"FILE:ENTRY\")")


_INT_KEYS = ("seed", "n_parcels")
_WORD_KEYS = ("material", "patch") + tuple(k.field for k in schema.KEYS if k.kind == "word" and k.field in COEFF_KEYS)


def _check_value(name: str, value: Any, where: str) -> None:
    """A spec value: finite numbers, integers where the library reads a label, non-empty words and entries."""

    if isinstance(value, bool):
        raise InputError(where, f"expected a number or a word, got {value!r}")
    if name in _INT_KEYS:
        if not isinstance(value, int):
            raise InputError(where, f"must be an integer, got {value!r}")
        if value < 0:
            raise InputError(where, f"must be >= 0, got {value!r}")
        return
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError(where, f"must be a finite number, got {value!r}")
        return
    if isinstance(value, int):
        return
    if name in RAMP_KEYS:
        raise InputError(where, f"must be a number, got {value!r}")
    if isinstance(value, str):
        foam_value(where, value)
        return
    if name in _WORD_KEYS or ":" not in name:
        raise InputError(where, f"expected a number or a word, got {value!r}")
    if isinstance(value, list):
        for v in value:
            _check_value(name, v, where)
        return
    raise InputError(where, f"expected a number, a word or a list, got {value!r}")


EXECUTORS = ("local", "slurm")
#: what a point is: a clone of an OpenFOAM case, or a ``dem vibrate`` run (:mod:`resusfoam.dem.sweep`)
KINDS = ("foam", "dem")


def load_spec(path: str | Path, out: str | Path | None = None, jobs: int | None = None,
              executor: str | None = None) -> Study:
    """Read and check a study spec; every error names the spec entry."""

    p = Path(path)
    text = read_text("spec", p)
    if not text.strip():
        raise InputError("spec", f"{p}: empty file (a study spec needs at least 'base' and a [ramp])")
    if p.suffix.lower() == ".json":
        try:
            spec = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError("spec", f"{p}: not valid JSON: {exc}") from None
    elif p.suffix in (".yaml", ".yml"):
        try:
            import yaml  # type: ignore
        except ImportError:
            raise InputError("spec", f"{p}: YAML needs PyYAML (pip install pyyaml), or write the spec in TOML") from None
        try:
            spec = yaml.safe_load(text) or {}
        except yaml.YAMLError as exc:
            raise InputError("spec", f"{p}: {exc}") from None
    else:
        try:
            spec = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError("spec", f"{p}: {exc}") from None
    if not isinstance(spec, dict):
        raise InputError("spec", f"{p}: expected a table of keys (base, ramp, grid, ...), got {type(spec).__name__}")
    known = {"base", "directory", "np", "jobs", "ramp", "set", "grid", "points", "executor", "slurm", "kind", "dem"}
    for k in spec:
        if k not in known:
            raise InputError(f"spec: {k}", f"unknown key (known: {', '.join(sorted(known))})")
    kind = spec.get("kind", "dem" if "dem" in spec else "foam")
    if kind not in KINDS:
        raise InputError("spec: kind", f"must be one of {', '.join(KINDS)}, got {kind!r}")
    if kind == "dem":
        return _load_dem(p, spec, out, jobs, executor)
    if "dem" in spec:
        raise InputError("spec: dem", "a [dem] table needs kind = \"dem\" (its points are dem vibrate runs)")
    if "base" not in spec:
        raise InputError("spec: base", "missing (the case to clone)")
    base = (p.parent / str(spec["base"])).resolve()

    try:
        check_library(base)
    except InputError as exc:
        raise InputError("spec: base", str(exc)) from None
    directory, np_, j, ex, slurm_opts = _common(p, spec, out, jobs, executor)
    if directory.resolve() == base or base in directory.resolve().parents:
        raise InputError("out" if out else "spec: directory", f"{directory} is the base case {base} or inside it; the "
                                                              "study's points and results need a folder outside it")
    ramp = dict(spec.get("ramp", {}))
    for k in ramp:
        if k not in RAMP_KEYS + ("patch",):
            raise InputError(f"spec: ramp.{k}", f"unknown key (known: {', '.join(RAMP_KEYS)}, patch)")
        _check_value(k, ramp[k], f"spec: ramp.{k}")
    fixed = dict(spec.get("set", {}))
    for k in fixed:
        _check_param(k, f"spec: set.{k}")
        _check_value(k, fixed[k], f"spec: set.{k}")
    points, _ = _swept_points(spec, _check_param, _check_value)
    for i, pt in enumerate(points):
        merged = {**ramp, **{k: v for k, v in pt.items() if k in RAMP_KEYS}}
        for k in ("start", "end", "duration"):
            if k not in merged:
                raise InputError(f"spec: ramp.{k}", f"missing (needed by point {i})")
        if "material" in pt:
            try:
                get_material(str(pt["material"]))
            except InputError as exc:
                raise InputError(f"spec: point {i} material", str(exc)) from None
    return Study(p, base, directory, np_, j, ramp, fixed, points, executor=ex, slurm=slurm_opts,
                 jobs_given=jobs is not None or "jobs" in spec)


def _swept_points(spec: dict[str, Any], check_name: Callable[[str, str], Any],
                  check_value: Callable[[str, Any, str], Any]) -> tuple[list[dict[str, Any]], list[dict[str, str]]]:
    """The points of a spec's [grid] (every combination) or [[points]] (one each), or one empty point, with the
    spec entry each value came from (``grid.k`` or ``points[i].k``); every name and value checked by the study
    kind's ``check_name(name, entry)`` / ``check_value(name, value, entry)``."""
    if "grid" in spec and "points" in spec:
        raise InputError("spec: grid", "give either [grid] or [[points]], not both")
    points: list[dict[str, Any]] = []
    origin: list[dict[str, str]] = []
    if "grid" in spec:
        grid = spec["grid"]
        if not isinstance(grid, dict):
            raise InputError("spec: grid", f"must be a table of lists, got {grid!r}")
        for k, vals in grid.items():
            check_name(k, f"spec: grid.{k}")
            if not isinstance(vals, list) or not vals:
                raise InputError(f"spec: grid.{k}", "must be a non-empty list")
            for jv, v in enumerate(vals):
                check_value(k, v, f"spec: grid.{k}[{jv}]")
        for combo in itertools.product(*grid.values()):
            points.append(dict(zip(grid, combo)))
            origin.append({k: f"grid.{k}" for k in grid})
    elif "points" in spec:
        if not isinstance(spec["points"], list) or not spec["points"]:
            raise InputError("spec: points", f"must be a non-empty list of tables ([[points]]), got {spec['points']!r}")
        for i, pt in enumerate(spec["points"]):
            if not isinstance(pt, dict):
                raise InputError(f"spec: points[{i}]", "must be a table")
            for k, v in pt.items():
                check_name(k, f"spec: points[{i}].{k}")
                check_value(k, v, f"spec: points[{i}].{k}")
            points.append(dict(pt))
            origin.append({k: f"points[{i}].{k}" for k in pt})
    else:
        points, origin = [{}], [{}]
    return points, origin


def _common(p: Path, spec: dict[str, Any], out, jobs, executor) -> tuple[Path, int, int, str, dict[str, Any]]:
    """directory, np, jobs, executor and the [slurm] table of a spec (both kinds)."""
    where = "out" if out else "spec: directory"
    d = out if out else spec.get("directory", p.stem)
    if not isinstance(d, (str, os.PathLike)) or not str(d).strip():
        raise InputError(where, f"must be a non-empty folder name (relative to the spec), got {d!r}")
    directory = Path(d) if out else p.parent / str(d)
    # the study writes points/, results.csv, spec.json, omega.csv, ... into its directory: never the spec's folder
    if directory.resolve() == p.parent.resolve():
        raise InputError(where, f"{directory} is the folder of the spec itself; the study's outputs (points/, "
                                f"results.csv, spec.json) need a folder of their own (default: {p.stem})")
    if directory.exists() and not directory.is_dir():
        raise InputError(where, f"{directory} exists and is not a directory")
    np_ = spec.get("np", 1)
    if not isinstance(np_, int) or isinstance(np_, bool) or np_ < 1:
        raise InputError("spec: np", f"must be an integer >= 1, got {np_!r}")
    j = jobs if jobs is not None else spec.get("jobs", max(1, (os.cpu_count() or 1) // np_))
    if not isinstance(j, int) or isinstance(j, bool) or j < 1:
        raise InputError("jobs" if jobs is not None else "spec: jobs", f"must be an integer >= 1, got {j!r}")
    ex = executor if executor is not None else spec.get("executor", "local")
    if ex not in EXECUTORS:
        raise InputError("executor" if executor is not None else "spec: executor",
                         f"must be one of {', '.join(EXECUTORS)}, got {ex!r}")
    return directory, np_, j, ex, check_slurm_options(spec.get("slurm", {}))


def _load_dem(p: Path, spec: dict[str, Any], out, jobs, executor) -> Study:
    """A DEM study (``kind = "dem"``): [dem] holds every point's parameters, [grid]/[[points]] the swept ones;
    each parameter, and each point as a whole, is checked here, every error naming its entry."""
    for k in ("base", "ramp", "set"):
        if k in spec:
            raise InputError(f"spec: {k}", "not used by a DEM study (kind = \"dem\"): put the dem vibrate "
                                           "parameters in [dem], [grid] or [[points]]")
    directory, np_, j, ex, slurm_opts = _common(p, spec, out, jobs, executor)
    fixed = spec.get("dem", {})
    if not isinstance(fixed, dict):
        raise InputError("spec: dem", f"must be a table of dem vibrate parameters, got {fixed!r}")
    for k, v in fixed.items():
        dem_sweep.check_name(k, f"spec: dem.{k}")
        dem_sweep.check_value(k, v, f"spec: dem.{k}")
    points, origin = _swept_points(spec, dem_sweep.check_name, dem_sweep.check_value)
    for i, (pt, where) in enumerate(zip(points, origin)):
        try:
            dem_sweep.check_point({**fixed, **pt})
        except InputError as exc:
            entry = where.get(exc.parameter) or (f"dem.{exc.parameter}" if exc.parameter in fixed else
                                                 f"point {i} {exc.parameter}")
            raise InputError(f"spec: {entry}", f"point {i}: {exc.message}") from None
    for i, pt in enumerate(points):  # the same run twice is a typo (the runs are deterministic), not a replicate
        if pt in points[:i]:
            where = "grid" if "grid" in spec else f"points[{i}]"
            raise InputError(f"spec: {where}", f"point {i} repeats point {points.index(pt)} ({pt}); vary `seed` for "
                                               "replicates")
    return Study(p, p.parent.resolve(), directory, np_, j, {}, dict(fixed), points, executor=ex, slurm=slurm_opts,
                 jobs_given=jobs is not None or "jobs" in spec, kind="dem")


def _slug(i: int, pt: dict[str, Any]) -> str:
    def word(v: Any) -> str:  # a list (a DEM point's amplitudes): its values joined by '-'
        return "-".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) if isinstance(v, list) else str(v)

    parts = [f"{k.split('/')[-1]}-{word(v)}" for k, v in pt.items()]
    s = re.sub(r"[^A-Za-z0-9_.=-]+", "_", "_".join(parts))[:60]
    return f"{i:03d}" + (f"_{s}" if s else "")


def _write_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1, default=str))
    tmp.replace(path)


def apply_point(case: Path, study: Study, pt: dict[str, Any]) -> None:
    """Write a point's parameters into its cloned case (textual edits only)."""

    params = {**study.fixed, **pt}
    r = {**study.ramp, **{k: params[k] for k in RAMP_KEYS if k in params}}
    apply_ramp(case, float(r["start"]), float(r["end"]), float(r["duration"]), hold=float(r.get("hold", 0.0)),
               patch=str(r.get("patch", "inlet")))
    cp = "constant/kinematicCloudProperties"
    model = models(case)[0].name
    base = f"cloudFunctions/{model}"
    edits: dict[str, list] = {}

    def add(file: str, entry: str, value: Any) -> None:
        edits.setdefault(file, []).append(("value", entry, str(value)))

    if "material" in params:
        m = get_material(str(params["material"]))
        for keyword in ("contactRadius", "jkrForce", "roughnessFactor"):
            add(cp, f"{base}/{keyword}", schema.format_value(getattr(m, schema.by_keyword(keyword).field)))
        add(cp, f"{base}/monolayer/diameter", schema.format_value(2 * m.radius))
        add(cp, "constantProperties/rho0", schema.format_value(m.density))
    for k, key in COEFF_KEYS.items():
        if k in params:
            add(cp, f"{base}/{key}", schema.format_value(params[k]))
    if "n_parcels" in params:
        add(cp, f"{base}/monolayer/nParcels", int(params["n_parcels"]))
    for k, v in params.items():
        if ":" in k:
            file, entry = k.split(":", 1)
            add(file, entry, v)
    for file, e in edits.items():
        de.edit_file(case / file, e)


_STOP = threading.Event()


def _evaluate(case: Path, np: int, on_spawn=None) -> tuple[dict[str, Any], dict[str, float]]:
    """Run a prepared point case, collect it and compare it with the 0D model: (results, step timings)."""

    timings = run_case(case, np=np, progress=False, on_spawn=on_spawn)
    collect_case(case)
    cmp = compare_case(case, out_png=case / "resuspension.png")
    res = {
        "u10_cfd": cmp.u_at_fraction("cfd", 0.9), "u50_cfd": cmp.u_at_fraction("cfd", 0.5),
        "u90_cfd": cmp.u_at_fraction("cfd", 0.1), "u10_kmc": cmp.u_at_fraction("kmc", 0.9),
        "u50_kmc": cmp.u_at_fraction("kmc", 0.5), "u90_kmc": cmp.u_at_fraction("kmc", 0.1),
        "final_fraction_cfd": float(cmp.fraction_cfd[-1]), "final_fraction_kmc": float(cmp.fraction_kmc[-1]),
        "max_abs_z": cmp.max_abs_z,
    }
    return res, timings


RESULT_NAME = "result.json"
#: seconds between two looks at a Slurm job's state
SLURM_POLL = 1.0


def _run_point(study: Study, i: int, pt: dict[str, Any], pdir: Path, state: dict[str, Any],
               on_spawn=None, on_submit=None) -> dict[str, Any]:
    t0 = time.monotonic()
    case = pdir / "case"
    try:
        if study.kind == "dem":  # no case: the point's dem vibrate command, written into pdir/dem.json
            dem_sweep.prepare_point(pdir, {**study.fixed, **pt}, study.np, study.directory / "beds")
        else:
            clone_case(study.base, case, replace=True)
            apply_point(case, study, pt)
        if study.executor == "slurm":
            return _run_point_slurm(study, pdir, state, on_submit, t0)
        if study.kind == "dem":
            res, timings = dem_sweep.run_point(pdir, on_spawn=on_spawn)
        else:
            res, timings = _evaluate(case, study.np, on_spawn=on_spawn)
        state.update(status="done", results=res, timings=timings, wall_time=time.monotonic() - t0, error=None)
    except BaseException as exc:  # noqa: BLE001 - a failed point is recorded, the others go on
        if _STOP.is_set() or isinstance(exc, KeyboardInterrupt):
            raise  # interrupted: the point stays 'running' and is redone on resume
        state.update(status="failed", error=f"{type(exc).__name__}: {exc}", wall_time=time.monotonic() - t0)
    return state


def _run_point_slurm(study: Study, pdir: Path, state: dict[str, Any], on_submit, t0: float) -> dict[str, Any]:
    """Submit the prepared point as a batch job, wait for it, and take its result.json into ``state``."""

    (pdir / RESULT_NAME).unlink(missing_ok=True)
    jobid = submit_point(pdir, pdir.name, study.np, study.slurm)
    if on_submit is not None:
        on_submit(jobid)
    state["slurm_job"] = jobid
    while True:
        if _STOP.is_set():
            raise KeyboardInterrupt("study stopped")
        js, code = job_state(jobid)
        if js in FINISHED:
            break
        time.sleep(SLURM_POLL)
    got = _read_result(pdir, jobid)
    if got is None:
        raise RunFailure(f"Slurm job {jobid} ended ({js} {code}) without {RESULT_NAME}; "
                         f"{pdir / f'slurm-{jobid}.out'}:\n{tail(pdir / f'slurm-{jobid}.out', 15)}")
    state.update(got, queued_and_run=time.monotonic() - t0)
    return state


def _read_result(pdir: Path, jobid: str | None) -> dict[str, Any] | None:
    """The result a point's job wrote (status, results, timings, wall_time, error), if it is this job's."""
    try:
        got = json.loads((pdir / RESULT_NAME).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(got, dict) or got.get("status") not in ("done", "failed"):
        return None
    if jobid is not None and str(got.get("slurm_job")) != str(jobid):
        return None
    return {k: got.get(k) for k in ("status", "results", "timings", "wall_time", "error", "host", "slurm_job")}


def run_point_job(pdir: str | Path, np: int) -> int:
    """Body of a Slurm job (``python -m resusfoam.foam.study --job PDIR --np N``): evaluate ``PDIR/case`` and
    write ``PDIR/result.json`` (atomically). SIGTERM (scancel) stops the solver groups and writes nothing."""

    install_signal_handlers()
    pdir = Path(pdir)
    jobid = os.environ.get("SLURM_JOB_ID")
    t0 = time.monotonic()
    out: dict[str, Any] = {"slurm_job": jobid, "host": platform.node()}
    try:
        if dem_sweep.is_prepared(pdir):
            res, timings = dem_sweep.run_point(pdir)
        else:
            res, timings = _evaluate(pdir / "case", int(np))
        out.update(status="done", results=res, timings=timings, error=None)
    except KeyboardInterrupt:
        print("resusfoam study job: interrupted, no result written", file=sys.stderr, flush=True)
        return 143
    except Exception as exc:  # noqa: BLE001 - recorded as the point's error
        out.update(status="failed", error=f"{type(exc).__name__}: {exc}")
    out["wall_time"] = time.monotonic() - t0
    _write_json(pdir / RESULT_NAME, out)
    print(f"resusfoam study job: point {pdir.name} {out['status']} in {out['wall_time']:.1f} s", flush=True)
    return 0


def _results(study: Study, states: list[tuple[str, dict[str, Any]]]) -> tuple[Path, list[dict[str, Any]]]:
    names: list[str] = []
    for _, s in states:
        for k in s.get("params", {}):
            if k not in names:
                names.append(k)
    rows = []
    for slug, s in states:
        row = {"point": slug, **{k: s.get("params", {}).get(k, "") for k in names}, "status": s.get("status", "pending")}
        res = s.get("results") or {}
        for c in (dem_sweep.RESULT_COLUMNS if study.kind == "dem" else RESULT_COLUMNS):
            row[c] = s.get("wall_time", "") if c == "wall_time" else res.get(c, "")
        row["error"] = (s.get("error") or "").replace("\n", " ")[:300]
        rows.append(row)
    study.directory.mkdir(parents=True, exist_ok=True)
    out = study.directory / "results.csv"
    tmp = out.with_name(out.name + ".tmp")

    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["point"])
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    tmp.replace(out)
    return out, rows


def _threshold_of(case: Path) -> float:
    """Deterministic R = D threshold [m/s] of a point's case (nan if the case cannot be read)."""
    try:
        m = pick_model(case, None, None)
        return deterministic_threshold(case_material(case, m), case_fluid(case))
    except Exception:  # noqa: BLE001  (a plot marker must never fail the study)
        return float("nan")


def _plots(study: Study, states: list[tuple[str, dict[str, Any]]]) -> None:
    import numpy as np

    if study.kind == "dem":  # every point's omega_c rows in <directory>/omega.csv, and its plots
        dem_sweep.collect(study.directory, [(slug, {**study.fixed, **s.get("params", {})}, s) for slug, s in states])
        return

    curves = []
    marks: list[tuple[float, str]] = []
    for slug, s in states:
        c = study.directory / "points" / slug / "case" / "compare.csv"
        if s.get("status") != "done" or not c.is_file():
            continue
        d = np.genfromtxt(c, delimiter=",", names=True)
        curves.append(Curve(d["u_tau"], d["fraction_cfd"], f"{slug} CFD", "-"))
        curves.append(Curve(d["u_tau"], d["fraction_kmc"], f"{slug} KMC", "--"))
        u_rd = _threshold_of(c.parent)
        if np.isfinite(u_rd) and float(np.min(d["u_tau"])) <= u_rd <= float(np.max(d["u_tau"])):
            marks.append((u_rd, f"{slug}: R = D {u_rd:.3g} m/s"))
    if curves:
        plot_curves(study.directory / "curves.png", curves, xlabel="friction velocity u* [m/s]",
                    ylabel="fraction remaining [-]", title=f"study {study.directory.name}", vlines=marks)
    done = [(slug, s) for slug, s in states if s.get("status") == "done"]
    if done:
        x = np.arange(len(done))
        plot_curves(study.directory / "u50.png",
                    [Curve(x, [s["results"]["u50_cfd"] for _, s in done], "u* at 50 % removal, CFD", "o-"),
                     Curve(x, [s["results"]["u50_kmc"] for _, s in done], "u* at 50 % removal, 0D KMC", "s--")],
                    xlabel="point index (see results.csv)", ylabel="u*50 [m/s]", ylim=None,
                    title=f"study {study.directory.name}")


LOCK_NAME = "lock.json"


class PointLock:
    """``<point>/lock.json``: the study process that runs the point and every process group it started.

    Written before the point starts and after every solver start (atomically); removed once the point is
    recorded and none of its groups is alive. A lock found by a later study is checked by :meth:`clear_stale`.
    """

    def __init__(self, pdir: Path) -> None:
        self.path = pdir / LOCK_NAME
        self.data: dict[str, Any] = {"study_pid": os.getpid(), "study_start": start_time(os.getpid()),
                                     "groups": []}
        self._lock = threading.Lock()

    def acquire(self) -> None:
        _write_json(self.path, self.data)

    def add(self, proc: Any) -> None:
        with self._lock:
            self.data["groups"].append({"pgid": proc.pid, "start": start_time(proc.pid),
                                        "cmd": " ".join(map(str, proc.args))[:200]})
            _write_json(self.path, self.data)

    def add_job(self, jobid: str) -> None:
        """A Slurm job that runs the point (executor slurm)."""
        with self._lock:
            self.data.setdefault("slurm_jobs", []).append(str(jobid))
            _write_json(self.path, self.data)

    def stop_groups(self) -> bool:
        """Stop every recorded group and cancel every recorded Slurm job still alive; True if none is left."""
        ok = _stop_groups(self.data.get("groups", []))
        return _cancel_jobs(self.data.get("slurm_jobs", [])) and ok

    def release(self) -> None:
        if self.stop_groups():
            self.path.unlink(missing_ok=True)

    @staticmethod
    def clear_stale(pdir: Path, slug: str, progress: bool = True) -> None:
        """Before a point is redone: refuse if another live study owns it; stop solvers a dead one left."""
        path = pdir / LOCK_NAME
        if not path.is_file():
            return
        try:
            data = json.loads(path.read_text())
            owner, groups = int(data["study_pid"]), list(data.get("groups", []))
            jobs = [str(j) for j in data.get("slurm_jobs", [])]
        except (OSError, ValueError, KeyError, TypeError):
            raise InputError("spec", f"point {slug}: unreadable lock file {path}; make sure no solver of it runs, "
                                     "then delete the file") from None
        if owner != os.getpid() and pid_alive(owner, data.get("study_start")):
            raise InputError("spec", f"point {slug} is being run by another study (pid {owner}, lock {path}); "
                                     "stop that study first")
        alive = [g for g in groups if _group_is_ours(g)]
        if alive and progress:
            print(f"study: point {slug}: stopping {len(alive)} solver process group(s) left by an earlier run "
                  f"(pgid {', '.join(str(g['pgid']) for g in alive)})", file=sys.stderr, flush=True)
        if not _stop_groups(groups):
            raise RunFailure(f"point {slug}: cannot stop the solver processes of an earlier run (lock {path})")
        if jobs:
            alive_jobs = [j for j in jobs if job_alive(j)]
            if alive_jobs and progress:
                print(f"study: point {slug}: cancelling Slurm job(s) {', '.join(alive_jobs)} left by an earlier run",
                      file=sys.stderr, flush=True)
            if not _cancel_jobs(alive_jobs):
                raise RunFailure(f"point {slug}: cannot cancel Slurm job(s) {', '.join(alive_jobs)} of an earlier "
                                 f"run (lock {path})")
        path.unlink(missing_ok=True)


def _group_is_ours(g: dict[str, Any]) -> bool:
    """The recorded process group still exists (and its leader's pid was not reused by another process)."""

    pgid = int(g["pgid"])
    st = process_stat(pgid)
    if st is not None and g.get("start") is not None and st[2] != g["start"]:
        return False  # the pid is another process now: the recorded group ended (pgids are not reused while alive)
    return group_alive(pgid)


def _cancel_jobs(jobs: list[str]) -> bool:
    if not jobs:
        return True

    return cancel_jobs([str(j) for j in jobs])


def _stop_groups(groups: list[dict[str, Any]]) -> bool:
    ok = True
    for g in groups:
        if _group_is_ours(g):
            ok = kill_group(int(g["pgid"])) and ok
    return ok


class _Book:
    """The one place where point status is written: point.json first, then results.csv from the same states."""

    def __init__(self, study: Study, slugs: list[str], states: dict[str, dict[str, Any]]) -> None:
        self.study, self.slugs, self.states = study, slugs, states
        self.lock = threading.RLock()

    def record(self, slug: str, state: dict[str, Any], pdir: Path | None = None) -> None:
        with self.lock:
            self.states[slug] = state
            if pdir is not None:
                _write_json(pdir / "point.json", state)
            self.write()

    def write(self) -> list[dict[str, Any]]:
        with self.lock:
            return _results(self.study, [(s, self.states[s]) for s in self.slugs])[1]


def run_study(spec: str | Path, *, jobs: int | None = None, retry_failed: bool = False, progress: bool = True,
              out: str | Path | None = None, executor: str | None = None) -> StudyResult:
    """Run (or resume) the study of ``spec``; returns counts and the results path.

    Interrupted (Ctrl-C, SIGTERM through :mod:`resusfoam.signals`): every solver process group is stopped, the
    running points are recorded ``interrupted`` (point.json and results.csv), and the KeyboardInterrupt is
    re-raised. A resumed study checks each point's lock file first (:class:`PointLock`).
    """

    _STOP.clear()  # a previous interrupted call in this process must not stop this one
    groups.reset()
    study = load_spec(spec, out=out, jobs=jobs, executor=executor)
    if study.kind == "dem" and study.executor == "local":  # not every point failing one by one on the same cause
        from ..dem.run import require_liggghts

        require_liggghts()
    pts_dir = study.directory / "points"
    slugs = [_slug(i, pt) for i, pt in enumerate(study.points)]
    # before anything is written: no other study may be running these points, no old solver may be alive
    for slug in slugs:
        PointLock.clear_stale(pts_dir / slug, slug, progress)
    pts_dir.mkdir(parents=True, exist_ok=True)
    _write_json(study.directory / "spec.json", {"spec": str(study.spec_path), "base": str(study.base),
                                               "points": study.points})
    states: dict[str, dict[str, Any]] = {}
    settings: dict[str, Any] = {}
    book = _Book(study, slugs, states)
    todo = []
    res = StudyResult(study.directory, study.directory / "results.csv")
    for i, (slug, pt) in enumerate(zip(slugs, study.points)):
        pdir = pts_dir / slug
        pj = pdir / "point.json"
        try:
            old = json.loads(pj.read_text()) if pj.is_file() else None
        except ValueError:
            old = None  # damaged: the point is redone
        settings[slug] = _settings(study, pt)
        same = bool(old) and old.get("params") == pt and _same_settings(study, old, pdir, settings[slug])
        if old and old.get("status") in ("done", "failed") and old.get("params") == pt and not same and progress:
            print(f"study: point {slug}: the spec's other parameters ([dem], [ramp] or [set]) changed since it ran; "
                  "it is redone", file=sys.stderr, flush=True)
        if same and old.get("status") == "done":
            states[slug] = old
            res.skipped += 1
            continue
        if same and old.get("status") == "failed" and not retry_failed:
            states[slug] = old
            res.failed += 1
            continue
        if same and old.get("status") == "running" and old.get("slurm_job"):
            got = _read_result(pdir, old["slurm_job"])  # its job finished after its study died: take the result
            if got is not None and (got["status"] == "done" or not retry_failed):
                states[slug] = {**old, **got}
                _write_json(pj, states[slug])
                if got["status"] == "done":
                    res.skipped += 1
                else:
                    res.failed += 1
                continue
        pdir.mkdir(parents=True, exist_ok=True)
        st = {"index": i, "params": pt, "settings": settings[slug], "status": "pending"}
        if old and old.get("status") in ("running", "interrupted"):
            st["previous"] = old.get("status")
        states[slug] = st
        _write_json(pj, st)
        todo.append((i, slug, pt, pdir))
    book.write()

    locks: dict[str, PointLock] = {}

    def job(i: int, slug: str, pt: dict[str, Any], pdir: Path) -> None:
        if _STOP.is_set():
            return
        lk = PointLock(pdir)
        lk.acquire()
        with book.lock:
            locks[slug] = lk
        st = {"index": i, "params": pt, "settings": settings[slug], "status": "running", "started": time.time(),
              "pid": os.getpid(),
              "executor": study.executor}
        book.record(slug, st, pdir)

        def on_submit(jobid: str) -> None:
            lk.add_job(jobid)
            book.record(slug, {**st, "slurm_job": jobid}, pdir)

        st = _run_point(study, i, pt, pdir, dict(st), on_spawn=lk.add, on_submit=on_submit)
        with book.lock:
            book.record(slug, st, pdir)
            lk.release()
            locks.pop(slug, None)
            if st["status"] == "done":
                res.done += 1
            else:
                res.failed += 1
            res.point_time += float(st.get("wall_time", 0.0))
            if progress:
                print(f"study: point {slug} {st['status']} in {st.get('wall_time', 0):.0f} s "
                      f"({res.done + res.skipped}/{len(slugs)} done, {res.failed} failed)", file=sys.stderr, flush=True)

    t0 = time.monotonic()
    own_handler = threading.current_thread() is threading.main_thread() and \
        signal.getsignal(signal.SIGTERM) in (signal.SIG_DFL, None)
    old_handler = signal.getsignal(signal.SIGTERM)
    if own_handler:  # called from Python, not through the CLI (which turns SIGTERM into an Interrupted)

        def on_term(signum: int, frame: Any) -> None:  # noqa: ARG001
            raise Interrupted(signum)

        signal.signal(signal.SIGTERM, on_term)
    workers = study.jobs if study.executor == "local" or study.jobs_given else max(1, len(todo))
    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(job, *t) for t in todo]
        while not all(f.done() for f in futures):
            time.sleep(0.1)
        for f in futures:
            f.result()
    except BaseException as exc:
        _STOP.set()
        groups.kill_all()
        pool.shutdown(wait=True, cancel_futures=True)
        why = f"interrupted ({(exc.args or ('SIGINT',))[0]})" if isinstance(exc, KeyboardInterrupt) \
            else f"stopped by {type(exc).__name__}: {exc}"
        with book.lock:
            for slug in slugs:
                st = states[slug]
                if st.get("status") == "running" and st.get("pid") == os.getpid():
                    pdir = pts_dir / slug
                    book.record(slug, {**st, "status": "interrupted", "error": why}, pdir)
                    lk = locks.pop(slug, None)
                    if lk is not None:
                        lk.release()
            done = sum(states[x].get("status") == "done" for x in slugs)
        if progress:
            print(f"study: {why}: {done} of {len(slugs)} points done, kept in {study.directory / 'results.csv'}; "
                  "run the same command again to resume (finished points are not redone)", file=sys.stderr,
                  flush=True)
        raise
    finally:
        pool.shutdown(wait=True)
        if own_handler:
            signal.signal(signal.SIGTERM, old_handler)
    res.wall_time = time.monotonic() - t0
    res.rows = book.write()
    _plots(study, [(s, states[s]) for s in slugs])
    if progress and res.wall_time > 0 and res.point_time > 0:
        print(f"study: {len(todo)} points in {res.wall_time:.0f} s wall, {res.point_time:.0f} s summed "
              f"(speed-up {res.speedup:.2f} with {workers} jobs, executor {study.executor})", file=sys.stderr)
    return res


def _settings(study: Study, pt: dict[str, Any]) -> Any:
    """What a point runs with beyond its own parameters, as point.json records it (JSON values): a DEM point's
    resolved ``dem vibrate`` settings ([dem] table, the point, the defaults); a foam point's [ramp] and [set]."""
    s = dem_sweep.check_point({**study.fixed, **pt}) if study.kind == "dem" else {"ramp": study.ramp, "set": study.fixed}
    return json.loads(json.dumps(s, default=str))


def _same_settings(study: Study, old: dict[str, Any], pdir: Path, settings: Any) -> bool:
    """The recorded point ran with ``settings``: a done point whose [dem] (or [ramp], [set]) table was edited since
    must not be reported as done. A point recorded before point.json kept its settings: a DEM point's dem.json
    holds them; a foam point's are unknown and taken as the same."""
    if "settings" in old:
        return old["settings"] == settings
    if study.kind == "dem":
        try:
            return json.loads((pdir / dem_sweep.PREPARED).read_text()).get("settings") == settings
        except (OSError, ValueError, AttributeError):
            return False
    return True


def _job_main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m resusfoam.foam.study",
                                 description="one point of a study, inside a Slurm job (see run_point_job)")
    ap.add_argument("--job", required=True, metavar="POINT_DIR")
    ap.add_argument("--np", type=int, default=1)
    a = ap.parse_args(argv)
    return run_point_job(a.job, a.np)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(_job_main())
