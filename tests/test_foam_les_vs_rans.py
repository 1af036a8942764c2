"""cases/channelLESvsRANS (quick mode): LES wall-shear statistics carried into RANS and 0D.

The claim itself ((c) and (d) match (a) within statistical error, (b) does not) is a finding reported in the case's
README and the closing note, not asserted here; what is asserted is that every leg is what it says: the LES writes
its per-face history and wallstats reads it, the RANS legs run with the LES-measured noise and match their own 0D
(same noise, same u*(t)) within 4 sigma, every leg conserves its deposit and releases a real part of it."""
from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from foamtools import ensure_built, foam, fresh_case, read_csv

pytestmark = pytest.mark.foam


def test_les_vs_rans_quick(tmp_path):
    ensure_built()
    case = fresh_case("channelLESvsRANS", tmp_path / "channelLESvsRANS")
    foam("./Allrun --quick", case, timeout=2400)
    noise = json.loads((case / "noise.json").read_text())
    assert 0.05 < noise["aeroCv"] < 1.0
    assert 0 < noise["aeroCorrelationTime"] < 1.0          # [s], the LES's ramp lasts 1 s
    assert 1e-4 < noise["burstCoefficient"] < 0.1
    snippet = (case / "les" / "wallstats.snippet").read_text()
    assert "aeroNoise           lognormal;" in snippet
    legs = {r["leg"]: r for r in csv.DictReader(open(case / "legs.csv"))}
    assert len(legs) == 5
    for name, r in legs.items():
        assert 0.0 < float(r["final_fraction"]) < 0.9, name
        assert math.isfinite(float(r["u10"])), name
    for leg in ("les", "rans_gauss", "rans_les"):
        d = read_csv(case / leg / "resuspension.csv")
        np.testing.assert_array_equal(d["remaining"] + d["released"], d["deposited"])
    # the RANS leg with the LES-measured lognormal noise against the 0D with the same noise on its own u*(t)
    cmp = read_csv(case / "rans_les" / "compare.csv")
    assert np.max(np.abs(cmp["z"])) < 4.0
    assert "aeroNoise lognormal" in (case / "rans_les" / "log.pimpleKinematicParcelFoam").read_text()
