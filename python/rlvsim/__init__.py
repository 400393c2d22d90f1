"""rlvsim: the reentry attitude simulation of the aeroservoelastic RLV, from Python.

The closed loop of Yang, Mao, Dou, Zong & Yang (IJCAS 2022) and its baselines, run by the Rust
engine of the ``rlv-sim`` workspace on the same RON scenario files as the ``rlv-sim`` command:

- :func:`check` validates a scenario (or a campaign) and returns the gain audit of Theorems 1–4;
- :func:`run` runs a scenario, with overrides by field path, and returns its summary and its
  trajectory as NumPy arrays;
- :class:`Simulation` steps a scenario's closed loop sample by sample, with the built-in
  controller or with moment commands from Python (``controller="external"``);
- :func:`campaign` runs a Monte Carlo campaign and returns its runs table.

Units: SI and radians throughout; every trajectory column carries its unit in its name
(``alpha_rad``, ``qbar_pa``) and :data:`UNITS` gives it in full. Bad input raises
``ValueError`` (``FileNotFoundError`` for a missing file) with the CLI's message; a run that stops
early raises a :class:`RunStopped` subclass carrying what was computed up to the stop.
Long calls release the GIL and stay interruptible: Ctrl-C stops them at a whole sample (or run)
and raises a ``KeyboardInterrupt`` (:class:`RunInterrupted`, :class:`CampaignInterrupted`)
carrying what was computed.
"""

from __future__ import annotations

import collections.abc
import json
import math
import numbers
import os
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._errors import (
    CampaignInterrupted,
    ControlStopped,
    PlantStopped,
    RecordingStopped,
    RunInterrupted,
    RunStopped,
    stopped,
)

__all__ = [
    "__version__",
    "COLUMNS",
    "UNITS",
    "STATE",
    "check",
    "run",
    "campaign",
    "Simulation",
    "RunResult",
    "CheckResult",
    "Audit",
    "Condition",
    "CampaignResult",
    "RunStopped",
    "PlantStopped",
    "ControlStopped",
    "RecordingStopped",
    "RunInterrupted",
    "CampaignInterrupted",
]

__version__: str = _native.__version__

#: The trajectory's columns, in order (the CLI's CSV header).
COLUMNS: Tuple[str, ...] = tuple(_native.COLUMNS)
#: The unit of each column, by name (SI; ``"1"`` for a dimensionless number).
UNITS: Dict[str, str] = dict(zip(_native.COLUMNS, _native.UNITS))
#: The plant state's components, in order (:attr:`Simulation.state`).
STATE: Tuple[str, ...] = tuple(_native.STATE)

PathLike = Union[str, "os.PathLike[str]"]
Overrides = Optional[Mapping[str, float]]


def _overrides(overrides: Overrides) -> List[Tuple[str, float]]:
    """The overrides as (path, value) pairs, in the mapping's order; types checked here."""
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise TypeError(
            "overrides: expected a mapping of field paths to numbers, "
            f"e.g. {{'initial.beta_deg': 0.5}}; got {type(overrides).__name__}"
        )
    pairs = []
    for path, value in overrides.items():
        if not isinstance(path, str):
            raise TypeError(f"overrides: a field path is text, got {path!r}")
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise TypeError(f"overrides: `{path}` takes a number, got {value!r}")
        pairs.append((path, _real(f"overrides: `{path}`", value, exact=True)))
    return pairs


def _real(name: str, value: Any, exact: bool = False) -> float:
    """``value`` as a float, or a ValueError naming ``name``: an integer too large for a double
    (``OverflowError``), or, when ``exact``, one that a double cannot hold exactly (beyond 2⁵³:
    a seed would be silently rounded to another one)."""
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"{name}: {value} is too large for a number of this field") from None
    if exact and isinstance(value, (int, np.integer)) and int(x) != int(value):
        raise ValueError(
            f"{name}: the whole number {value} is beyond 2**53 and would be rounded to "
            f"{int(x)}; give one of at most 2**53 = {2**53}"
        )
    return x


def _flag(name: str, value: Any) -> bool:
    """``value`` as a bool; a TypeError for anything but True or False (``"no"`` is true)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name}: expected True or False, got {value!r}")
    return bool(value)


class Condition:
    """One inequality of a gain condition, both sides evaluated: ``lhs relation rhs``."""

    __slots__ = ("lhs_name", "lhs", "relation", "rhs_name", "rhs", "holds")

    def __init__(self, d: Mapping[str, Any]) -> None:
        self.lhs_name: str = d["lhs_name"]
        self.lhs: float = d["lhs"]
        self.relation: str = d["relation"]
        self.rhs_name: str = d["rhs_name"]
        self.rhs: float = d["rhs"]
        self.holds: bool = d["holds"]

    def __repr__(self) -> str:
        verdict = "holds" if self.holds else "FAILS"
        return (
            f"<Condition [{verdict}] {self.lhs_name} = {self.lhs:.6g} {self.relation} "
            f"{self.rhs_name} = {self.rhs:.6g}>"
        )


class Audit:
    """A theorem's gain conditions at the scenario's bounds (Theorems 1–4, or the SMC's
    reaching condition): ``holds`` when every condition does."""

    __slots__ = ("theorem", "bounds", "conditions", "holds")

    def __init__(self, d: Mapping[str, Any]) -> None:
        self.theorem: str = d["theorem"]
        self.bounds: Dict[str, float] = dict(d["bounds"])
        self.conditions: List[Condition] = [Condition(c) for c in d["conditions"]]
        self.holds: bool = d["holds"]

    def __repr__(self) -> str:
        verdict = "all conditions hold" if self.holds else "NOT satisfied"
        return f"<Audit {self.theorem}: {verdict}>"


class CheckResult:
    """What :func:`check` found in a valid file.

    ``kind`` is ``"scenario"`` or ``"campaign"``. A scenario's has ``name``, ``duration_s``,
    ``sample_time_s``, ``samples``, ``cost`` (the estimate, as text), ``notes`` (what the build
    changed) and ``audits``; a campaign's has ``name``, ``runs``, ``seed``, ``sampling``,
    ``designs``, ``dispersions``, ``requirements`` and ``metrics``, and its ``audits`` are those
    of every design's scenario, in the order of ``designs`` (each design's own are in its entry
    of ``info["designs"]``). ``info`` holds all of it.
    """

    def __init__(self, info: Dict[str, Any]) -> None:
        self.info: Dict[str, Any] = info
        self.kind: str = info["kind"]
        found = info.get("audits")
        if found is None:
            found = [a for d in info.get("designs", []) for a in d.get("audits", [])]
        self.audits: List[Audit] = [Audit(a) for a in found]

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__["info"][name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def holds(self) -> bool:
        """Whether every gain condition holds (true when none applies)."""
        return all(a.holds for a in self.audits)

    def __repr__(self) -> str:
        return f"<CheckResult {self.kind} {self.info.get('name')!r}: {len(self.audits)} audits>"


def check(path: PathLike, overrides: Overrides = None, *, allow_large: bool = False) -> CheckResult:
    """Validate a scenario file (with ``overrides``) or a campaign file, as ``rlv-sim check``.

    Raises ``ValueError`` naming the file, line, column and field of what is wrong and what to
    write instead, and ``FileNotFoundError`` for a missing file. ``allow_large`` accepts a
    scenario above the size limits (samples, RK4 steps, output bytes).
    """
    return CheckResult(
        _native.check(os.fspath(path), _overrides(overrides), _flag("allow_large", allow_large))
    )


class RunResult:
    """A run's results.

    Attributes:
        summary: the summary ``rlv-sim run`` writes to ``summary.json`` (tracking errors,
            estimate errors, moments, elastic modes, deflections, saturation, the domain and the
            wall time), as a dict.
        trajectory: one NumPy ``float64`` array per column (:data:`COLUMNS`; every
            ``log_every``-th sample, as the CLI's trajectory file), or ``None`` when run with
            ``trajectory=False``.
    """

    def __init__(self, summary: Dict[str, Any], trajectory: Optional[Dict[str, np.ndarray]]) -> None:
        self.summary = summary
        self.trajectory = trajectory

    @property
    def completed(self) -> bool:
        """Whether the run reached its end."""
        return bool(self.summary["completed"])

    @property
    def stop(self) -> Optional[Dict[str, Any]]:
        """Why the run stopped early (the summary's ``stop``), or ``None``."""
        return self.summary.get("stop")

    @property
    def units(self) -> Dict[str, str]:
        """The unit of each trajectory column."""
        return dict(UNITS)

    def _columns(self) -> Dict[str, np.ndarray]:
        if self.trajectory is None:
            raise ValueError("this run kept no trajectory: run it with trajectory=True")
        return self.trajectory

    def to_pandas(self) -> Any:
        """The trajectory as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self._columns(), copy=False)

    def to_arrow(self) -> Any:
        """The trajectory as a ``pyarrow.Table``, each field's unit in its metadata (needs
        pyarrow), as the CLI's Parquet trajectory has it."""
        import pyarrow as pa

        cols = self._columns()
        fields = [pa.field(n, pa.float64(), metadata={"unit": UNITS[n]}) for n in cols]
        return pa.Table.from_arrays([pa.array(cols[n]) for n in cols], schema=pa.schema(fields))

    def __repr__(self) -> str:
        rows = 0 if self.trajectory is None else len(self.trajectory["t_s"])
        state = "completed" if self.completed else "stopped"
        return f"<RunResult {self.summary['scenario']!r} {state}, {rows} rows>"


def run(
    path: PathLike,
    overrides: Overrides = None,
    *,
    trajectory: bool = True,
    allow_large: bool = False,
    raise_on_stop: bool = True,
) -> RunResult:
    """Run a scenario file, as ``rlv-sim run`` does, and return its :class:`RunResult`.

    ``overrides`` maps field paths to numbers (``{"initial.beta_deg": 0.5,
    "disturbances.aero_scale[2]": 1.1}``): the paths of campaign dispersions, checked the same
    way. A run that stops early raises the :class:`RunStopped` subclass of its reason, whose
    ``result`` holds the run up to the stop; with ``raise_on_stop=False`` it is returned
    instead (``completed`` false). A trajectory too large for memory raises ``MemoryError``
    before the run starts. The GIL is released while the run goes; Ctrl-C stops it at a whole
    sample and raises :class:`RunInterrupted` (a ``KeyboardInterrupt``, whatever
    ``raise_on_stop``) with the run up to there. Another exception that a signal handler of
    the caller's raises while the run goes (``SystemExit`` from a SIGTERM handler, a
    ``TimeoutError`` from a SIGALRM one) stops the run the same way and is raised as it is.
    """
    keep = _flag("trajectory", trajectory)
    raise_on_stop = _flag("raise_on_stop", raise_on_stop)
    raw = _native.run(
        os.fspath(path), _overrides(overrides), keep, _flag("allow_large", allow_large)
    )
    result = RunResult(json.loads(raw["summary"]), raw["trajectory"])
    stop = result.stop
    if stop is not None and not result.completed:
        if raise_on_stop or stop.get("kind") == "interrupted":
            raise stopped(stop, result=result)
    return result


class _InUseError(RuntimeError):
    """A call that found the simulation in use by another (see :class:`_InUse`)."""


class _InUse:
    """The native simulation, its "already borrowed" errors explained: a call that finds it in
    use by another (a step on another thread, or the step a signal handler of the caller's
    interrupted to read it) raises a ``RuntimeError`` that says so; the simulation is left as
    the other call leaves it."""

    __slots__ = ("_native",)

    def __init__(self, native: Any) -> None:
        self._native = native

    @staticmethod
    def _explained(e: RuntimeError) -> RuntimeError:
        if isinstance(e, _InUseError) or "borrowed" not in str(e):
            return e
        return _InUseError(
            "the simulation is in use by another call (a step or run_until on another thread, "
            "or the step a signal handler was called from): read or step it once that call "
            f"has returned ({e})"
        )

    def __getattr__(self, name: str) -> Any:
        if name == "_native":  # not yet set (an object made without __init__)
            raise AttributeError(name)
        try:
            value = getattr(self._native, name)
        except RuntimeError as e:
            raise self._explained(e) from None
        if not callable(value):
            return value

        def call(*args: Any) -> Any:
            try:
                return value(*args)
            except RuntimeError as e:
                raise self._explained(e) from None

        return call


def _moment(u: Any) -> Tuple[float, float, float]:
    """``u`` as three floats: a sequence or array of three real numbers (not text)."""
    if (
        isinstance(u, (str, bytes, bytearray, Mapping, collections.abc.Set))
        or not hasattr(u, "__len__")
    ):
        raise TypeError(f"u: expected three numbers (L, M, N in N·m), got {u!r}")
    if len(u) != 3:
        raise ValueError(f"u: expected three numbers (L, M, N in N·m), got {len(u)}")
    values = list(u)
    for v in values:
        if isinstance(v, bool) or not isinstance(v, numbers.Real):
            raise TypeError(f"u: expected three numbers (L, M, N in N·m), got {v!r} in {u!r}")
    return (_real("u", values[0]), _real("u", values[1]), _real("u", values[2]))


class Simulation:
    """A scenario's closed loop, stepped from Python at its sample time.

    ``controller="builtin"`` runs the scenario's own controller; ``controller="external"``
    takes the moment command u = (L, M, N), N·m, from :meth:`step` (``step(u=...)``): the
    observer, the actuation (allocation to the surfaces), the sensors and the plant are the
    scenario's, so a controller written in Python runs on this plant at the same sample time.
    Before each step it can read :attr:`state` (the plant state at :attr:`time`, the sample the
    step computes) and :attr:`reference` (the command there); :attr:`measured` is what the
    scenario's sensors gave at the last sample. With ``record=True`` every ``log_every``-th
    sample is kept for :meth:`trajectory`.

    Several simulations live in one process independently; stepping releases the GIL, so
    simulations in several threads run in parallel (one simulation used from two threads at
    once raises ``RuntimeError`` in the second). A simulation that stops early (the plant left
    its domain) raises the :class:`RunStopped` subclass of its reason from the call that
    stopped it, and from every later step. Ctrl-C during :meth:`step` or :meth:`run_until`
    raises ``KeyboardInterrupt`` within a thousand samples, the simulation at the whole sample
    it reached, from which it can go on.
    """

    def __init__(
        self,
        path: PathLike,
        overrides: Overrides = None,
        *,
        controller: str = "builtin",
        record: bool = False,
        allow_large: bool = False,
    ) -> None:
        if controller not in ("builtin", "external"):
            raise ValueError(
                f"controller: expected 'builtin' or 'external', got {controller!r}"
            )
        self._controller = controller
        self._record = _flag("record", record)
        native, stop = _native.start_simulation(
            os.fspath(path), _overrides(overrides), self._record, _flag("allow_large", allow_large)
        )
        if native is None:
            raise stopped(json.loads(stop))
        self._native = _InUse(native)

    def __copy__(self) -> "Simulation":
        raise TypeError(
            "a Simulation cannot be copied (the copy would share its native state): start "
            "another Simulation from the scenario and step it to the same time"
        )

    def __deepcopy__(self, memo: Any) -> "Simulation":
        return self.__copy__()

    def _after(self, status: str) -> str:
        if status == "stopped":
            raise stopped(self.stop or {}, simulation=self)
        return status

    def step(self, n: int = 1, u: Optional[Sequence[float]] = None) -> str:
        """Advance ``n`` samples (fewer at the run's end); return the status, ``"running"`` or
        ``"finished"``. With ``controller="external"``, ``u`` = (L, M, N), N·m, is the moment
        command held over those samples; with the built-in controller, ``u`` must be omitted."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n: the number of samples to step is a whole number ≥ 1, got {n!r}")
        if self.controller == "external":
            if u is None:
                raise ValueError(
                    "u: this simulation has an external controller: step(u=(L, M, N)) with the "
                    "moment command in N·m"
                )
            return self._after(self._native.step_with_input(_moment(u), int(n)))
        if u is not None:
            raise ValueError(
                "u: this simulation runs its built-in controller; make it with "
                "controller='external' to give the moment command"
            )
        return self._after(self._native.step(int(n)))

    def run_until(self, t: float) -> str:
        """Step with the built-in controller until the time reaches ``t`` s (the first sample k
        with k·h ≥ t, within half a sample) or the run's end; return the status."""
        if self.controller == "external":
            raise ValueError(
                "run_until: an external controller gives each sample's command: use step(u=...)"
            )
        if isinstance(t, bool) or not isinstance(t, numbers.Real):
            raise TypeError(f"t: the time to run until is a number of seconds, got {t!r}")
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"t: the time to run until is a finite number of seconds, got {t}")
        return self._after(self._native.run_until(t))

    @property
    def controller(self) -> str:
        """``"builtin"`` or ``"external"``, as made (it cannot change while the loop runs)."""
        return self._controller

    @property
    def status(self) -> str:
        """``"running"``, ``"finished"`` or ``"stopped"``."""
        return str(self._native.status)

    @property
    def time(self) -> float:
        """The time of the current state, s."""
        return float(self._native.time)

    @property
    def sample_index(self) -> int:
        """The number of samples done."""
        return int(self._native.sample_index)

    @property
    def sample_time(self) -> float:
        """The sample time h, s."""
        return float(self._native.sample_time)

    @property
    def samples(self) -> int:
        """The number of samples of the whole run."""
        return int(self._native.samples)

    @property
    def state(self) -> Dict[str, float]:
        """The plant state at :attr:`time`, by name (:data:`STATE`; SI, radians)."""
        return dict(self._native.state())

    @property
    def last(self) -> Optional[Dict[str, float]]:
        """The last sample computed, as a trajectory row by column name (the state at the
        sample, the commands, the estimates d̂ and the true disturbances, the moment command,
        the deflections, the air data); ``None`` before the first step."""
        return self._native.last()

    @property
    def measured(self) -> Optional[Dict[str, float]]:
        """What the observer and the controller read of the last sample: Ω (``alpha_rad``,
        ``beta_rad``, ``mu_rad``) and w (``p_radps``, ``q_radps``, ``r_radps``) through the
        scenario's sensors; ``None`` before the first step."""
        return self._native.measured()

    @property
    def reference(self) -> Dict[str, float]:
        """The command Ω_d (``alpha_cmd_rad``, ...) and its derivative Ω̇_d
        (``alpha_cmd_dot_radps``, ...) at :attr:`time`, the sample the next step computes."""
        return dict(self._native.reference())

    @property
    def stop(self) -> Optional[Dict[str, Any]]:
        """Why the simulation stopped early (as the summary's ``stop``), or ``None``."""
        text = self._native.stop()
        return None if text is None else json.loads(text)

    def summary(self) -> Dict[str, Any]:
        """The summary of the samples done so far. ``completed`` is true once the last sample
        is done (with the built-in controller, the summary :func:`run` gives, without its wall
        time); before that it is false, ``stop`` is ``None`` while the run goes, and the
        metrics are those of a run stopped at :attr:`time` (no settle times)."""
        return json.loads(self._native.summary())

    def trajectory(self) -> Dict[str, np.ndarray]:
        """The rows recorded so far, one array per column; needs ``record=True``."""
        if not self._record:
            raise ValueError(
                "this simulation keeps no trajectory: make it with record=True "
                "(or read each sample with last while stepping)"
            )
        return dict(self._native.trajectory())

    def __repr__(self) -> str:
        return (
            f"<Simulation t = {self.time:.3f} s, sample {self.sample_index} of {self.samples}, "
            f"{self.status}, controller {self.controller}>"
        )


class CampaignResult:
    """A campaign's results folder: ``runs.parquet``, ``runs.csv``, ``series.parquet``,
    ``trajectories/`` and ``manifest.json``, as ``rlv-sim campaign`` writes them.

    Attributes:
        dir: the folder.
        manifest: ``manifest.json`` as a dict (the campaign, seed, dispersions, requirements,
            tallies and the kept trajectories).
    """

    def __init__(self, directory: str, keep: Optional[tempfile.TemporaryDirectory] = None) -> None:
        self.dir = directory
        self._keep = keep
        path = os.path.join(directory, "manifest.json")
        with open(path, encoding="utf-8") as f:
            try:
                self.manifest: Dict[str, Any] = json.load(f)
            except ValueError as e:
                raise ValueError(f"{path}: not a campaign manifest ({e})") from None
        missing = [
            k
            for k in ("campaign", "runs_done", "tallies")
            if not isinstance(self.manifest, dict) or k not in self.manifest
        ]
        if missing:
            raise ValueError(
                f"{path}: not a campaign manifest (no {', '.join(missing)}): give the folder "
                "`rlv-sim campaign` or rlvsim.campaign wrote"
            )

    @property
    def runs(self) -> Any:
        """The runs table (one row per run and design: the dispersed values as applied, every
        summary metric, the stop reason, pass/fail per requirement) as a ``pyarrow.Table``
        (needs pyarrow)."""
        import pyarrow.parquet as pq

        return pq.read_table(os.path.join(self.dir, "runs.parquet"))

    def to_pandas(self) -> Any:
        """The runs table as a ``pandas.DataFrame`` (needs pandas and pyarrow)."""
        return self.runs.to_pandas()

    @property
    def tallies(self) -> List[Dict[str, Any]]:
        """Per design: runs, runs passed, runs passed per requirement, runs stopped."""
        return list(self.manifest["tallies"])

    def __repr__(self) -> str:
        m = self.manifest
        return f"<CampaignResult {m['campaign']!r}: {m['runs_done']} runs in {self.dir}>"


def campaign(
    path: PathLike,
    out: Optional[PathLike] = None,
    *,
    jobs: int = 0,
    runs: Optional[int] = None,
) -> CampaignResult:
    """Run a Monte Carlo campaign file, as ``rlv-sim campaign``: its first ``runs`` runs (all by
    default) on ``jobs`` threads (0: one per core; at most 1024, and never more than the runs)
    into ``out`` (a temporary folder, removed with the result, when omitted). Returns the
    :class:`CampaignResult`; its ``runs`` is the runs table. The GIL is released while it runs; Ctrl-C stops it between two chunks of runs and
    raises :class:`CampaignInterrupted` (a ``KeyboardInterrupt``) whose ``result`` holds the
    runs done (running the campaign again gives the same runs, the rest with them; ``rlv-sim
    campaign resume`` is for sharded campaigns); once the last chunk has begun, the
    campaign completes and is returned. Another exception that a signal handler raises stops
    it the same way (the runs done are written) and is raised as it is. ``out`` is a new or
    empty folder or an earlier campaign's results folder; one that holds a ``runs.csv`` or
    ``manifest.json`` of no campaign is refused (``ValueError``), so nothing of the user's is
    replaced."""
    for name, value, least in (("jobs", jobs, 0), ("runs", runs, 1)):
        if value is None and name == "runs":
            continue
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise ValueError(f"{name}: expected a whole number ≥ {least}, got {value!r}")
    # Beyond the native integers (the thread limit itself is the library's, checked there).
    if jobs >= 2**64:
        raise ValueError(f"jobs: {jobs} threads is more than can be counted; 0 gives one per core")
    if runs is not None and runs >= 2**64:
        raise ValueError(f"runs: {runs} is more runs than a campaign can count (below 2**64)")
    keep = None
    if out is None:
        keep = tempfile.TemporaryDirectory(prefix="rlvsim-campaign-")
        out = keep.name
    directory, interrupted = _native.run_campaign(
        os.fspath(path), os.fspath(out), int(jobs), None if runs is None else int(runs)
    )
    result = CampaignResult(directory, keep)
    if interrupted:
        done = result.manifest["runs_done"]
        raise CampaignInterrupted(
            f"campaign interrupted: the {done} runs done are written in {directory}", result
        )
    return result

