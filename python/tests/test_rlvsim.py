"""The rlvsim package against the rlv-sim command and against itself.

Run from the repository root after installing the wheel (``cargo xtask python`` does both):
``python -m pytest python/tests``. The CLI binary to compare with is ``RLV_SIM_BIN`` (the tests
that need it are skipped without it).
"""

from __future__ import annotations

import _thread
import copy
import json
import math
import os
import pickle
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import rlvsim

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper.ron"
CAMPAIGN = ROOT / "scenarios" / "campaigns" / "paper.ron"
# A short run of the paper's case: 2 s, every check below but the CLI comparison uses it.
SHORT = {"duration_s": 2.0}


def without_wall_time(summary: dict) -> dict:
    s = json.loads(json.dumps(summary))
    s.pop("performance", None)
    return s


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def beta_campaign(tmp_path: Path, name: str, duration_s: float, runs: int) -> Path:
    """A campaign file `name`.ron of `runs` runs of the paper's case shortened or lengthened to
    `duration_s`, its initial β dispersed."""
    text = PAPER.read_text(encoding="utf-8")
    timed = text.replace("duration_s: 40.0", f"duration_s: {duration_s}")
    scenario = write(tmp_path, f"{name}-scenario.ron", timed)
    assert scenario.read_text(encoding="utf-8") != text
    return write(
        tmp_path,
        f"{name}.ron",
        f"""Campaign(
    name: "{name}",
    scenarios: ["{scenario.name}"],
    runs: {runs},
    seed: 1,
    dispersions: [
        (name: "beta0_deg", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
    ],
    requirements: [Completes(name: "no departure")],
)""",
    )


@pytest.fixture(scope="module")
def paper_run() -> rlvsim.RunResult:
    return rlvsim.run(PAPER)


# --- results equal the CLI's ----------------------------------------------------------------


@pytest.mark.skipif(not os.environ.get("RLV_SIM_BIN"), reason="RLV_SIM_BIN (the CLI) not given")
def test_run_equals_the_cli_summary_and_trajectory(tmp_path: Path, paper_run: rlvsim.RunResult) -> None:
    out = tmp_path / "cli"
    subprocess.run(
        [os.environ["RLV_SIM_BIN"], "run", str(PAPER), "--out", str(out)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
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


# --- check ----------------------------------------------------------------------------------


def test_check_gives_the_gain_audit() -> None:
    c = rlvsim.check(PAPER)
    assert c.kind == "scenario" and c.samples == 40_000
    theorems = [a.theorem for a in c.audits]
    assert any("Theorem 1" in t for t in theorems) and any("Theorem 2" in t for t in theorems)
    assert any("Theorem 3" in t for t in theorems)
    for a in c.audits:
        assert a.conditions and a.holds == all(x.holds for x in a.conditions)
        for x in a.conditions:
            assert x.relation in (">", ">=")
            assert x.holds == ((x.lhs > x.rhs) if x.relation == ">" else (x.lhs >= x.rhs))


def test_check_audits_the_gains_an_override_sets() -> None:
    # λ₂ of the outer loop far below (2 B_Ω)^{1/2}: Theorem 2's condition fails, and says so.
    c = rlvsim.check(PAPER, {"controller.outer_reaching.lambda2": 1e-6})
    failing = [x for a in c.audits for x in a.conditions if not x.holds]
    assert failing and not c.holds


def test_check_a_campaign() -> None:
    c = rlvsim.check(CAMPAIGN)
    assert c.kind == "campaign" and c.runs >= 1000
    assert c.designs and c.dispersions and c.requirements
    # Its audits are each design's scenario's, as checking that file gives them.
    for d in c.designs:
        alone = rlvsim.check(d["file"])
        assert [a["theorem"] for a in d["audits"]] == [a.theorem for a in alone.audits]
        assert [a["holds"] for a in d["audits"]] == [a.holds for a in alone.audits]
    assert len(c.audits) == sum(len(d["audits"]) for d in c.designs) > 0


# --- stepping -------------------------------------------------------------------------------


def test_stepping_one_by_one_equals_run_until() -> None:
    a = rlvsim.Simulation(PAPER, record=True)
    b = rlvsim.Simulation(PAPER, record=True)
    for _ in range(1000):
        a.step()
    b.run_until(1.0)
    assert a.sample_index == b.sample_index == 1000 and a.time == b.time == 1.0
    assert a.state == b.state
    assert a.last == b.last
    assert a.summary() == b.summary()
    ta, tb = a.trajectory(), b.trajectory()
    for name in rlvsim.COLUMNS:
        np.testing.assert_array_equal(ta[name], tb[name], err_msg=name)


def test_a_whole_stepped_run_equals_run() -> None:
    ran = rlvsim.run(PAPER, SHORT)
    sim = rlvsim.Simulation(PAPER, SHORT, record=True)
    assert sim.step(10**9) == "finished"
    assert sim.status == "finished" and sim.sample_index == sim.samples == 2000
    assert sim.summary() == without_wall_time(ran.summary) | {"performance": sim.summary()["performance"]}
    stepped = sim.trajectory()
    for name in rlvsim.COLUMNS:
        np.testing.assert_array_equal(stepped[name], ran.trajectory[name], err_msg=name)
    assert sim.step() == "finished"  # nothing more to do


def test_a_summary_before_the_end_is_not_completed() -> None:
    sim = rlvsim.Simulation(PAPER, SHORT)
    sim.run_until(1.0)
    partial = sim.summary()
    assert not partial["completed"] and partial["stop"] is None
    assert partial["samples"] == 1000
    # No settle time is final before the end: each channel's says why it is not given.
    for ch in partial["channels"]:
        assert not isinstance(ch["settle_time_s"], (int, float)), ch["settle_time_s"]
    sim.run_until(2.0)
    done = sim.summary()
    assert done["completed"] and done["samples"] == 2000
    assert any(isinstance(ch["settle_time_s"], (int, float)) for ch in done["channels"])


def test_an_external_controller_repeating_the_builtin_reproduces_it() -> None:
    builtin = rlvsim.Simulation(PAPER, SHORT, record=True)
    external = rlvsim.Simulation(PAPER, SHORT, controller="external", record=True)
    moment = ("roll_moment_cmd_nm", "pitch_moment_cmd_nm", "yaw_moment_cmd_nm")
    while builtin.status == "running":
        builtin.step()
        external.step(u=[builtin.last[m] for m in moment])
        assert external.state == builtin.state, builtin.time
    assert external.status == "finished"
    tb, te = builtin.trajectory(), external.trajectory()
    # The plant, the observer and the applied input are the same bits; only the controller's
    # own outputs (the virtual rate command) are not produced by an external controller.
    for name in rlvsim.COLUMNS:
        if name.startswith(("p_cmd", "q_cmd", "r_cmd", "psi_dot")):
            continue
        np.testing.assert_array_equal(te[name], tb[name], err_msg=name)


def test_state_and_last_are_named() -> None:
    sim = rlvsim.Simulation(PAPER)
    assert sim.last is None and tuple(sim.state) == rlvsim.STATE
    x0 = sim.state
    assert x0["beta"] == pytest.approx(math.radians(28.65))
    sim.step(3)
    last = sim.last
    assert tuple(last) == rlvsim.COLUMNS and last["t_s"] == pytest.approx(0.002)
    assert sim.time == pytest.approx(0.003) and sim.sample_time == 0.001


def test_two_simulations_in_two_threads_equal_two_in_sequence() -> None:
    cases = [SHORT, {**SHORT, "initial.beta_deg": 5.0}]

    def go(overrides: dict) -> dict:
        sim = rlvsim.Simulation(PAPER, overrides)
        sim.run_until(2.0)
        return {"state": sim.state, "summary": sim.summary()}

    sequential = [go(c) for c in cases]
    threaded: list = [None, None]

    def worker(i: int) -> None:
        threaded[i] = go(cases[i])

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert threaded == sequential
    assert sequential[0]["state"] != sequential[1]["state"]


# --- bad input raises, never crashes ----------------------------------------------------------


def test_a_malformed_scenario_is_a_value_error_with_file_line_column(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8").replace("sample_time_s: 0.001", "sample_time_s: -0.001")
    bad = write(tmp_path, "bad.ron", text)
    for call in (rlvsim.run, rlvsim.check, rlvsim.Simulation):
        with pytest.raises(ValueError) as e:
            call(bad)
        message = str(e.value)
        assert "bad.ron:" in message and "sample_time_s" in message
        line = next(i for i, l in enumerate(text.splitlines(), 1) if "sample_time_s" in l)
        assert f"bad.ron:{line}:" in message


@pytest.mark.skipif(not os.environ.get("RLV_SIM_BIN"), reason="RLV_SIM_BIN (the CLI) not given")
def test_the_message_is_the_clis(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8").replace("k1: 80.0", "k1: -80.0", 1)
    bad = write(tmp_path, "negative.ron", text)
    cli = subprocess.run(
        [os.environ["RLV_SIM_BIN"], "check", str(bad)], capture_output=True, text=True
    )
    assert cli.returncode == 2
    with pytest.raises(ValueError) as e:
        rlvsim.check(bad)
    assert cli.stderr.strip() == f"error: {e.value}"


def test_mutated_scenarios_raise_value_errors_or_pass_never_crash(tmp_path: Path) -> None:
    import random

    rng = random.Random(0)
    text = PAPER.read_text(encoding="utf-8")
    alphabet = "()[],:.-+eE0123456789 \n\"abcxyz_NaNinf"
    outcomes = {"valid": 0, "ValueError": 0}
    for i in range(300):
        chars = list(text)
        for _ in range(rng.randint(1, 4)):
            at = rng.randrange(len(chars))
            action = rng.random()
            if action < 0.4:
                chars[at] = rng.choice(alphabet)
            elif action < 0.7:
                del chars[at]
            else:
                chars.insert(at, rng.choice(alphabet))
        path = write(tmp_path, f"m{i}.ron", "".join(chars))
        try:
            rlvsim.check(path)
            outcomes["valid"] += 1
        except ValueError as e:
            assert f"m{i}.ron" in str(e), str(e)
            outcomes["ValueError"] += 1
    assert outcomes["ValueError"] > 100, outcomes


def test_ron_syntax_errors_are_value_errors(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"broken.ron:1:"):
        rlvsim.run(write(tmp_path, "broken.ron", "Scenario(name: "))


def test_a_missing_file_is_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        rlvsim.run(tmp_path / "absent.ron")
    with pytest.raises(FileNotFoundError):
        rlvsim.Simulation(tmp_path / "absent.ron")


@pytest.mark.parametrize(
    "overrides, words",
    [
        ({"initial.no_such_field": 1.0}, "no_such_field"),
        ({"initial.beta_deg..x": 1.0}, "character"),
        ({"sample_time_s": float("nan")}, "sample_time_s"),
        ({"disturbances.inertia_scale[0]": -1.0}, "inertia_scale"),
        ({"name": 3.0}, "name"),
    ],
)
def test_bad_overrides_are_value_errors(overrides: dict, words: str) -> None:
    with pytest.raises(ValueError, match=words):
        rlvsim.run(PAPER, overrides)


@pytest.mark.parametrize("overrides", [{"initial.beta_deg": "1"}, {"initial.beta_deg": True}, [("a", 1.0)]])
def test_overrides_of_the_wrong_type_are_type_errors(overrides: object) -> None:
    with pytest.raises(TypeError):
        rlvsim.run(PAPER, overrides)  # type: ignore[arg-type]


def test_bad_stepping_arguments_are_value_errors() -> None:
    sim = rlvsim.Simulation(PAPER)
    for n in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="n:"):
            sim.step(n)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="u:"):
        sim.step(u=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="t:"):
        sim.run_until(float("nan"))
    ext = rlvsim.Simulation(PAPER, controller="external")
    with pytest.raises(ValueError, match="u:"):
        ext.step()
    with pytest.raises(ValueError, match="u:"):
        ext.step(u=(0.0, float("inf"), 0.0))
    with pytest.raises(ValueError, match="u:"):
        ext.step(u=(0.0, 0.0))
    with pytest.raises(ValueError, match="run_until"):
        ext.run_until(1.0)
    with pytest.raises(ValueError, match="controller"):
        rlvsim.Simulation(PAPER, controller="mine")
    assert sim.sample_index == 0 and ext.sample_index == 0


@pytest.mark.parametrize(
    "u",
    ["123", b"\x01\x02\x03", iter((1.0, 2.0, 3.0)), (1.0, "2", 3.0), 5.0, {5.0: 1, 6.0: 2, 7.0: 3}, {3e5, 1e5, 2e5}],
)
def test_a_moment_command_that_is_not_three_numbers_is_a_type_error(u: object) -> None:
    ext = rlvsim.Simulation(PAPER, controller="external")
    with pytest.raises(TypeError, match="u:"):
        ext.step(u=u)  # type: ignore[arg-type]
    assert ext.sample_index == 0
    assert ext.step(u=np.array([0.0, 0.0, 0.0])) == "running"


def test_other_wrong_types_and_uses() -> None:
    sim = rlvsim.Simulation(PAPER)
    for t in ("5", None, True):
        with pytest.raises(TypeError, match="t:"):
            sim.run_until(t)  # type: ignore[arg-type]
    with pytest.raises(AttributeError):
        sim.controller = "external"  # type: ignore[misc]
    with pytest.raises(ValueError, match="record=True"):
        sim.trajectory()
    assert sim.sample_index == 0


def test_one_simulation_used_from_two_threads_raises_instead_of_racing() -> None:
    sim = rlvsim.Simulation(PAPER)
    seen: list = []
    runner = threading.Thread(target=lambda: seen.append(sim.run_until(40.0)))
    runner.start()
    refused = 0
    while runner.is_alive():
        try:
            sim.step()
        except RuntimeError as e:
            assert "borrow" in str(e), e
            refused += 1
    runner.join()
    # The run in the other thread went to its end undisturbed.
    assert seen == ["finished"] and sim.status == "finished" and refused > 0


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="address-space limit (Linux)")
@pytest.mark.parametrize("call", ["rlvsim.run(p, o, allow_large=True)", "rlvsim.Simulation(p, o, record=True, allow_large=True)"])
def test_a_trajectory_too_large_for_memory_is_a_memory_error(call: str) -> None:
    # In a child process with its address space capped at 1 GiB above what it holds: the
    # trajectory of 90,000 s at 1 ms, every 10th sample (9e6 rows, some 7 GB), cannot be had.
    code = f"""
import resource, rlvsim
with open("/proc/self/statm") as f:
    held = int(f.read().split()[0]) * resource.getpagesize()
resource.setrlimit(resource.RLIMIT_AS, (held + 2**30, resource.RLIM_INFINITY))
p, o = {str(PAPER)!r}, {{"duration_s": 9e4}}
try:
    {call}
except MemoryError as e:
    print("MemoryError:", e)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("MemoryError:") and "log_every" in out.stdout, out.stdout


def test_a_run_that_leaves_the_domain_raises_plant_stopped_with_its_results() -> None:
    # An enormous constant pitch moment from outside: the vehicle pitches out of its domain.
    sim = rlvsim.Simulation(PAPER, controller="external", record=True)
    with pytest.raises(rlvsim.PlantStopped) as e:
        for _ in range(40_000):
            sim.step(u=(0.0, 1e12, 0.0))
    stop = e.value
    assert isinstance(stop, RuntimeError) and stop.kind == "plant" and stop.simulation is sim
    assert stop.sample == sim.sample_index and sim.status == "stopped"
    assert stop.message and str(stop) == stop.message
    summary = sim.summary()
    assert not summary["completed"] and summary["samples"] == stop.sample
    kept = sim.trajectory()["t_s"]
    assert len(kept) > 0 and kept[-1] < stop.t_s
    # It pickles with its reason (to cross a process pool), not with the simulation.
    again = pickle.loads(pickle.dumps(stop))
    assert type(again) is rlvsim.PlantStopped and again.simulation is None
    assert (again.kind, again.sample, again.message) == (stop.kind, stop.sample, stop.message)
    with pytest.raises(rlvsim.PlantStopped):
        sim.step(u=(0.0, 0.0, 0.0))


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


# --- campaign ---------------------------------------------------------------------------------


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


def test_a_results_folder_that_cannot_be_made_is_an_os_error(tmp_path: Path) -> None:
    blocker = write(tmp_path, "a-file", "")
    with pytest.raises(OSError) as e:
        rlvsim.campaign(CAMPAIGN, blocker / "results", runs=1)
    assert not isinstance(e.value, ValueError)


# --- Ctrl-C -----------------------------------------------------------------------------------

# Long enough that the interrupt comes well before the end in any build (400,000 samples).
LONG = {"duration_s": 400.0}


@pytest.fixture
def ctrl_c_after():
    """Arms a Ctrl-C (as the terminal's SIGINT reaches the main thread) `seconds` from now."""
    timers = []

    def arm(seconds: float) -> None:
        t = threading.Timer(seconds, _thread.interrupt_main)
        timers.append(t)
        t.start()

    yield arm
    for t in timers:
        t.cancel()


def test_ctrl_c_stops_a_run_at_a_whole_sample_with_its_results(ctrl_c_after) -> None:
    ctrl_c_after(0.5)
    with pytest.raises(rlvsim.RunInterrupted) as e:
        rlvsim.run(PAPER, LONG, raise_on_stop=False)
    stop = e.value
    assert isinstance(stop, KeyboardInterrupt) and not isinstance(stop, Exception)
    assert stop.kind == "interrupted" and stop.result is not None
    summary = stop.result.summary
    assert not summary["completed"] and 0 < summary["samples"] < 400_000
    rows = stop.result.trajectory["t_s"]
    assert len(rows) > 0 and rows[-1] <= stop.t_s


def test_ctrl_c_stops_stepping_and_the_simulation_goes_on_undisturbed(ctrl_c_after) -> None:
    sim = rlvsim.Simulation(PAPER, LONG)
    ctrl_c_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        sim.run_until(400.0)
    assert sim.status == "running" and 0 < sim.sample_index < 400_000
    # From where it stopped it goes on as if nothing had happened.
    t = sim.time + 0.5
    sim.run_until(t)
    fresh = rlvsim.Simulation(PAPER, LONG)
    fresh.run_until(t)
    assert sim.sample_index == fresh.sample_index and sim.state == fresh.state
    assert sim.summary() == fresh.summary()


def test_ctrl_c_stops_a_campaign_keeping_the_runs_done(tmp_path: Path, ctrl_c_after) -> None:
    pytest.importorskip("pyarrow")
    # Many short runs: the campaign checks for the interrupt between chunks of 32 runs.
    campaign_file = beta_campaign(tmp_path, "many-short", 0.5, 100_000)
    ctrl_c_after(1.0)
    with pytest.raises(rlvsim.CampaignInterrupted) as e:
        rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2)
    result = e.value.result
    assert isinstance(e.value, KeyboardInterrupt) and result is not None
    done = result.manifest["runs_done"]
    assert not result.manifest["complete"] and 0 < done < 100_000 and done % 32 == 0
    assert result.runs.num_rows == done


def test_bad_campaign_arguments() -> None:
    with pytest.raises(ValueError, match="runs"):
        rlvsim.campaign(CAMPAIGN, runs=0)
    with pytest.raises(ValueError, match="jobs"):
        rlvsim.campaign(CAMPAIGN, jobs=-1)
    with pytest.raises(ValueError, match="1025 threads: give at most 1024"):
        rlvsim.campaign(CAMPAIGN, jobs=1025, runs=1)
    with pytest.raises(ValueError, match="jobs: .* more than can be counted"):
        rlvsim.campaign(CAMPAIGN, jobs=10**30, runs=1)
    with pytest.raises(ValueError, match="runs: .*below 2\\*\\*64"):
        rlvsim.campaign(CAMPAIGN, runs=2**64)
    with pytest.raises(ValueError):
        rlvsim.campaign(PAPER, runs=1)


# --- values Python holds that a double or a flag does not -------------------------------------


def test_numbers_that_do_not_fit_are_value_errors_naming_the_field() -> None:
    with pytest.raises(ValueError, match=r"`initial.beta_deg`: .* too large"):
        rlvsim.run(PAPER, {"initial.beta_deg": 10**400})
    # A seed beyond 2**53 would be rounded to another seed, silently.
    with pytest.raises(ValueError, match=r"`devices.seed`: .*2\*\*53"):
        rlvsim.check(PAPER, {"devices.seed": 2**53 + 1})
    rlvsim.check(PAPER, {"devices.seed": 2**53})
    ext = rlvsim.Simulation(PAPER, controller="external")
    with pytest.raises(ValueError, match="u: .*too large"):
        ext.step(u=[10**400, 0, 0])
    assert ext.sample_index == 0


def test_flags_take_true_or_false_only() -> None:
    for call in (
        lambda: rlvsim.run(PAPER, SHORT, trajectory="no"),  # type: ignore[arg-type]
        lambda: rlvsim.run(PAPER, SHORT, raise_on_stop="False"),  # type: ignore[arg-type]
        lambda: rlvsim.check(PAPER, allow_large=1),  # type: ignore[arg-type]
        lambda: rlvsim.Simulation(PAPER, record="yes"),  # type: ignore[arg-type]
    ):
        with pytest.raises(TypeError, match="expected True or False"):
            call()
    assert rlvsim.run(PAPER, SHORT, trajectory=np.bool_(False)).trajectory is None


def test_a_simulation_is_not_copied() -> None:
    sim = rlvsim.Simulation(PAPER)
    for f in (copy.copy, copy.deepcopy):
        with pytest.raises(TypeError, match="cannot be copied"):
            f(sim)
    assert sim.step() == "running" and sim.sample_index == 1


def test_the_output_limit_counts_only_a_kept_trajectory() -> None:
    long = {"duration_s": 3000.0, "log_every": 1}
    with pytest.raises(ValueError, match=r"log_every.*allow_large=True") as e:
        rlvsim.check(PAPER, long)
    assert "--allow-large" not in str(e.value)
    with pytest.raises(ValueError, match="allow_large=True"):
        rlvsim.Simulation(PAPER, long, record=True)
    # Without a trajectory the same run is inside the limits (it is built, not run, here).
    sim = rlvsim.Simulation(PAPER, long, record=False)
    assert sim.sample_index == 0


def test_missing_files_are_file_not_found_naming_the_file(tmp_path: Path) -> None:
    absent = tmp_path / "absent.ron"
    with pytest.raises(FileNotFoundError, match="absent.ron"):
        rlvsim.check(absent)
    with pytest.raises(FileNotFoundError, match="absent.ron"):
        rlvsim.campaign(absent, tmp_path / "out")
    with pytest.raises(ValueError, match="directory"):
        rlvsim.check(tmp_path)
    vehicle = PAPER.read_text(encoding="utf-8").replace(
        "    initial:", '    vehicle: File("gone.vehicle.ron"),\n    initial:', 1
    )
    scenario = write(tmp_path, "s.ron", vehicle)
    with pytest.raises(FileNotFoundError, match="gone.vehicle.ron"):
        rlvsim.run(scenario)


def test_a_folder_of_someone_elses_files_is_not_overwritten(tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "runs.csv").write_text("my,own\n", encoding="utf-8")
    with pytest.raises(ValueError, match="no campaign manifest.json"):
        rlvsim.campaign(CAMPAIGN, mine, runs=1)
    assert (mine / "runs.csv").read_text(encoding="utf-8") == "my,own\n"
    with pytest.raises(ValueError, match="empty path"):
        rlvsim.campaign(CAMPAIGN, "", runs=1)
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "manifest.json").write_text("{}", encoding="utf-8")
    with pytest.raises(ValueError, match="not a campaign manifest"):
        rlvsim.CampaignResult(str(tmp_path / "notes"))


# --- a signal handler of the caller's ---------------------------------------------------------


@pytest.fixture
def alarm_raises():
    """A SIGALRM handler that raises TimeoutError("deadline"), armed `seconds` from now."""

    def handler(signum, frame):
        raise TimeoutError("deadline")

    old = signal.signal(signal.SIGALRM, handler)

    def arm(seconds: float) -> None:
        signal.setitimer(signal.ITIMER_REAL, seconds)

    yield arm
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, old)


def test_a_signal_handlers_exception_reaches_the_caller(tmp_path: Path, alarm_raises) -> None:
    alarm_raises(0.2)
    with pytest.raises(TimeoutError, match="deadline"):
        rlvsim.run(PAPER, LONG)
    campaign_file = beta_campaign(tmp_path, "many-short", 0.5, 100_000)
    alarm_raises(1.0)
    with pytest.raises(TimeoutError, match="deadline"):
        rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2)
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text(encoding="utf-8"))
    assert not manifest["complete"] and 0 < manifest["runs_done"] < 100_000


def test_ctrl_c_once_every_run_has_begun_returns_the_complete_campaign(tmp_path: Path, ctrl_c_after) -> None:
    pytest.importorskip("pyarrow")
    # One chunk (20 runs of 200 s): the interrupt comes while it runs, and stops nothing.
    campaign_file = beta_campaign(tmp_path, "one-chunk", 200.0, 20)
    ctrl_c_after(0.5)
    result = rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2)
    assert result.manifest["complete"] and result.manifest["runs_done"] == 20
    assert result.runs.num_rows == 20


def test_reading_a_simulation_from_a_signal_handler_while_it_steps_says_so() -> None:
    sim = rlvsim.Simulation(PAPER, LONG)
    read: list = []
    old = signal.signal(signal.SIGALRM, lambda *a: read.append(sim.time))
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.2)
        with pytest.raises(RuntimeError, match="in use by another call") as e:
            sim.run_until(400.0)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    assert "borrow" in str(e.value) and read == []
    # The step stopped at a whole chunk; the simulation goes on from there.
    assert sim.status == "running" and 0 < sim.sample_index < 400_000
    assert sim.step() == "running"
