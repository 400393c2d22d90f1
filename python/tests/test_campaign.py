"""rlvsim.campaign: the runs table, the same bytes for any thread count, its progress, and the
campaigns and results folders it refuses."""

from __future__ import annotations

from pathlib import Path

import pytest

import rlvsim
from support import CAMPAIGN, PAPER, beta_campaign, raises, write


def test_a_campaign_returns_its_runs_table(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    result = rlvsim.campaign(CAMPAIGN, tmp_path / "c", jobs=2, runs=2)
    runs = result.runs
    designs = result.manifest["designs"]
    assert runs.num_rows == 2 * len(designs)
    assert sorted(set(runs.column("run").to_pylist())) == [0, 1]
    assert result.manifest["runs_done"] == 2
    again = rlvsim.campaign(CAMPAIGN, tmp_path / "d", jobs=1, runs=2)
    assert (tmp_path / "c" / "runs.parquet").read_bytes() == (tmp_path / "d" / "runs.parquet").read_bytes()
    assert again.tallies == result.tallies


def test_progress_is_told_after_each_run(tmp_path: Path) -> None:
    campaign_file = beta_campaign(tmp_path, "three-chunks", 0.2, 70)
    seen = []
    result = rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2, progress=lambda *p: seen.append(p))
    # Each run once, as it is done; the failures are counted per run and per design (none
    # fails here); a callable of any number of arguments is told the design counts too.
    assert seen == [(k, 70, 0, {"paper": 0}) for k in range(1, 71)]
    assert result.manifest["complete"] and result.manifest["runs_done"] == 70


def test_failures_are_counted_per_run_and_per_design(tmp_path: Path) -> None:
    text = (PAPER.read_text(encoding="utf-8")).replace("duration_s: 40.0", "duration_s: 0.3")
    write(tmp_path, "paper.ron", text)
    write(tmp_path, "copy.ron", 'Scenario(base: "paper.ron", name: "copy", observer: None)')
    # Neither design settles within 1 ms: both fail in every run.
    campaign_file = write(
        tmp_path,
        "c.ron",
        """Campaign(
    name: "failing",
    scenarios: ["paper.ron", "copy.ron"],
    runs: 5,
    seed: 1,
    dispersions: [(name: "beta0_deg", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0))],
    requirements: [AtMost(name: "settles at once", metric: "channels.*.settle_time_s", limit: 0.001)],
)""",
    )
    three, four = [], []
    rlvsim.campaign(campaign_file, tmp_path / "a", progress=lambda done, total, failed: three.append((done, failed)))
    rlvsim.campaign(campaign_file, tmp_path / "b", progress=lambda done, total, failed, by: four.append(dict(by)))
    # A run both designs fail is one failed run, and one failure of each design.
    assert three == [(k, k) for k in range(1, 6)]
    assert four[-1] == {"paper": 5, "copy": 5}


def test_an_exception_from_progress_stops_the_campaign_there(tmp_path: Path) -> None:
    campaign_file = beta_campaign(tmp_path, "stopped", 0.2, 100)

    def progress(done: int, total: int, failed: int) -> None:
        if done == 33:
            raise ZeroDivisionError(f"{done} of {total}")

    # Early in the second chunk of 32 runs: the first is written, the second abandoned.
    with pytest.raises(ZeroDivisionError, match="^33 of 100$"):
        rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2, progress=progress)
    manifest = rlvsim.CampaignResult(str(tmp_path / "out")).manifest
    assert not manifest["complete"] and manifest["runs_done"] == 32
    with raises(TypeError, "argument.type", "progress"):
        rlvsim.campaign(campaign_file, tmp_path / "other", progress="every chunk")  # type: ignore[arg-type]


def test_a_results_folder_that_cannot_be_made_is_an_os_error(tmp_path: Path) -> None:
    blocker = write(tmp_path, "a-file", "")
    with raises(OSError, "campaign.io", file=str(blocker / "results")) as e:
        rlvsim.campaign(CAMPAIGN, blocker / "results", runs=1)
    assert not isinstance(e.value, ValueError)


def test_bad_campaign_arguments() -> None:
    with raises(ValueError, "argument.value", "runs"):
        rlvsim.campaign(CAMPAIGN, runs=0)
    with raises(ValueError, "argument.value", "jobs"):
        rlvsim.campaign(CAMPAIGN, jobs=-1)
    with raises(ValueError, "campaign.selection", None) as e:
        rlvsim.campaign(CAMPAIGN, jobs=1025, runs=1)
    assert str(e.value) == "1025 threads: give at most 1024 (one per core is the default)"
    with raises(ValueError, "argument.value", "jobs"):
        rlvsim.campaign(CAMPAIGN, jobs=10**30, runs=1)
    with raises(ValueError, "argument.value", "runs"):
        rlvsim.campaign(CAMPAIGN, runs=2**64)
    # A scenario is not a campaign: where the campaign's text should begin.
    with raises(ValueError, "campaign.parse", file=str(PAPER)) as e:
        rlvsim.campaign(PAPER, runs=1)
    assert e.value.line is not None
    with raises(ValueError, "argument.value", "overrides", file=str(CAMPAIGN)):
        rlvsim.check(CAMPAIGN, {"duration_s": 1.0})


def test_a_campaign_naming_a_malformed_scenario_is_located_in_the_scenario(tmp_path: Path) -> None:
    campaign_file = beta_campaign(tmp_path, "malformed", 1.0, 2)
    scenario = tmp_path / "malformed-scenario.ron"
    write(tmp_path, scenario.name, "Scenario(name: ")
    for call in (rlvsim.check, lambda p: rlvsim.campaign(p, tmp_path / "out")):
        with raises(ValueError, "campaign.scenario_file", "name", file=str(scenario), line=1):
            call(campaign_file)


def test_a_folder_of_someone_elses_files_is_not_overwritten(tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "runs.csv").write_text("my,own\n", encoding="utf-8")
    with raises(ValueError, "campaign.results", file=str(mine)):
        rlvsim.campaign(CAMPAIGN, mine, runs=1)
    assert (mine / "runs.csv").read_text(encoding="utf-8") == "my,own\n"
    with raises(ValueError, "campaign.results", file=""):
        rlvsim.campaign(CAMPAIGN, "", runs=1)
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "manifest.json").write_text("{}", encoding="utf-8")
    with raises(ValueError, "campaign.results", file=str(tmp_path / "notes" / "manifest.json")):
        rlvsim.CampaignResult(str(tmp_path / "notes"))
