"""A scenario's closed loop stepped from Python (:class:`Simulation`), with the built-in
controller or with moment commands from Python."""

from __future__ import annotations

import collections.abc
import json
import math
import numbers
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._common import Overrides, ScenarioLike, flag, overrides_pairs, real, scenario_source
from ._errors import argument_type, argument_value, described, stopped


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
        return described(
            _InUseError,
            "the simulation is in use by another call (a step or run_until on another thread, "
            "or the step a signal handler was called from): read or step it once that call "
            f"has returned ({e})",
            "simulation.in_use",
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
        raise argument_type(f"u: expected three numbers (L, M, N in N·m), got {u!r}", "u")
    if len(u) != 3:
        raise argument_value(f"u: expected three numbers (L, M, N in N·m), got {len(u)}", "u")
    values = list(u)
    for v in values:
        if isinstance(v, bool) or not isinstance(v, numbers.Real):
            raise argument_type(
                f"u: expected three numbers (L, M, N in N·m), got {v!r} in {u!r}", "u"
            )
    return (real("u", values[0]), real("u", values[1]), real("u", values[2]))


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
        path: ScenarioLike,
        overrides: Overrides = None,
        *,
        controller: str = "builtin",
        record: bool = False,
        allow_large: bool = False,
    ) -> None:
        if controller not in ("builtin", "external"):
            raise argument_value(
                f"controller: expected 'builtin' or 'external', got {controller!r}", "controller"
            )
        self._controller = controller
        self._record = flag("record", record)
        source, dict_json = scenario_source(path)
        native, stop = _native.start_simulation(
            source, overrides_pairs(overrides), self._record, flag("allow_large", allow_large), dict_json
        )
        if native is None:
            raise stopped(json.loads(stop))
        self._native = _InUse(native)

    def __copy__(self) -> "Simulation":
        raise described(
            TypeError,
            "a Simulation cannot be copied (the copy would share its native state): start "
            "another Simulation from the scenario and step it to the same time",
            "simulation.copy",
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
            raise argument_value(
                f"n: the number of samples to step is a whole number ≥ 1, got {n!r}", "n"
            )
        if self.controller == "external":
            if u is None:
                raise argument_value(
                    "u: this simulation has an external controller: step(u=(L, M, N)) with the "
                    "moment command in N·m",
                    "u",
                    kind="argument.controller",
                )
            return self._after(self._native.step_with_input(_moment(u), int(n)))
        if u is not None:
            raise argument_value(
                "u: this simulation runs its built-in controller; make it with "
                "controller='external' to give the moment command",
                "u",
                kind="argument.controller",
            )
        return self._after(self._native.step(int(n)))

    def run_until(self, t: float) -> str:
        """Step with the built-in controller until the time reaches ``t`` s (the first sample k
        with k·h ≥ t, within half a sample) or the run's end; return the status."""
        if self.controller == "external":
            raise argument_value(
                "run_until: an external controller gives each sample's command: use step(u=...)",
                None,
                kind="argument.controller",
            )
        if isinstance(t, bool) or not isinstance(t, numbers.Real):
            raise argument_type(f"t: the time to run until is a number of seconds, got {t!r}", "t")
        t = float(t)
        if not math.isfinite(t):
            raise argument_value(
                f"t: the time to run until is a finite number of seconds, got {t}", "t"
            )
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
        """The plant state at :attr:`time`, by name (:data:`STATE`: the trajectory's column
        names, ``alpha_rad``, ``h_m``, ``p_radps``, …; SI, radians)."""
        return dict(self._native.state())

    @property
    def last(self) -> Optional[Dict[str, float]]:
        """The last sample computed, as a trajectory row by column name (the state at the
        sample, the commands, the estimates d̂ and the true disturbances, the moment command,
        the deflections, the air data); ``None`` before the first step."""
        return self._native.last()

    @property
    def measured(self) -> Optional[Dict[str, float]]:
        """What the flight computer knew at the last sample, the state at which the observer,
        the controller and the allocation were evaluated: Ω (``alpha_rad``, ``beta_rad``,
        ``mu_rad``), w (``p_radps``, ``q_radps``, ``r_radps``), altitude ``h_m``, speed
        ``v_mps`` and flight-path angle ``gamma_rad``, through the scenario's sensors; ``None``
        before the first step."""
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
            raise argument_value(
                "this simulation keeps no trajectory: make it with record=True "
                "(or read each sample with last while stepping)",
                "record",
                kind="argument.no_trajectory",
            )
        return dict(self._native.trajectory())

    def __repr__(self) -> str:
        return (
            f"<Simulation t = {self.time:.3f} s, sample {self.sample_index} of {self.samples}, "
            f"{self.status}, controller {self.controller}>"
        )
