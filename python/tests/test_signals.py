"""Ctrl-C and the caller's signal handlers: a long call stops at a whole sample, run or chunk
with what it computed, and a handler's exception reaches the caller.

Each signal is sent at a known point of the call: from a campaign's progress callback (after
the 33rd run, the first chunk of 32 written, or after the last run), or once a simulation is
being stepped. `run` has no such point: its signal comes from a timer, on a run that no machine
finishes by then. The campaigns' runs continue on their threads while the callback runs: those
of the second chunk not yet begun (at least 30 of its 32) are abandoned whatever the timing.
"""

from __future__ import annotations

import json
import signal
from pathlib import Path

import pytest

import rlvsim
from support import ENDLESS, LONG, PAPER, beta_campaign, signal_at, signal_once_stepping


def test_ctrl_c_stops_a_run_at_a_whole_sample_with_its_results(ctrl_c_after) -> None:
    ctrl_c_after(0.5)
    with pytest.raises(rlvsim.RunInterrupted) as e:
        rlvsim.run(PAPER, ENDLESS, raise_on_stop=False)
    stop = e.value
    assert isinstance(stop, KeyboardInterrupt) and not isinstance(stop, Exception)
    assert stop.kind == "interrupted" and stop.result is not None
    summary = stop.result.summary
    assert not summary["completed"] and 0 < summary["samples"] < 9_000_000
    rows = stop.result.trajectory["t_s"]
    assert len(rows) > 0 and rows[-1] <= stop.t_s


def test_ctrl_c_stops_stepping_and_the_simulation_goes_on_undisturbed() -> None:
    sim = rlvsim.Simulation(PAPER, LONG)
    with signal_once_stepping(sim, signal.SIGINT), pytest.raises(KeyboardInterrupt):
        sim.run_until(400.0)
    assert sim.status == "running" and 0 < sim.sample_index < 400_000
    # From where it stopped it goes on as if nothing had happened.
    t = sim.time + 0.5
    sim.run_until(t)
    fresh = rlvsim.Simulation(PAPER, LONG)
    fresh.run_until(t)
    assert sim.sample_index == fresh.sample_index and sim.state == fresh.state
    assert sim.summary() == fresh.summary()


def test_ctrl_c_stops_a_campaign_keeping_the_runs_done(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    # Many short runs, written in chunks of 32; the Ctrl-C comes early in the second chunk,
    # whose runs are abandoned.
    campaign_file = beta_campaign(tmp_path, "many-short", 0.5, 1000)
    progress = signal_at(signal.SIGINT, lambda done, total: done == 33)
    with pytest.raises(rlvsim.CampaignInterrupted) as e:
        rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2, progress=progress)
    result = e.value.result
    assert isinstance(e.value, KeyboardInterrupt) and result is not None
    assert progress.sent == [33]
    assert not result.manifest["complete"] and result.manifest["runs_done"] == 32
    assert result.runs.num_rows == 32


def test_a_signal_handlers_exception_reaches_the_caller(tmp_path: Path, alarm_raises) -> None:
    alarm_raises(0.2)
    with pytest.raises(TimeoutError, match="deadline"):
        rlvsim.run(PAPER, ENDLESS, trajectory=False)
    # The alarm raised in the second chunk of runs, the first written.
    campaign_file = beta_campaign(tmp_path, "many-short", 0.5, 1000)
    in_second = signal_at(signal.SIGALRM, lambda done, total: done == 33)
    with pytest.raises(TimeoutError, match="deadline"):
        rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2, progress=in_second)
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text(encoding="utf-8"))
    assert not manifest["complete"] and manifest["runs_done"] == 32


def test_ctrl_c_once_every_run_has_begun_returns_the_complete_campaign(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    # Two chunks; the Ctrl-C comes when the last run is done, before the campaign returns: it
    # stops nothing.
    campaign_file = beta_campaign(tmp_path, "two-chunks", 0.5, 40)
    progress = signal_at(signal.SIGINT, lambda done, total: done == total)
    result = rlvsim.campaign(campaign_file, tmp_path / "out", jobs=2, progress=progress)
    assert progress.sent == [40]
    assert result.manifest["complete"] and result.manifest["runs_done"] == 40
    assert result.runs.num_rows == 40


def test_reading_a_simulation_from_a_signal_handler_while_it_steps_says_so() -> None:
    sim = rlvsim.Simulation(PAPER, LONG)
    read: list = []
    old = signal.signal(signal.SIGALRM, lambda *a: read.append(sim.time))
    try:
        with signal_once_stepping(sim, signal.SIGALRM):
            with pytest.raises(RuntimeError) as e:
                sim.run_until(400.0)
    finally:
        signal.signal(signal.SIGALRM, old)
    assert e.value.kind == "simulation.in_use" and "borrow" in str(e.value) and read == []
    # The step stopped at a whole chunk; the simulation goes on from there.
    assert sim.status == "running" and 0 < sim.sample_index < 400_000
    assert sim.step() == "running"
