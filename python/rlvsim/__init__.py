"""rlvsim: the reentry attitude simulation of the aeroservoelastic RLV, from Python.

The closed loop of Yang, Mao, Dou, Zong & Yang (IJCAS 2022) and its baselines, run by the Rust
engine of the ``rlv-sim`` workspace on the same RON scenario files as the ``rlv-sim`` command:

- :func:`check` validates a scenario (or a campaign) and returns the gain audit of Theorems 1–4;
- :func:`run` runs a scenario, with overrides by field path, and returns its summary and its
  trajectory as NumPy arrays;
- :class:`Simulation` steps a scenario's closed loop sample by sample, with the built-in
  controller or with moment commands from Python (``controller="external"``);
- :func:`campaign` runs a Monte Carlo campaign and returns its runs table, some designs flown by
  controllers written in Python if asked;
- :func:`scenario_dict` reads a scenario file as a dict, which :func:`run`, :func:`check` and
  :class:`Simulation` take in place of a file (edited, or written from scratch with a ``base``);
- :func:`reproduction_check` reruns the reproduction of the paper's Section 4 (or a few of its
  scenarios) and lists how it differs from what the checkout commits.

Units: SI and radians throughout; every trajectory column carries its unit in its name
(``alpha_rad``, ``qbar_pa``) and :data:`UNITS` gives it in full. Bad input raises
``ValueError`` (``FileNotFoundError`` for a missing file) with the CLI's message, and what failed
as attributes: ``kind`` (``"scenario.parse"``, ``"override.unknown_field"``, …), ``file``,
``field``, ``line``, ``column`` (see :mod:`rlvsim._errors`). A run that stops early raises a
:class:`RunStopped` subclass carrying what was computed up to the stop.
Long calls release the GIL and stay interruptible: Ctrl-C stops them at a whole sample (or run)
and raises a ``KeyboardInterrupt`` (:class:`RunInterrupted`, :class:`CampaignInterrupted`)
carrying what was computed.
"""

from __future__ import annotations

from . import _native
from ._campaign import CampaignResult, campaign
from ._check import Audit, CheckResult, Condition, check
from ._common import COLUMNS, STATE, UNITS, Overrides, PathLike, ScenarioLike, scenario_dict  # noqa: F401 (the aliases)
from ._errors import (
    CampaignInterrupted,
    ControlStopped,
    PlantStopped,
    RecordingStopped,
    RunInterrupted,
    RunStopped,
)
from ._reproduction import Finding, reproduction_check
from ._run import RunResult, run
from ._simulation import Simulation

__all__ = [
    "__version__",
    "COLUMNS",
    "UNITS",
    "STATE",
    "check",
    "run",
    "scenario_dict",
    "campaign",
    "reproduction_check",
    "Simulation",
    "RunResult",
    "CheckResult",
    "Audit",
    "Condition",
    "CampaignResult",
    "Finding",
    "RunStopped",
    "PlantStopped",
    "ControlStopped",
    "RecordingStopped",
    "RunInterrupted",
    "CampaignInterrupted",
]

__version__: str = _native.__version__
