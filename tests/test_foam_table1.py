"""cases/table1 quick mode for real: the three Table 1 materials under one ramp, CFD vs 0D KMC."""
from __future__ import annotations

import csv
import math
import shutil

import pytest

from foamtools import ROOT, foam

pytestmark = pytest.mark.foam


def test_table1_quick(tmp_path):
    case = tmp_path / "table1"
    case.mkdir()
    for f in ("Allrun", "Allclean"):
        shutil.copy2(ROOT / "cases" / "table1" / f, case / f)
    foam("./Allrun --quick", case, timeout=900)
    rows = {r["material"]: r for r in csv.DictReader(open(case / "output" / "results.csv"))}
    assert set(rows) == {"ss70", "glass72", "glass32"} and all(r["status"] == "done" for r in rows.values())
    n_parcels = 300                                   # Allrun --quick
    u50 = {m: float(r["u50_cfd"]) for m, r in rows.items()}

    def tol(r: dict) -> float:
        """4 sigma of u*50 [m/s]: the binomial sigma of the fraction at 0.5 with N parcels over the curve's slope
        between 10 and 90 % removal (0.8 in fraction over u*90 - u*10 of the 0D curve)."""
        return 4 * math.sqrt(0.25 / n_parcels) * (float(r["u90_kmc"]) - float(r["u10_kmc"])) / 0.8

    for m, r in rows.items():
        # CFD vs 0D KMC where the assumptions coincide: u*50 within 4 sigma, |z| bounded at every row
        assert abs(float(r["u50_cfd"]) - float(r["u50_kmc"])) < tol(r), m
        assert float(r["max_abs_z"]) < 4.0, m
        assert math.isfinite(float(r["u90_cfd"]))
    # ordering of Table 1 / Fig. 2: the 32 um glass needs a larger u* than the 70 um particles, beyond both
    # u*50's 4 sigma (with the calibrated spread 1.77 the kinetic curves are closer than the deterministic
    # thresholds 0.222/0.302/1.137 m/s)
    for other in ("glass72", "ss70"):
        assert u50["glass32"] - u50[other] > tol(rows["glass32"]) + tol(rows[other]), other
    assert (case / "table1.png").is_file()
