#!/usr/bin/env python3
"""Serial against ``mpirun -np 2`` (issue 20, item 7): the same ladder on a 9x bed, omega_c and the speed-up.

The 12 mm multilayer (500 +- 85 um beads, 3 layers, 1980 beads) tiled ``--tile`` x ``--tile`` (3: 36 mm, 17 820
beads; a periodic bed tiles without a new pour), ``--grains`` 1 mm glass grains with the Table 2 law and the
capillary + van der Waals bond, settled once; then the same stepped-frequency run (``dem vibrate``'s protocol,
:func:`resusfoam.dem.protocol.run_vibration`, the beds within reach of the grains) from the same rest positions on
1 and on 2 MPI ranks (LIGGGHTS' grid ``processors * * 1``). Reports, per rank count, omega_c with its 95 %
Wilson interval, the grains moved, wall and CPU time (LIGGGHTS processes), whether each omega_c lies inside the
other's interval, how many grains moved in the same ladder step on both (LIGGGHTS on 2 ranks sums the forces in
another order: identical only if the rounding differences never grow), and the speed-up in wall time.
SIGTERM/SIGHUP/Ctrl-C stop the running LIGGGHTS process group.
Usage: scripts/dem_np2.py [--tile 3] [--grains 270] [--amplitude 1e-3] [--gamma-start 12] [--ratio 1.08]
       [--periods 2] [--bed-cache DIR] [--work DIR]
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "lib"))

import numpy as np  # noqa: E402

from resusfoam.dem.beds import default_cache, get_bed  # noqa: E402
from resusfoam.dem.dumps import read_frames  # noqa: E402
from resusfoam.dem.params import BedSpec, Grains, VibrationCase, VibrationProtocol  # noqa: E402
from resusfoam.dem.protocol import critical_frequency, run_vibration, settle_grains  # noqa: E402
from resusfoam.process.groups import children_cpu  # noqa: E402
from resusfoam.signals import install_signal_handlers  # noqa: E402


def main() -> int:
    install_signal_handlers()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=0.012, help="cell side of the bed before tiling, m (default 0.012)")
    ap.add_argument("--tile", type=int, default=3, help="tile the bed N x N (default 3: 9x the beads)")
    ap.add_argument("--grains", type=int, default=270, help="grains (default 270 = 9 x 30)")
    ap.add_argument("--amplitude", type=float, default=1e-3, help="A, m (default 1e-3)")
    ap.add_argument("--gamma-start", type=float, default=12.0, help="Gamma of the first ladder step (default 12)")
    ap.add_argument("--gamma-max", type=float, default=60.0, help="highest Gamma (default 60)")
    ap.add_argument("--ratio", type=float, default=1.08, help="frequency ratio between steps (default 1.08, quick)")
    ap.add_argument("--periods", type=int, default=2, help="periods per step (default 2)")
    ap.add_argument("--seed", type=int, default=1, help="grain placement seed (default 1)")
    ap.add_argument("--np", type=int, nargs="+", default=[1, 2], help="rank counts, the first is the baseline")
    ap.add_argument("--bed-cache", default=None, help="bed cache (default: $RESUSFOAM_DEM_CACHE or ~/.cache/resusfoam/dem)")
    ap.add_argument("--work", default="dem_np2.work", help="work directory (default: ./dem_np2.work)")
    ap.add_argument("--settle-np", type=int, default=1, help="MPI ranks of the one settling (default 1)")
    ap.add_argument("--settle-only", action="store_true",
                    help="settle the grains and save their rest positions (WORK/rest-*.npy, reused by the next call)")
    a = ap.parse_args()
    spec = BedSpec(width=a.width, layers=3)
    case = VibrationCase(bed=spec, grains=Grains(count=a.grains), seed=a.seed,
                         protocol=VibrationProtocol(amplitude=a.amplitude, gamma_start=a.gamma_start,
                                                    gamma_max=a.gamma_max, ratio=a.ratio, periods=a.periods))
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    base = get_bed(spec, Path(a.bed_cache) if a.bed_cache else default_cache(), log=lambda s: print(s, flush=True))
    full = base.tiled(a.tile)
    top = base.trimmed(case.grains.diameter).tiled(a.tile)   # trimming commutes with tiling
    saved = work / f"rest-tile{a.tile}-grains{a.grains}-seed{a.seed}.npy"
    if saved.is_file():
        rest = np.load(saved)
    else:
        rest = settle_grains(work, top, case, a.settle_np)
        np.save(saved, rest)
    if a.settle_only:
        print(f"{a.grains} grains settled on {full.count} beads in {time.monotonic() - t0:.0f} s: {saved}")
        return 0
    print(f"bed {full.count} beads ({full.width * 1e3:g} mm cell), {a.grains} grains settled in "
          f"{time.monotonic() - t0:.0f} s; ladder Gamma {a.gamma_start:g} x {a.ratio:g}^2k, {a.periods} periods",
          flush=True)
    out = {}
    for n in a.np:
        w0, c0 = time.monotonic(), children_cpu()
        r = run_vibration(work / f"np{n}", full, case, n, rest=rest, log=lambda s: print(s, flush=True))
        wall, cpu = time.monotonic() - w0, children_cpu() - c0
        wc, lo, hi, ng, k = critical_frequency([r])
        out[n] = dict(res=r, wc=wc, lo=lo, hi=hi, n=ng, k=k, wall=wall, cpu=cpu)
        print(f"np {n}: omega_c = {wc:.4g} rad/s [{lo:.4g}, {hi:.4g}] (Gamma_c {a.amplitude * wc * wc / 9.81:.3g}), "
              f"{k}/{ng} moved at omega_c, {int(np.sum(r.moved_step >= 0))} in all, {r.steps_run} steps run; "
              f"{wall:.0f} s wall, {cpu:.0f} s CPU", flush=True)
    b = a.np[0]
    for n in a.np[1:]:
        x, y = out[b], out[n]
        inside = (y["lo"] <= x["wc"] <= (y["hi"] if math.isfinite(y["hi"]) else math.inf)) and \
                 (x["lo"] <= y["wc"] <= (x["hi"] if math.isfinite(x["hi"]) else math.inf))
        same = int(np.sum(x["res"].moved_step == y["res"].moved_step))
        fx, fy = (read_frames(work / f"np{m}" / "grains.dump") for m in (b, n))
        k = min(len(fx), len(fy))
        dmax = max(float(np.abs(np.column_stack([p["x"], p["y"], p["z"]]) -
                                np.column_stack([q["x"], q["y"], q["z"]])).max()) for p, q in zip(fx[:k], fy[:k]))
        first = next((p.step for p, q in zip(fx[:k], fy[:k]) if not np.array_equal(p["x"], q["x"])), None)
        print(f"np {n} vs np {b}: {k} common grain dumps (%.10g), largest position difference {dmax:.3g} m, "
              f"first differing dump: {'none' if first is None else f'step {first}'}", flush=True)
        print(f"np {n} vs np {b}: omega_c {y['wc']:.4g} vs {x['wc']:.4g} rad/s, each inside the other's interval: "
              f"{'yes' if inside else 'NO'}; {same}/{len(x['res'].moved_step)} grains moved in the same ladder step; "
              f"speed-up {x['wall'] / y['wall']:.2f}x in wall time (CPU {y['cpu']:.0f} vs {x['cpu']:.0f} s)",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
