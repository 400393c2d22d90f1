"""rlvsim.reproduction_check on a few scenarios (the whole check, some 25 s, runs once per CI as
`cargo xtask reproduce --check`): the committed data hold, a 1 % change of the disturbances
does not, and a folder that is not a checkout is refused naming what it looked for."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import rlvsim
from support import ROOT, raises


def test_the_paper_case_matches_its_committed_data() -> None:
    assert rlvsim.reproduction_check(ROOT, scenarios=["scenarios/paper.ron"]) == []


def test_a_one_percent_change_of_the_disturbances_is_found() -> None:
    found = rlvsim.reproduction_check(ROOT, scenarios=["scenarios/paper.ron"], perturbation=1.01)
    assert found and all(isinstance(f, rlvsim.Finding) for f in found)
    for what in ("summary.", "trajectory."):
        hits = [f for f in found if f.kind == "data" and f.scenario == "paper" and f.path.startswith(what)]
        assert hits, [str(f) for f in found]
    f = found[0]
    assert str(f) == f.text == f"paper: {f.path}: committed {f.committed}, now {f.now} ({f.rule})"


def test_the_checkout_is_found_from_a_folder_inside_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT / "scenarios" / "realistic")
    assert rlvsim.reproduction_check(scenarios=["scenarios/paper.ron"]) == []


def test_a_folder_that_is_not_a_checkout_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    marker = str(tmp_path / "scenarios" / "paper.ron")
    for scenarios in (None, ["scenarios/paper.ron"]):
        with raises(FileNotFoundError, "reproduce.not_a_checkout", file=marker) as e:
            rlvsim.reproduction_check(tmp_path, scenarios=scenarios)
        assert "scenarios/paper.ron" in str(e.value)
    monkeypatch.chdir(tmp_path)
    with raises(FileNotFoundError, "reproduce.not_a_checkout", file=None) as e:
        rlvsim.reproduction_check()
    assert "scenarios/paper.ron" in str(e.value) and str(tmp_path) in str(e.value)


def test_bad_arguments() -> None:
    with raises(TypeError, "argument.type", "scenarios"):
        rlvsim.reproduction_check(ROOT, scenarios="scenarios/paper.ron")
    with raises(TypeError, "argument.type", "perturbation"):
        rlvsim.reproduction_check(ROOT, scenarios=[], perturbation="1.01")  # type: ignore[arg-type]
    with raises(FileNotFoundError, "reproduce.scenario", file="scenarios/absent.ron"):
        rlvsim.reproduction_check(ROOT, scenarios=["scenarios/absent.ron"])
    with raises(ValueError, "reproduce.perturbation", file="scenarios/paper.ron"):
        rlvsim.reproduction_check(ROOT, scenarios=["scenarios/paper.ron"], perturbation=float("nan"))
    assert rlvsim.reproduction_check(ROOT, scenarios=[]) == []
    assert os.path.isdir(ROOT / "docs" / "data")
