"""Every case's ``Allrun --help`` works from any directory and prints the usage header of the script.

Before this test, ``sed -n ... "$0"`` ran after ``cd "${0%/*}"``, so ``cases/X/Allrun --help`` from the repository
root printed nothing and failed (the relative ``$0`` no longer named the script).
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ALLRUNS = sorted(p for p in (ROOT / "cases").glob("*/Allrun"))


@pytest.mark.parametrize("script", ALLRUNS, ids=[p.parent.name for p in ALLRUNS])
@pytest.mark.parametrize("where", ["root", "elsewhere", "inside"])
def test_allrun_help_from_any_directory(script: Path, where: str, tmp_path: Path) -> None:
    # from the repository root (a relative path), from another directory (an absolute path), and from the case's
    # own folder as `bash Allrun` (no slash in $0: `cd "${0%/*}"` failed there, `cd "$(dirname "$0")"` does not)
    cwd = {"root": ROOT, "elsewhere": tmp_path, "inside": script.parent}[where]
    arg = {"root": str(script.relative_to(ROOT)), "elsewhere": str(script), "inside": script.name}[where]
    done = subprocess.run(["bash", arg, "--help"], cwd=cwd, capture_output=True, text=True, timeout=30)
    assert done.returncode == 0, done.stderr
    header = script.read_text().splitlines()[1]          # the line after the shebang: "# cases/X: ..."
    assert header.lstrip("# ").split(":")[0] in done.stdout
    assert "--" in done.stdout                              # at least one option is explained


def test_every_case_has_allrun_and_allclean() -> None:
    for case in (ROOT / "cases").iterdir():
        if case.is_dir():
            assert (case / "Allrun").is_file() and (case / "Allclean").is_file(), case.name


def test_study_example_allrun_hands_its_options_to_resusfoam_study(tmp_path: Path) -> None:
    """cases/study-example/Allrun runs ``resusfoam study study.toml`` in its folder with the given options."""
    fake = tmp_path / "resusfoam"
    fake.write_text('#!/usr/bin/env bash\necho "$PWD" "$@"\n')
    fake.chmod(0o755)
    script = ROOT / "cases" / "study-example" / "Allrun"
    env = {"PATH": "/usr/bin:/bin", "RESUSFOAM": str(fake)}
    done = subprocess.run(["bash", str(script), "--executor", "slurm", "--jobs", "3"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(script.parent), "study", "study.toml", "--executor", "slurm", "--jobs", "3"]
    bad = subprocess.run(["bash", str(script), "--jobs"], env=env, capture_output=True, text=True, timeout=30)
    assert bad.returncode == 2 and "--jobs needs a value" in bad.stderr


ALLCLEANS = sorted(p for p in (ROOT / "cases").glob("*/Allclean"))


@pytest.mark.parametrize("script", ALLCLEANS, ids=[p.parent.name for p in ALLCLEANS])
def test_allclean_help_and_bad_option_delete_nothing(script: Path, tmp_path: Path) -> None:
    """``Allclean --help`` used to ignore its argument and delete every result (output/, the plots, the logs): it
    now prints what the script removes and exits 0, an unknown option exits 2, and in both cases every file is kept
    (checked on a copy of the script beside the files it would remove)."""
    case = tmp_path / script.parent.name
    case.mkdir()
    (case / "Allclean").write_text(script.read_text())
    made = [case / "output" / "results.csv", case / "log.blockMesh", case / "fig7.png", case / "omega.png",
            case / "run" / "keep", case / "resuspension.csv", case / "1" / "U"]
    for f in made:
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text("a result\n")
    done = subprocess.run(["bash", "Allclean", "--help"], cwd=case, capture_output=True, text=True, timeout=30)
    assert done.returncode == 0 and "Usage: ./Allclean" in done.stdout, done.stdout + done.stderr
    assert script.read_text().splitlines()[1] in done.stdout          # the header says what it removes
    bad = subprocess.run(["bash", str(case / "Allclean"), "--force"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=30)
    assert bad.returncode == 2 and "unknown option --force" in bad.stderr, bad.stderr
    assert all(f.is_file() for f in made)


@pytest.mark.parametrize("case, option", [("vibratingBed", "--np"), ("vibratingBed", "--jobs"), ("spinningBed", "--np")])
def test_dem_allrun_option_without_value(case: str, option: str, tmp_path: Path) -> None:
    """``Allrun --np`` (no value) said "$2: unbound variable" with exit 1; now one line naming the option, exit 2,
    before anything is made."""
    script = ROOT / "cases" / case / "Allrun"
    done = subprocess.run(["bash", str(script), option], cwd=tmp_path, capture_output=True, text=True, timeout=30,
                          env={"PATH": "/usr/bin:/bin", "RESUSFOAM": "/bin/false"})
    assert done.returncode == 2 and done.stderr.strip() == f"Allrun: {option} needs a value (see --help)", done.stderr


@pytest.mark.parametrize("case, full, quick", [
    ("spinningBed", ["output/omega-full.csv", "output/omega-dry.csv", "output/omega-bond.csv"], "output/omega.csv"),
    ("vibratingBed", ["output/fig7-full.csv"], "output/fig7.csv"),
])
def test_dem_full_mode_keeps_finished_steps_and_quick_mode_writes_its_own_files(case: str, full: list[str],
                                                                                quick: str, tmp_path: Path) -> None:
    """The DEM cases' full mode: a rerun (e.g. after an interrupted Figs. 8/9 study) keeps each step whose CSV
    exists instead of running it again, and the quick mode never writes over the full mode's results (both wrote
    output/fig7.csv / omega.csv before). A stand-in ``resusfoam`` logs its arguments and writes its --out file."""
    d = tmp_path / case
    d.mkdir()
    (d / "Allrun").write_text((ROOT / "cases" / case / "Allrun").read_text())
    calls = tmp_path / "calls.log"
    fake = tmp_path / "resusfoam"
    fake.write_text('#!/usr/bin/env bash\necho "$@" >> "$CALLS"\n'
                    'while [ $# -gt 0 ]; do [ "$1" = --out ] && { mkdir -p "$(dirname "$2")"; echo "x,y" > "$2"; }; '
                    'shift; done\nexit 0\n')
    fake.chmod(0o755)
    env = {"PATH": "/usr/bin:/bin", "RESUSFOAM": str(fake), "CALLS": str(calls)}

    def run(*opts: str) -> tuple[str, list[str]]:
        calls.write_text("")
        done = subprocess.run(["bash", "Allrun", *opts], cwd=d, env=env, capture_output=True, text=True, timeout=30)
        assert done.returncode == 0, done.stderr
        return done.stdout, [ln for ln in calls.read_text().splitlines() if ln]

    out, made = run()
    steps = [c for c in made if c.startswith("dem ")]
    assert len(steps) == len(full) and all((d / f).is_file() for f in full)
    assert all(f"--out {f}" in c for f, c in zip(full, steps))
    out, made = run()
    assert [c for c in made if c.startswith("dem ")] == []           # every finished step kept
    assert out.count("exists") == len(full)
    (d / full[-1]).unlink()                                          # the last step removed: only it runs again
    out, made = run()
    assert [c.split("--out ")[1].split()[0] for c in made if c.startswith("dem ")] == [full[-1]]
    before = {f: (d / f).read_text() for f in full}
    out, made = run("--quick")
    assert len(made) == 1 and f"--out {quick}" in made[0] and (d / quick).is_file()
    assert {f: (d / f).read_text() for f in full} == before
