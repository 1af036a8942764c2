"""Grain settling (resusfoam.dem.protocol.settle_grains): a grain that is still moving after the settling rounds
is placed again at a new random position instead of failing the whole run (cases/spinningBed's full mode stopped
at its third seed on "grains did not settle in 4 x 0.05 s: largest speed 0.00375 m/s").

LIGGGHTS is replaced by a stand-in that reads the grains' positions from the deck's data file and reports one
grain as still rocking (3.75 mm/s) for as long as it sits where it was first placed; every other grain at rest."""
from __future__ import annotations

import numpy as np
import pytest

from resusfoam.dem import protocol, run as dem_run
from resusfoam.dem.beds import monolayer
from resusfoam.dem.deck import GRAIN_TYPE
from resusfoam.dem.params import BedSpec, Grains, VibrationCase
from resusfoam.errors import RunFailure


def _fake_liggghts(monkeypatch, rocking: int, forever: bool = False) -> dict:
    seen: dict = {"runs": 0, "first": None}

    def write_data(path, box, types, diam, rho, pos):
        seen["grains"] = np.asarray(pos)[np.asarray(types) == GRAIN_TYPE].copy()
        if seen["first"] is None:
            seen["first"] = seen["grains"].copy()

    def run_deck(deck, workdir, name, np_ranks=1):
        seen["runs"] += 1
        seen.setdefault("names", []).append(name)

    def read_last(path):
        g = seen["grains"]
        v = np.zeros(len(g))
        if forever or np.allclose(g[rocking], seen["first"][rocking]):
            v[rocking] = 3.75e-3
        return {"x": g[:, 0], "y": g[:, 1], "z": g[:, 2], "vx": v, "vy": 0 * v, "vz": 0 * v}

    monkeypatch.setattr(protocol, "write_data", write_data)
    monkeypatch.setattr(protocol, "read_last", read_last)
    monkeypatch.setattr(dem_run, "run_deck", run_deck)
    return seen


def _bed_and_case():
    bed = monolayer(BedSpec(kind="monolayer", bead_diameter=1e-3, coverage=0.5, width=8e-3, seed=4))
    return bed, VibrationCase(bed=bed.spec, grains=Grains(count=5), seed=3)


def test_a_grain_that_keeps_rocking_is_placed_again_and_the_others_keep_their_rest(tmp_path, monkeypatch):
    bed, case = _bed_and_case()
    seen = _fake_liggghts(monkeypatch, rocking=2)
    lines: list[str] = []
    rest = protocol.settle_grains(tmp_path, bed, case, rounds=4, log=lines.append)
    first = seen["first"]
    # 4 rounds at the first positions, then one round after the re-placement; the log names are all distinct
    assert seen["runs"] == 5 and len(set(seen["names"])) == 5
    assert len(lines) == 1 and "1 grain(s) still moving after 4 settling rounds" in lines[0]
    moved = np.any(rest != first, axis=1)
    assert moved.tolist() == [False, False, True, False, False]
    # the new position is on the bed (inside the cell, at the resting height of that spot)
    x, y, z = rest[2]
    assert 0 <= x < bed.width and 0 <= y < bed.width
    assert z == pytest.approx(float(bed.resting_height(np.array([[x, y]]), case.grains.diameter)[0]) + 2e-6)
    # deterministic: the same seed gives the same rest positions
    seen2 = _fake_liggghts(monkeypatch, rocking=2)
    assert np.array_equal(protocol.settle_grains(tmp_path, bed, case, rounds=4), rest)
    assert seen2["runs"] == 5


def test_settling_within_the_rounds_is_unchanged_by_the_replacement(tmp_path, monkeypatch):
    """No grain moving after round 1: one run, the first positions returned (the runs measured before the
    re-placement existed settled within 4 rounds, so their rest positions are the same)."""
    bed, case = _bed_and_case()
    seen = _fake_liggghts(monkeypatch, rocking=0)
    seen["first"] = np.full((5, 3), -1.0)   # grain 0 never counts as "at its first place": nothing rocks
    rest = protocol.settle_grains(tmp_path, bed, case)
    assert seen["runs"] == 1
    xy = np.random.default_rng([case.seed, 7]).uniform(0.0, bed.width, size=(5, 2))
    assert np.allclose(rest[:, :2], xy)


def test_a_grain_that_never_rests_still_fails_with_the_entry_to_raise(tmp_path, monkeypatch):
    bed, case = _bed_and_case()
    seen = _fake_liggghts(monkeypatch, rocking=1, forever=True)
    with pytest.raises(RunFailure, match=r"did not settle in 8 rounds .* 1 re-placements .*settle_time"):
        protocol.settle_grains(tmp_path, bed, case, rounds=4, replacements=1)
    assert seen["runs"] == 8
