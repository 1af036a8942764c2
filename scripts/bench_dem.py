#!/usr/bin/env python3
"""Benchmark of the DEM wing (issue 20, item 7): one vibration point in LIGGGHTS, variants against a baseline.

All decks come from resusfoam.dem.deck (one template): the same frozen multilayer bed (500 +- 85 um beads,
Table 2 law, the grain-bead capillary bond), ``--grains`` settled 1 mm glass grains, A = 1 mm, omega = 300 rad/s
(Gamma 9.2), bed-bed and grain-grain pairs excluded. Variants (``--variants``, the first is the baseline):

* ``old``: the deck of the last session: the whole bed, bed frame (the bed still, the grains feel
  g - A w^2 cos(w t)), dt = t_c/20, neighbour skin 0.1 mm, atoms sorted, no ``atom_modify first``;
* ``full``: the whole bed with today's deck (skin 30 um, no sorting, the grains first in the atom lists);
* ``trimmed``: only the beads within reach of a grain (:meth:`resusfoam.dem.beds.Bed.within_reach`, what
  ``resusfoam dem vibrate`` runs), bed frame, dt = t_c/20;
* ``trimmed-dt10``: the same at dt = t_c/10 (what ``resusfoam dem vibrate`` ran by default until the open deck);
* ``open-dt10``: what ``resusfoam dem vibrate`` runs now: the trimmed beads written at the periodic images next
  to each grain in a box with fixed sides (no ghost atoms; grains-only side walls), the neighbour check every 5 steps, the capillary model's pair
  range cut to the bridge's rupture gap (``resusfoam.dem.protocol.fast_options``), dt = t_c/10;
* ``wiggle``: (dt = t_c/20) the trimmed bed itself moved, z_b = A (cos(w t) - 1) (``fix move variable``, lab
  frame; it starts at rest at the top of its stroke like the bed frame: the last session's ``fix move wiggle``
  started at the full speed A w, which knocked the bonded grains off and made that baseline look fast), the
  grains feel g;
* ``wiggle-full``: the whole bed moved so.

``--liggghts BIN [BIN ...]`` runs every variant with each LIGGGHTS binary (default: ``liggghts`` on the PATH,
Debian's): ``--liggghts liggghts .cache/liggghts-opt/bin/liggghts`` compares Debian's build with the one of
scripts/build-liggghts-optimised.sh (the same source with resusfoam.dem's contact models in LIGGGHTS' optimised
whitelist). Runs of one variant with different binaries must end with the same grain positions: the largest
difference is reported (m).

``--repeat N`` runs the variant list N times, interleaved (under a shared load the CPU time of one run varies by
~20 %), and reports the fastest and the median run of each.

Reports, per variant, CPU seconds, time steps/s, particle-steps/s (all atoms, and grains only), seconds of CPU per
simulated second, and LIGGGHTS' own timing breakdown (Pair/Neigh/Comm/Output/Modify/Other, % of the loop), then
the ratio of each to the baseline in the same run. ``--np 1 2`` runs every variant on one and on two MPI ranks
(serial against ``mpirun -np 2``); ``--tile 3`` tiles the periodic bed 3 x 3 (9x the beads, no new pour; use
``--grains`` 9x too). SIGTERM/SIGHUP/
Ctrl-C stop the running LIGGGHTS process group (resusfoam.signals + the project's runner).
Usage: scripts/bench_dem.py [--width 0.012] [--grains 30] [--time 0.02] [--np 1 [2]] [--tile N] [--bed-cache DIR]
       [--variants ...] [--liggghts BIN [BIN ...]]
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "lib"))

import numpy as np  # noqa: E402

from resusfoam.dem.beds import Bed, get_bed  # noqa: E402
from resusfoam.dem.cohesion import liggghts_surface_tension, liquid_content  # noqa: E402
from resusfoam.dem.deck import Deck, Phase, render, steps_for, write_data  # noqa: E402
from resusfoam.dem.params import BedSpec, Grains, Numerics, VibrationCase  # noqa: E402
from resusfoam.dem.protocol import atom_arrays, periodic_box, open_box, catch_plate, fast_options, settle_grains  # noqa: E402
from resusfoam.dem.run import run_deck  # noqa: E402
from resusfoam.process.groups import children_cpu as cpu  # noqa: E402
from resusfoam.signals import install_signal_handlers  # noqa: E402

VARIANTS = ("old", "full", "trimmed", "trimmed-dt10", "open-dt10", "wiggle", "wiggle-full")
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")


def cpu_model() -> str:
    """The processor's name and clock from /proc/cpuinfo ('unknown' elsewhere)."""
    try:
        info = Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown"
    name = re.search(r"^model name\s*:\s*(.*)$", info, flags=re.M)
    mhz = re.search(r"^cpu MHz\s*:\s*([0-9.]+)", info, flags=re.M)
    return (name.group(1).strip() if name else "unknown") + (f", {float(mhz.group(1)):.0f} MHz" if mhz else "")


def final_positions(path: Path) -> np.ndarray:
    """Positions (m) of the moving atoms in a ``write_dump ... custom id type radius x y z ...`` file, sorted by id."""
    lines = path.read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    data = np.array([[float(v) for v in l.split()[:6]] for l in lines[start:] if l.strip()])
    return data[np.argsort(data[:, 0])][:, 3:6]


def breakdown(log: Path) -> dict[str, float]:
    """LIGGGHTS' timing breakdown of the last ``run`` in ``log``: section -> % of the loop time."""
    out: dict[str, float] = {}
    for line in log.read_text(errors="replace").splitlines():
        m = re.match(r"\s*(Pair|Neigh|Comm|Output|Modify|Other)\s+\|.*\|\s*([0-9.]+)\s*$", line) or \
            re.match(r"\s*(Pair|Neigh|Comm|Output|Modify|Other)\s+time \(%\) = [0-9.eE+-]+ \(([0-9.]+)\)", line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


def main() -> int:
    install_signal_handlers()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=0.012,
                    help="bed cell side, m (0.012: ~2000 beads of 500 um; 0: the vibrate default, 16 bead diameters)")
    ap.add_argument("--layers", type=int, default=3, help="bed layers (default 3)")
    ap.add_argument("--grains", type=int, default=30, help="grains (default 30)")
    ap.add_argument("--time", type=float, default=0.02, help="simulated time per variant, s (default 0.02)")
    ap.add_argument("--np", type=int, nargs="+", default=[1], help="MPI ranks, one or several (default 1)")
    ap.add_argument("--tile", type=int, default=1, help="tile the bed N x N (default 1)")
    ap.add_argument("--bed-cache", default=None, help="bed cache directory (default: a temporary one)")
    ap.add_argument("--variants", nargs="+", default=["old", "full", "trimmed", "trimmed-dt10", "open-dt10", "wiggle"],
                    choices=VARIANTS, help="variants to run; the first is the baseline of the ratios (default: old full "
                                           "trimmed trimmed-dt10 open-dt10 wiggle)")
    ap.add_argument("--keep", default=None, help="keep the decks and logs in this directory")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run the variants this many times, interleaved; report the fastest and the median (default 1)")
    ap.add_argument("--liggghts", nargs="+", default=["liggghts"], metavar="BIN",
                    help="LIGGGHTS binaries to run every variant with (default: liggghts, Debian's); names after the "
                         "first get @<folder> in the variant name, e.g. open-dt10@liggghts-opt")
    a = ap.parse_args()
    exes = []
    for b in a.liggghts:
        path = shutil.which(b)
        if path is None:
            ap.error(f"--liggghts: {b} is not an executable (build one with scripts/build-liggghts-optimised.sh)")
        exes.append(str(Path(path).resolve()))
    print(f"machine: {cpu_model()}; the CPU seconds of one deck differ between machines (compare ratios in one run)",
          flush=True)
    spec = BedSpec(width=a.width or None, layers=a.layers)
    case = VibrationCase(bed=spec, grains=Grains(count=a.grains), numerics=Numerics(steps_per_contact=20))
    amp, om = 1e-3, 300.0
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(a.keep) if a.keep else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        t0 = time.monotonic()
        full = get_bed(spec, Path(a.bed_cache) if a.bed_cache else work, log=lambda s: print(s, flush=True))
        top = full.trimmed(case.grains.diameter).tiled(a.tile)   # trimming commutes with tiling
        full = full.tiled(a.tile)
        print(f"bed: {full.count} beads ({time.monotonic() - t0:.0f} s to get it)", flush=True)
        c0, w0 = cpu(), time.monotonic()
        rest = settle_grains(work, top, case)
        print(f"settling the {a.grains} grains (once per point, before its vibration): {cpu() - c0:.1f} s CPU "
              f"({time.monotonic() - w0:.1f} s wall)", flush=True)
        kept = top.within_reach(rest, case.grains.diameter)
        print(f"within reach of the {a.grains} grains: {kept.count} of {full.count} beads", flush=True)
        rows: dict[str, list[dict]] = {}
        plan = [(v, p, e) for v in dict.fromkeys(a.variants) for p in a.np for e in range(len(exes))]
        finals: dict[str, dict[int, np.ndarray]] = {}
        for rep, (name0, nproc, ie) in [(r, x) for r in range(a.repeat) for x in plan]:
            variant = name0 if len(a.np) == 1 else f"{name0}-np{nproc}"
            name = variant if ie == 0 else f"{variant}@{Path(exes[ie]).parent.parent.name}"
            os.environ["RESUSFOAM_LIGGGHTS"] = exes[ie]
            bed = full if name0 in ("old", "full", "wiggle-full") else kept
            c = case if not name0.endswith("dt10") else replace(case, numerics=Numerics(steps_per_contact=10))
            dt = c.timestep
            steps = steps_for(a.time, dt)
            box = periodic_box(bed, c)
            if name0.startswith("wiggle"):   # room below for the bed's downward stroke
                box = (*box[:4], box[4] - 2 * amp, box[5])
            data = f"{name}.data"
            if name0.startswith("open"):
                images = kept.images_within_reach(rest, c.grains.diameter)
                box = open_box(images, rest, c)
                write_data(work / data, box, *atom_arrays(images, rest, c, wrap=False))
            else:
                write_data(work / data, box, *atom_arrays(bed, rest, c))
            common = dict(box=box, data_file=data, timestep=dt, contact=c.contact, bond=c.bond,
                          liggghts_surface_tension=liggghts_surface_tension(c.bond, 1e-3, spec.bead_diameter),
                          liquid_content=liquid_content(c.bond, 1e-3, spec.bead_diameter), final_file=f"{name}.final",
                          thermo_every=10**8, catch=catch_plate(bed, c) if bed is kept else None)
            if name0.startswith("wiggle"):
                if common["catch"] is not None:
                    common["catch"] -= 2 * amp
                deck = Deck(phases=[Phase(steps)], wiggle=(amp, om), **common)
            else:
                deck = Deck(phases=[Phase(steps, amplitude=amp, omega=om)], **common)
            if name0 == "old":
                deck = replace(deck, neighbor_skin=1e-4)
            if name0.startswith("open"):
                deck = replace(deck, **fast_options(kept, c))
            text = render(deck)
            if name0 == "old":
                text = text.replace("atom_modify map array sort 0 0.0 first grains", "atom_modify map array")
            (work / f"in.{name}").write_text(text)
            c0, w0 = cpu(), time.monotonic()
            run_deck(work / f"in.{name}", work, name, nproc)
            cs, w = cpu() - c0, time.monotonic() - w0
            atoms = (images.count if name0.startswith("open") else bed.count) + a.grains
            row = dict(wall=w, cpu=cs, steps=steps, dt=dt, atoms=atoms, per_sim=cs / a.time,
                       br=breakdown(work / f"log.{name}"))
            loop = ("generic pair loop (not whitelisted)" if "not located in any whitelist" in
                    (work / f"log.{name}").read_text(errors="replace") else "optimised pair loop")
            rows.setdefault(name, []).append(row)
            finals.setdefault(variant, {})[ie] = final_positions(work / f"{name}.final")
            br = " ".join(f"{k} {row['br'].get(k, float('nan')):.0f}%" for k in SECTIONS)
            print(f"[{rep + 1}/{a.repeat}] {name}: {atoms} atoms, dt {dt:.3g} s, {steps} steps in {cs:.1f} s CPU ({w:.1f} s wall): "
                  f"{steps / cs:,.0f} steps/s, {steps * atoms / cs:,.3g} particle-steps/s "
                  f"({steps * a.grains / cs:,.3g} grain-steps/s); {cs / a.time:.0f} s CPU per simulated second; "
                  f"{br}; {loop}", flush=True)
        for variant, by_exe in finals.items():
            if len(by_exe) > 1:
                ref = by_exe[0]
                diff = max(float(np.abs(x - ref).max()) if x.shape == ref.shape else float("inf")
                           for x in by_exe.values())
                print(f"  {variant}: largest difference of the final grain positions between the binaries "
                      f"{diff:.3g} m", flush=True)
        base = next(iter(rows))
        best = {n: min(rs, key=lambda r: r["cpu"]) for n, rs in rows.items()}
        median = {n: float(np.median([r["cpu"] for r in rs])) for n, rs in rows.items()}
        for name, r in best.items():
            print(f"  {name:14s} {r['per_sim']:7.0f} s CPU per simulated second (fastest of {len(rows[name])}; median "
                  f"{median[name] / a.time:.0f}), {best[base]['per_sim'] / r['per_sim']:5.2f}x faster than {base} "
                  f"(medians {median[base] / median[name]:.2f}x); {r['steps'] * r['atoms'] / r['cpu']:,.3g} "
                  f"particle-steps/s; wall {r['wall']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
