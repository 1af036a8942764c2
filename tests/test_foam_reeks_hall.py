"""cases/reeksHall2001 end to end (quick mode): the two fits on the measured runs, the table, the RANS channel with
the fitted KMC parameters under the step protocol, CFD vs the 0D driven by its own u*(t), and the overlay."""
from __future__ import annotations

import csv
import numpy as np
import pytest

from foamtools import ROOT, ensure_built, foam, fresh_case

pytestmark = pytest.mark.foam


def test_reeks_hall_validation_case_quick(tmp_path):
    ensure_built()
    case = fresh_case("reeksHall2001", tmp_path / "reeksHall2001")
    channel = ROOT / "cases" / "channelRANS"
    before = {p: p.read_bytes() for p in channel.rglob("*") if p.is_file()}
    out = foam("./Allrun --quick", case, timeout=1500).stdout
    after = {p: p.read_bytes() for p in channel.rglob("*") if p.is_file()}
    assert before == after, "the CFD runs in the scratch folder cfd/: cases/channelRANS stays as it is"
    # the fits converged from every start to the same optimum, and name their intervals
    for model in ("kmc", "rnr"):
        text = (case / f"fit_{model}.toml").read_text()
        assert "converged = true" in text and "lower95" in text
        assert (case / f"fit_{model}.png").stat().st_size > 10_000
    rows = list(csv.DictReader(open(case / "table.csv")))
    assert [r["source"] for r in rows] == ["data run20", "data run7", "data run8", "KMC fit", "RNR fit"]
    for r in rows:   # u* at 10/50/90 % removal is ordered and within the measured range
        u = [float(r[k]) for k in ("u10", "u50", "u90")]
        assert 0.1 < u[0] < u[1] < u[2] < 5.5, r
    # CFD vs 0D KMC on the CFD's own u*(t): within 4 sigma at every row
    cmp = np.genfromtxt(case / "cfd" / "compare.csv", delimiter=",", names=True)
    assert cmp.size > 50 and np.max(np.abs(cmp["z"])) < 4.0
    assert cmp["fraction_cfd"][-1] < 0.9, "the steps must release a real part of the deposit"
    assert (case / "reeksHall2001.png").stat().st_size > 10_000
    assert "max |z|" in out
