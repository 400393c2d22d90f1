"""The fixtures the test files share (their constants and helpers are in support.py).

Run from the repository root after installing the wheel (``cargo xtask python`` does both):
``python -m pytest python/tests``. The CLI binary to compare with is ``RLV_SIM_BIN`` (the tests
that need it are skipped without it).
"""

from __future__ import annotations

import _thread
import signal
import threading
from typing import Callable, Iterator, List

import pytest

import rlvsim
from support import PAPER

# A test run started with SIGINT ignored (a background job of a non-interactive shell, as some CI
# runners start their jobs) has no Python handler for it: a Ctrl-C would reach neither Python nor
# the package, and the tests of Ctrl-C would fail for a reason of the shell's. They get the
# handler an interactive run has.
if signal.getsignal(signal.SIGINT) in (signal.SIG_IGN, signal.SIG_DFL):
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(scope="session")
def paper_run() -> rlvsim.RunResult:
    """The paper's case, run once for the tests that read it."""
    return rlvsim.run(PAPER)


@pytest.fixture
def ctrl_c_after() -> Iterator[Callable[[float], None]]:
    """Arms a Ctrl-C (as the terminal's SIGINT reaches the main thread) `seconds` from now:
    for a call with no point of its own to send it from (`run`), on a run no machine finishes
    by then (support.ENDLESS)."""
    timers: List[threading.Timer] = []

    def arm(seconds: float) -> None:
        t = threading.Timer(seconds, _thread.interrupt_main)
        timers.append(t)
        t.start()

    yield arm
    for t in timers:
        t.cancel()


@pytest.fixture
def alarm_raises() -> Iterator[Callable[[float], None]]:
    """A SIGALRM handler that raises TimeoutError("deadline"), installed for the test; the
    returned function arms the alarm `seconds` from now (or raise SIGALRM at a known point)."""

    def handler(signum: int, frame: object) -> None:
        raise TimeoutError("deadline")

    old = signal.signal(signal.SIGALRM, handler)

    def arm(seconds: float) -> None:
        signal.setitimer(signal.ITIMER_REAL, seconds)

    yield arm
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, old)
