"""What the test files share: the shipped scenario files, small files written for a test, the
check of an exception's attributes, and signals sent at a known point of a call."""

from __future__ import annotations

import contextlib
import json
import os
import threading
from pathlib import Path
from typing import Any, Iterator, Optional, Type

import pytest

import rlvsim

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper.ron"
CAMPAIGN = ROOT / "scenarios" / "campaigns" / "paper.ron"
# A short run of the paper's case: 2 s, every check below but the CLI comparison uses it.
SHORT = {"duration_s": 2.0}
# A stepped run long enough that an interrupt comes well before its end (400,000 samples).
LONG = {"duration_s": 400.0}
# A run that no machine finishes before a signal sent a fraction of a second after it starts
# (9 million samples, below the size limits; every 1000th kept).
ENDLESS = {"duration_s": 9000.0, "log_every": 1000}
# What the CLI binary to compare with is (the tests that need it are skipped without it).
CLI = os.environ.get("RLV_SIM_BIN")
needs_cli = pytest.mark.skipif(not CLI, reason="RLV_SIM_BIN (the CLI) not given")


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


_ANY = object()


@contextlib.contextmanager
def raises(
    cls: Type[BaseException], kind: str, field: Any = _ANY, **attributes: Any
) -> Iterator[Any]:
    """`pytest.raises(cls)` that also asserts what failed: the exception's `kind`, its `field`
    when given (`None` included) and any other attribute given (`file`, `line`, `column`)."""
    with pytest.raises(cls) as e:
        yield e
    got = e.value
    assert getattr(got, "kind", None) == kind, (getattr(got, "kind", None), str(got))
    if field is not _ANY:
        attributes["field"] = field
    for name, want in attributes.items():
        assert getattr(got, name) == want, (name, getattr(got, name), str(got))


@contextlib.contextmanager
def signal_once_stepping(sim: rlvsim.Simulation, signum: int) -> Iterator[None]:
    """Sends `signum` to this process, from a thread of its own, once `sim` is being stepped by
    the body (it refuses to be read while a step or run_until holds it): the handler then runs
    in the main thread between two chunks of that call's samples, not before the call began."""
    done = threading.Event()

    def watch() -> None:
        while not done.is_set():
            try:
                sim.sample_index
            except RuntimeError:
                os.kill(os.getpid(), signum)
                return
            done.wait(0.001)

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    try:
        yield
    finally:
        done.set()
        watcher.join()


def signal_at(signum: int, when: Optional[Any] = None) -> Any:
    """A campaign `progress` callback that sends `signum` to this process when `when(done,
    total)` first holds (by default, at the first call: after the first run)."""
    sent = []

    def progress(done: int, total: int, failed: int) -> None:
        assert 0 < done <= total and failed >= 0
        if not sent and (when is None or when(done, total)):
            sent.append(done)
            os.kill(os.getpid(), signum)

    progress.sent = sent  # type: ignore[attr-defined]
    return progress
