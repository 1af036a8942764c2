"""u*(t) drives: ramp, CSV histories, validation."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from resusfoam.errors import InputError
from resusfoam.zerod.drive import Drive


def test_ramp_is_linear_up_to_the_maximum() -> None:
    d = Drive.ramp(0.02, 1.5, u_tau_start=0.1)
    assert d.start == 0.0 and d.end == pytest.approx(70.0)
    t = np.linspace(0, 70, 11)
    np.testing.assert_allclose(d.u_tau_at(t), 0.1 + 0.02 * t, rtol=1e-14)
    assert d.is_nondecreasing()


def test_series_from_csv_interpolates_linearly(tmp_path: Path) -> None:
    f = tmp_path / "u.csv"
    f.write_text("time,u_tau,other\n0,0,x\n1,0.5,y\n3,0.1,z\n")
    d = Drive.from_csv(f)
    np.testing.assert_allclose(d.u_tau_at([0.5, 2.0, 3.0]), [0.25, 0.3, 0.1])
    assert not d.is_nondecreasing()
    g = d.grid(5)
    assert {0.0, 1.0, 3.0} <= set(g.tolist()) and np.all(np.diff(g) > 0)


def test_column_order_does_not_matter(tmp_path: Path) -> None:
    f = tmp_path / "u.csv"
    f.write_text("u_tau,time\n0.2,0\n0.4,2\n")
    np.testing.assert_allclose(Drive.from_csv(f).u_tau_at(1.0), 0.3)


@pytest.mark.parametrize(
    "text,match",
    [
        ("time,u_tau\n0,0.1\n1,0.2\n1,0.3\n", "strictly increasing"),
        ("time,u_tau\n0,0.1\n2,0.2\n1,0.3\n", "strictly increasing"),
        ("time,utau\n0,0.1\n1,0.2\n", "missing column"),
        ("t,u_tau\n0,0.1\n1,0.2\n", "missing column"),
        ("time,u_tau\n0,0.1\n", "at least 2"),
        ("time,u_tau\n0,0.1\n1,-0.2\n", ">= 0"),
        ("time,u_tau\n0,0.1\n1,abc\n", "cannot read"),
        ("", "empty"),
    ],
)
def test_bad_series_names_the_option(tmp_path: Path, text: str, match: str) -> None:
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(InputError, match=match) as exc:
        Drive.from_csv(f)
    assert exc.value.parameter == "path"


def test_missing_file() -> None:
    with pytest.raises(InputError, match="no such file"):
        Drive.from_csv("/nonexistent/u.csv")


@pytest.mark.parametrize(
    "args,option",
    [((0.0, 1.0), "ramp_rate"), ((-1.0, 1.0), "ramp_rate"), ((0.1, 0.0), "u_tau_max"),
     ((0.1, 0.5, 0.6), "u_tau_max"), ((0.1, 1.0, -0.1), "u_tau_start")],
)
def test_bad_ramp(args: tuple[float, ...], option: str) -> None:
    with pytest.raises(InputError) as exc:
        Drive.ramp(*args)
    assert exc.value.parameter == option
