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
