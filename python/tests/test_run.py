"""rlvsim.run: its results equal the CLI's, its trajectory is NumPy arrays, its overrides change
the run as an edited file would, and a run that stops raises with what it computed."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import rlvsim
from support import CLI, PAPER, ROOT, SHORT, needs_cli, raises, without_wall_time, write


@needs_cli
def test_run_equals_the_cli_summary_and_trajectory(tmp_path: Path, paper_run: rlvsim.RunResult) -> None:
    out = tmp_path / "cli"
    subprocess.run([CLI, "run", str(PAPER), "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
    cli = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert paper_run.completed
    assert without_wall_time(paper_run.summary) == without_wall_time(cli)
    # The CSV holds the same rows, written in the shortest form that reads back to the bits.
    header, *lines = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()
    assert tuple(header.split(",")) == rlvsim.COLUMNS
    table = np.array([[float(v) for v in line.split(",")] for line in lines])
    assert table.shape == (len(paper_run.trajectory["t_s"]), len(rlvsim.COLUMNS))
    for j, name in enumerate(rlvsim.COLUMNS):
        np.testing.assert_array_equal(paper_run.trajectory[name], table[:, j], err_msg=name)


def test_the_paper_run_tracks_and_hands_over_arrays(paper_run: rlvsim.RunResult) -> None:
    t = paper_run.trajectory
    assert set(t) == set(rlvsim.COLUMNS)
    assert all(isinstance(a, np.ndarray) and a.dtype == np.float64 for a in t.values())
    assert t["t_s"][0] == 0.0 and t["t_s"][-1] == pytest.approx(39.99)
    assert paper_run.summary["samples"] == 40_000
    # The paper's Fig. 2 claim, as the summary measures it: the errors settle in the band.
    for channel in paper_run.summary["channels"]:
        assert channel["settle_time_s"] is not None, channel["name"]
        assert channel["rms_error_deg"] < 0.05, channel["name"]
    assert rlvsim.UNITS["alpha_rad"] == "rad" and rlvsim.UNITS["qbar_pa"] == "Pa"


def test_to_pandas_and_to_arrow(paper_run: rlvsim.RunResult) -> None:
    pa = pytest.importorskip("pyarrow")
    table = paper_run.to_arrow()
    assert table.num_rows == len(paper_run.trajectory["t_s"])
    assert table.schema.field("alpha_rad").metadata == {b"unit": b"rad"}
    np.testing.assert_array_equal(table.column("mu_rad").to_numpy(), paper_run.trajectory["mu_rad"])
    assert isinstance(table, pa.Table)
    pd = pytest.importorskip("pandas")
    frame = paper_run.to_pandas()
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == list(rlvsim.COLUMNS)


def test_overrides_change_the_run_as_the_file_would(tmp_path: Path) -> None:
    edited = PAPER.read_text(encoding="utf-8").replace("duration_s: 40.0", "duration_s: 2.0")
    assert edited != PAPER.read_text(encoding="utf-8")
    from_file = rlvsim.run(write(tmp_path, "short.ron", edited))
    from_override = rlvsim.run(PAPER, SHORT)
    assert without_wall_time(from_file.summary) == without_wall_time(from_override.summary)
    other = rlvsim.run(PAPER, {**SHORT, "initial.beta_deg": 10.0})
    assert other.trajectory["beta_rad"][0] == pytest.approx(math.radians(10.0))
    assert other.trajectory["beta_rad"][0] != from_override.trajectory["beta_rad"][0]


def test_a_value_as_text_sets_any_field_as_the_file_would(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8")
    edited = text.replace("duration_s: 40.0", "duration_s: 2.0").replace(
        "derivative: Corrected", "derivative: AsPrinted"
    )
    assert edited.count("AsPrinted") == 1
    from_file = rlvsim.run(write(tmp_path, "printed.ron", edited), trajectory=False)
    from_text = rlvsim.run(
        PAPER, {**SHORT, "controller.derivative": "AsPrinted"}, trajectory=False
    )
    assert without_wall_time(from_file.summary) == without_wall_time(from_text.summary)
    # A layer over the paper's case, and its settings on the command line's terms.
    layer = write(tmp_path, "paper.ron", text)
    smc = write(
        tmp_path,
        "smc.ron",
        '(base: "paper.ron", name: "smc", observer: None, filter: FirstOrder(tau_s: 0.02),'
        " controller: ConventionalSmc(outer: (k: 2.0, rho: 0.02, phi: 0.01),"
        " inner: (k: 30.0, rho: 8.0, phi: 0.02)))",
    )
    from_layer = rlvsim.run(smc, SHORT, trajectory=False)
    switched = rlvsim.run(
        layer,
        {
            **SHORT,
            "name": '"smc"',
            "observer": "None",
            "filter": "FirstOrder(tau_s: 0.02)",
            "controller": "ConventionalSmc(outer: (k: 2.0, rho: 0.02, phi: 0.01),"
            " inner: (k: 30.0, rho: 8.0, phi: 0.02))",
        },
        trajectory=False,
    )
    assert without_wall_time(from_layer.summary) == without_wall_time(switched.summary)
    with raises(ValueError, "override.refused", "controller.SuperTwisting.derivative"):
        rlvsim.run(PAPER, {"controller.derivative": "Printed"})
    with raises(TypeError, "argument.type", "initial.beta_deg"):
        rlvsim.run(PAPER, {"initial.beta_deg": [1.0]})


def test_a_run_without_a_trajectory_has_none_to_give() -> None:
    bare = rlvsim.run(PAPER, SHORT, trajectory=np.bool_(False))
    assert bare.trajectory is None and bare.completed
    with raises(ValueError, "argument.no_trajectory", "trajectory"):
        bare.to_pandas()


def test_run_raises_the_stop_with_the_run_up_to_it() -> None:
    # The proposed design with rate-limited surfaces leaves the model's domain
    # (docs/reproduction.md, "Surface mode with rate-limited surfaces").
    departing = ROOT / "scenarios" / "realistic" / "surfaces.ron"
    try:
        result = rlvsim.run(departing)
    except rlvsim.RunStopped as e:
        assert e.result is not None and not e.result.completed
        assert len(e.result.trajectory["t_s"]) > 0
        # The exception's class is its typed reason.
        assert type(e) is {"plant": rlvsim.PlantStopped, "control": rlvsim.ControlStopped}[e.kind]
        assert e.stage and e.t_s > 0 and str(e) == e.message
        kept = rlvsim.run(departing, raise_on_stop=False)
        assert without_wall_time(kept.summary) == without_wall_time(e.result.summary)
    else:  # pragma: no cover - the case must depart for this test to mean something
        pytest.fail(f"the departing case completed: {result.summary['channels']}")


def test_a_scenario_dict_runs_as_its_file() -> None:
    d = rlvsim.scenario_dict(PAPER)
    assert d["name"] == "paper" and d["commands"]["Sine"]["period_s"] == 20.0
    assert d["observer"]["Ftsmdo"]["attitude"]["discretization"] == "Implicit"
    d["duration_s"] = 2.0
    from_dict = rlvsim.run(d)
    from_file = rlvsim.run(PAPER, SHORT)
    assert without_wall_time(from_dict.summary) == without_wall_time(from_file.summary)
    assert np.array_equal(from_dict.trajectory["beta_rad"], from_file.trajectory["beta_rad"])
    # A dict over a base, with only what changes (relative to the current folder).
    layered = {"base": os.path.relpath(PAPER), "duration_s": 2.0, "commands": {"Sine": {"mean_deg": [5.0, 0.0, -5.0], "amplitude_deg": [1.0, 1.0, 2.0], "period_s": 10.0}}}
    moved = rlvsim.run(layered)
    assert moved.summary["channels"] != from_file.summary["channels"]
    assert without_wall_time(rlvsim.run(PAPER, {"duration_s": 2.0, "commands": "Sine(mean_deg: (5.0, 0.0, -5.0), amplitude_deg: (1.0, 1.0, 2.0), period_s: 10.0)"}).summary) == without_wall_time(moved.summary)
    assert rlvsim.check(layered).kind == "scenario"
    assert rlvsim.Simulation(layered).sample_index == 0


def test_a_scenario_dict_the_schema_refuses_names_the_field() -> None:
    d = rlvsim.scenario_dict(PAPER)
    d["commands"]["Sine"]["period_s"] = "twenty"
    with raises(ValueError, "scenario.dict", "commands.Sine.period_s") as e:
        rlvsim.run(d)
    assert "<dict>: field `commands.Sine.period_s`" in str(e.value)
    with raises(ValueError, "argument.value", "scenario"):
        rlvsim.run({"base": str(PAPER), "duration_s": float("nan")})
    with raises(ValueError, "scenario.dict", "base"):
        rlvsim.run({"base": 3})
    with raises(FileNotFoundError, "scenario.io"):
        rlvsim.run({"base": "no-such-scenario.ron"})


def test_a_scenario_dict_over_a_base_elsewhere_keeps_no_relative_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "cmd.csv").write_text("t_s,alpha_deg,beta_deg,bank_deg\n0,5,0,-5\n40,5,0,-5\n", encoding="utf-8")
    (sub / "b.ron").write_text(f'Scenario(base: "{PAPER}", name: "b", commands: TableFile(file: "cmd.csv"))', encoding="utf-8")
    # From another folder, the base's commands file would be read from that folder.
    monkeypatch.chdir(tmp_path)
    with raises(ValueError, "scenario.dict", "base") as e:
        rlvsim.run({"base": "sub/b.ron", "duration_s": 0.5})
    assert "cmd.csv" in str(e.value)
    # Beside the base it is the base's file.
    monkeypatch.chdir(sub)
    assert rlvsim.run({"base": "b.ron", "duration_s": 0.5}).completed
