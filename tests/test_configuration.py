"""Issue 16, item 5: the installation root comes from configuration, and the one private foamlib import is pinned
by a test that fails loudly when foamlib changes."""
from __future__ import annotations

import importlib.metadata
from pathlib import Path

import pytest

from resusfoam.errors import InputError
from resusfoam.foam import environment as run   # repo_root lives in foam/environment (foam/run used to re-export it)


def test_repo_root_from_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("RESUSFOAM_ROOT", str(tmp_path))
    assert run.repo_root() == tmp_path


class _Dist:
    def __init__(self, text):
        self.text = text

    def read_text(self, name):
        assert name == "direct_url.json"
        return self.text


def test_repo_root_from_the_installed_distribution(monkeypatch, tmp_path):
    monkeypatch.delenv("RESUSFOAM_ROOT", raising=False)
    # an editable install: the source tree's egg-info (no direct_url.json) may come first, the dist-info after it
    monkeypatch.setattr(importlib.metadata, "distributions",
                        lambda name: [_Dist(None),
                                      _Dist(f'{{"dir_info": {{"editable": true}}, "url": "{tmp_path.as_uri()}"}}')])
    assert run.repo_root() == tmp_path


@pytest.mark.parametrize("text", [None, '{"url": "https://example.org/resusfoam-0.1.tar.gz"}'])
def test_repo_root_is_never_guessed_from_the_source_location(monkeypatch, text):
    monkeypatch.delenv("RESUSFOAM_ROOT", raising=False)
    monkeypatch.setattr(importlib.metadata, "distributions", lambda name: [_Dist(text)])
    with pytest.raises(InputError, match="RESUSFOAM_ROOT"):
        run.repo_root()

    monkeypatch.setattr(importlib.metadata, "distributions", lambda name: [])  # not installed
    with pytest.raises(InputError, match="RESUSFOAM_ROOT"):
        run.repo_root()


def test_the_private_foamlib_serialiser_still_writes_what_dicts_expects():
    """foamlib_dumps is the only use of foamlib's private API: if foamlib moves or changes it, this fails."""
    from foamlib import FoamFile

    from resusfoam.foam.dicts import foamlib_dumps

    nu = FoamFile.Dimensioned(1.5e-5, FoamFile.DimensionSet(length=2, time=-1), "nu")
    assert foamlib_dumps(nu) == "nu [0 2 -1 0 0 0 0] 1.5e-05"
    assert foamlib_dumps(FoamFile.DimensionSet(mass=1, length=-3)) == "[1 -3 0 0 0 0 0]"


def test_the_private_foamlib_import_is_in_one_function_only():
    lib = Path(run.__file__).resolve().parents[1]
    hits = [f"{p.relative_to(lib)}:{n}" for p in lib.rglob("*.py")
            for n, line in enumerate(p.read_text().splitlines(), 1) if line.strip().startswith(("from foamlib._", "import foamlib._"))]
    assert len(hits) == 1 and hits[0].startswith("foam/dicts.py"), hits
