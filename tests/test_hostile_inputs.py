"""Issue 10, item 1: one input layer for every sub-command.

Table-driven (tests/hostile_cases.py, also counted by scripts/hostile_inputs.py): one test function per category,
parametrised over every sub-command's cases. Each bad input must exit 2 with one message naming the option or
the file, print no traceback, and leave nothing in the output directory.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from hostile_cases import CASES, ISSUE_18, REPRODUCTIONS, fill, make_fixtures
from resusfoam import limits, outputs
from resusfoam.commands import args
from resusfoam.foam.syntax import foam_value
from resusfoam.cli import main
from resusfoam.errors import InputError

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _fixed_memory_limit(monkeypatch):
    monkeypatch.setenv("RESUSFOAM_MEMORY_LIMIT", "2GB")  # the size cases must not depend on this machine
    monkeypatch.delenv("RESUSFOAM_DEBUG", raising=False)


def _run(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as exc:  # argparse usage errors
        return int(exc.code)


def _snapshot(d: Path) -> dict[str, bytes]:
    """Every input file under ``d`` (symbolic links as their target name), for the byte-for-byte check."""
    return {str(p.relative_to(d)): (os.readlink(p).encode() if p.is_symlink() else p.read_bytes())
            for p in d.rglob("*") if p.is_file() or p.is_symlink()}


def _check(tmp_path: Path, capsys, argv: list[str], names: list[str] | None) -> None:
    fx = make_fixtures(tmp_path / "in")
    out = tmp_path / "out"
    out.mkdir()
    before = _snapshot(tmp_path / "in")
    capsys.readouterr()
    rc = _run(fill(argv, fx, out))
    cap = capsys.readouterr()
    after = _snapshot(tmp_path / "in")
    changed = sorted(k for k in before if after.get(k) != before[k])
    assert not changed, f"input files changed: {changed}"
    assert "Traceback" not in cap.err + cap.out
    if names is None:
        assert rc == 0, cap.err
        return
    assert rc == 2, cap.err
    err_lines = [ln for ln in cap.err.strip().splitlines() if "error:" in ln]
    assert len(err_lines) == 1, cap.err
    for n in names:
        assert n.lower() in err_lines[0].lower(), (n, cap.err)
    assert ".tmp" not in cap.err
    left = sorted(str(p.relative_to(out)) for p in out.rglob("*"))
    assert not left, f"partial output left: {left}"


def _cases(category: str):
    return [pytest.param(argv, names, id=cid + (" [issue 10]" if cid in REPRODUCTIONS else ""))
            for cat, cid, argv, names in CASES if cat == category]


def test_table_is_large_enough():
    assert len(CASES) - len(REPRODUCTIONS) >= 40
    assert len(ISSUE_18) >= 60
    assert len({c[1] for c in CASES}) == len(CASES)
    commands = {argv[0] for _, _, argv, _ in CASES}
    assert commands >= {"kmc", "rnr", "compare-0d", "vibration", "centrifuge", "collect", "ramp", "set", "run",
                        "compare", "study", "render", "export"}


@pytest.mark.parametrize("argv,names", _cases("file"))
def test_input_files(tmp_path, capsys, argv, names):
    """Binary, undecodable, BOM, directories, missing files, non-numeric or nan cells (row named)."""
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("finite"))
def test_nan_and_inf_refused(tmp_path, capsys, argv, names):
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("size"))
def test_sizes_checked_against_memory(tmp_path, capsys, argv, names):
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("output"))
def test_outputs_checked_before_work(tmp_path, capsys, argv, names):
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("value"))
def test_values_that_would_be_silently_wrong(tmp_path, capsys, argv, names):
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("overwrite"))
def test_no_output_may_be_an_input(tmp_path, capsys, argv, names):
    """Issue 18.1: an output that is an input (same path, hard or symbolic link, ./.. spelling), two outputs on one
    file, or a wrong extension: refused before any work, every input byte for byte as it was."""
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("data"))
def test_calibration_data_checked_for_sense(tmp_path, capsys, argv, names):
    """Issue 18.2: field count, duplicate columns, the same file twice, rising curves, percentages, steps order."""
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("fit"))
def test_fit_record_read_defensively(tmp_path, capsys, argv, names):
    """Issue 18.3: a missing or mistyped key names the key and the file; converged = false refused unless
    --accept-unconverged; a covariance that is not positive definite refuses the band."""
    _check(tmp_path, capsys, argv, names)


@pytest.mark.parametrize("argv,names", _cases("case"))
def test_case_inputs_refused_before_any_change(tmp_path, capsys, argv, names):
    """Issue 18.5-18.7, 17.1: attach's memory check, faceHistoryInterval below deltaT, set's all-or-nothing edits,
    run on unreconstructed processor times or on a case another run holds."""
    _check(tmp_path, capsys, argv, names)


# ----------------------------------------------------------------------------------- the layer's mechanisms
def test_set_leaves_the_dictionary_untouched_on_bad_value(tmp_path, capsys):
    fx = make_fixtures(tmp_path)
    f = Path(fx["case"]) / "constant" / "kinematicCloudProperties"
    before = f.read_bytes()
    assert _run(["set", fx["case"], "constant/kinematicCloudProperties:cloudFunctions/resuspension/seed="]) == 2
    assert f.read_bytes() == before
    assert _run(["set", fx["case"], "constant/kinematicCloudProperties:cloudFunctions/resuspension/seed=7"]) == 0
    assert "seed            7;" in f.read_text()


def test_bom_series_gives_the_same_result_as_plain(tmp_path):
    plain, bom = tmp_path / "p.csv", tmp_path / "b.csv"
    plain.write_text("time,u_tau\n0,0\n10,0.8\n")
    bom.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    outs = []
    for s in (plain, bom):
        o = tmp_path / f"{s.stem}.out.csv"
        assert main(["kmc", "--material", "glass72-table1", "--u-tau-series", str(s), "--particles", "300", "--out", str(o)]) == 0
        outs.append(o.read_bytes())
    assert outs[0] == outs[1]


def test_existing_output_is_replaced_atomically(tmp_path):
    out = tmp_path / "k.csv"
    out.write_text("old content\n")
    assert main(["kmc", "--material", "glass72-table1", "--ramp-rate", "0.05", "--u-tau-max", "1.5", "--particles", "300",
                 "--output-points", "10", "--out", str(out)]) == 0
    assert out.read_text().startswith("time,u_tau,fraction_remaining")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.csv"]


def test_atomic_output_gets_the_mode_of_a_plain_file(tmp_path):
    """mkstemp creates 0600; an output written through atomic_write must be readable as any file the user writes
    (0666 minus the umask: 0644 under the usual 022), e.g. by colleagues on a cluster."""
    import stat

    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    out = outputs.atomic_write("--out", tmp_path / "o.csv", lambda p: p.write_text("a,b\n"))
    assert stat.S_IMODE(os.stat(out).st_mode) == stat.S_IMODE(os.stat(plain).st_mode)


def test_atomic_write_failure_keeps_old_file_and_leaves_no_temporary(tmp_path):
    out = tmp_path / "r.csv"
    out.write_text("old\n")

    def half_then_fail(tmp: Path) -> None:
        tmp.write_text("half")
        raise OSError(28, "No space left on device")

    with pytest.raises(InputError, match=r"--out: cannot write .*r\.csv: No space left on device") as exc:
        outputs.atomic_write("--out", out, half_then_fail)
    assert ".tmp" not in str(exc.value)
    assert out.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]

    def interrupted(tmp: Path) -> None:
        tmp.write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        outputs.atomic_write("--out", out, interrupted)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]


def test_memory_limit_in_message(monkeypatch):
    monkeypatch.setenv("RESUSFOAM_MEMORY_LIMIT", "1MB")
    with pytest.raises(InputError, match=r"--particles: 100000 particles would need about 19.1 MB .* limit of 1 MB"):
        limits.check_size("--particles", 100_000, 200, "particles")
    monkeypatch.delenv("RESUSFOAM_MEMORY_LIMIT")
    limit, why = limits.memory_limit()
    assert limit > 0 and why


@pytest.mark.parametrize("text,ok", [("1e9", 1_000_000_000), ("12", 12), ("1.5", None), ("nan", None), ("x", None)])
def test_integer_type(text, ok):
    if ok is None:
        with pytest.raises(Exception):
            args.integer(text)
    else:
        assert args.integer(text) == ok


@pytest.mark.parametrize("value", ["", "  ", "1;", "(1 2", "1)", '"a', "{a"])
def test_foam_value_refuses(value):
    with pytest.raises(InputError, match="entry"):
        foam_value("entry", value)


def test_every_float_option_of_every_command_refuses_nan(capsys):
    """harden_parser reaches every sub-parser, including commands registered later."""
    from resusfoam.cli import build_parser

    parser = args.harden_parser(build_parser())
    sub = next(a for a in parser._actions if a.choices and isinstance(a.choices, dict))
    n = 0
    for name, sp in sub.choices.items():
        for a in sp._actions:
            assert a.type not in (float, int), (name, a.dest)
            n += a.type is args.finite_float
    assert n > 50


def test_unexpected_error_is_one_line_exit_1_and_debug_shows_traceback(monkeypatch, capsys):
    import resusfoam.commands.zerod as zc

    def boom(args):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(zc, "material_from_args", boom)
    argv = ["kmc", "--material", "glass72-table1", "--ramp-rate", "0.05", "--u-tau-max", "1.5", "--out", "x.csv"]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "kaboom" in err and "--debug" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    with pytest.raises(RuntimeError, match="kaboom"):
        main(["--debug", *argv])


def test_console_script_no_traceback_and_debug(tmp_path):
    bad = tmp_path / "bin.csv"
    bad.write_bytes(bytes(range(256)))
    env = dict(os.environ, PYTHONPATH=str(ROOT / "lib"))
    cmd = [sys.executable, "-m", "resusfoam.cli"]
    args = ["kmc", "--material", "glass72-table1", "--u-tau-series", str(bad), "--out", str(tmp_path / "k.csv")]
    r = subprocess.run(cmd + args, env=env, capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "--u-tau-series" in r.stderr
    r = subprocess.run(cmd + ["--debug"] + args, env=env, capture_output=True, text=True)
    assert r.returncode != 0 and "Traceback" in r.stderr
