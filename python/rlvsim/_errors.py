"""The exceptions of rlvsim: what failed, typed, and the runs that stopped before their end.

Bad input (a malformed scenario, an unknown override path, a value out of its range) raises
``ValueError`` with the message ``rlv-sim`` prints; a missing file raises ``FileNotFoundError``
(another file that cannot be read or written ``PermissionError`` or ``OSError``), an argument of
the wrong Python type ``TypeError``, a trajectory too large for memory ``MemoryError``. Every one
of these carries what failed as attributes, to tell failures apart by instead of the message:

``kind``
    The error type and its variant, ``"<type>.<variant>"`` (a stable name):

    - ``scenario.*``: a scenario file (``io``, ``input``, ``parse``, ``invalid``, ``domain``,
      ``vehicle``, ``aero``, ``plant``, ``initial``, ``observer``, ``filter``, ``controller``);
    - ``override.*``: an override (``bad_path``, ``unknown_field``, ``wrong_variant``,
      ``not_a_container``, ``index_out_of_range``, ``not_a_number``, ``not_set``,
      ``not_an_integer``, ``refused``, ``unrepresentable``);
    - ``budget.too_large``: a run above the size limits (``allow_large=True`` allows it);
    - ``campaign.*``: a campaign (``input``, ``parse``, ``invalid``, ``scenario``,
      ``scenario_file``, ``budget``, ``dispersion``, ``io``, ``table``, ``results``, ``runs``,
      ``missing_runs``, ``selection``, ``threads``);
    - ``file.*``: a file read before it is known to be a scenario or a campaign (``io``,
      ``not_regular``, ``too_large``, ``not_utf8``);
    - ``reproduce.*``: the reproduction's check (``scenario``, ``perturbation``, ``io``,
      ``data``, ``not_a_checkout``, …);
    - ``argument.*``: an argument of the call, checked in Python: ``type`` (a value of the wrong
      type, ``TypeError``), ``value`` (a value out of what the argument takes), ``controller``
      (a call the simulation's controller does not take), ``no_trajectory`` (a trajectory asked
      of a run or simulation that keeps none);
    - ``memory.trajectory``: a trajectory that does not fit in memory (``MemoryError``);
    - ``simulation.*``: a use of a :class:`rlvsim.Simulation` it refuses: ``in_use`` (a
      ``RuntimeError``: another call is stepping it), ``copy`` (a ``TypeError``).
``file``
    The file the failure is in, as the error names it; ``None`` when none is known.
``field``
    The field: its path in the file's schema (``observer.Ftsmdo.attitude.k1``), an override's
    path, or the argument's name (``n``, ``u``, ``jobs``); ``None`` when none is known.
``line``, ``column``
    Where in ``file`` (1-based) for a located parse error (and a file that is not UTF-8), of the
    innermost such error of the failure's causes: a campaign naming a malformed scenario gives
    the scenario's ``file``, ``line``, ``column`` and ``field``; ``None`` otherwise.

The kind is that of the failure of the call (a campaign whose scenario does not parse is
``campaign.scenario_file``); the place is where the text must change.

A run that stops early raises a subclass of :class:`RunStopped` (a ``RuntimeError``) that carries
the typed reason and everything computed up to the stop.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Type, TypeVar, Union

__all__ = [
    "RunStopped",
    "PlantStopped",
    "ControlStopped",
    "RecordingStopped",
    "RunInterrupted",
    "CampaignInterrupted",
]

E = TypeVar("E", bound=BaseException)


def described(
    cls: Type[E],
    message: str,
    kind: str,
    field: Optional[str] = None,
    file: Optional[str] = None,
) -> E:
    """The exception ``cls(message)`` with the attributes of what failed (the module's
    documentation): ``kind``, ``file``, ``field``, and ``line`` and ``column`` (``None``)."""
    e = cls(message)
    e.kind = kind  # type: ignore[attr-defined]
    e.file = file  # type: ignore[attr-defined]
    e.field = field  # type: ignore[attr-defined]
    e.line = None  # type: ignore[attr-defined]
    e.column = None  # type: ignore[attr-defined]
    return e


def argument_type(message: str, field: str) -> TypeError:
    """A ``TypeError`` for the argument ``field`` (kind ``argument.type``)."""
    return described(TypeError, message, "argument.type", field)


def argument_value(message: str, field: Optional[str], kind: str = "argument.value") -> ValueError:
    """A ``ValueError`` for the argument ``field`` (kind ``argument.value`` unless given)."""
    return described(ValueError, message, kind, field)


class _Stop:
    """What a stopped run's exception carries (see :class:`RunStopped`)."""

    kind: str
    stage: str
    t_s: float
    sample: int
    message: str
    stop: Dict[str, Any]
    result: Optional[Any]
    simulation: Optional[Any]

    def __init__(
        self,
        stop: Dict[str, Any],
        result: Optional[Any] = None,
        simulation: Optional[Any] = None,
    ) -> None:
        super().__init__(stop.get("message", "the run stopped"))  # type: ignore[call-arg]
        self.kind = str(stop.get("kind", "other"))
        self.stage = str(stop.get("stage", ""))
        self.t_s = float(stop.get("t_s", float("nan")))
        self.sample = int(stop.get("sample", 0))
        self.message = str(stop.get("message", ""))
        self.stop = dict(stop)
        self.result = result
        self.simulation = simulation

    def __reduce__(self) -> Any:
        # Pickled (to cross a process pool, say) with its reason; the run it carries stays in
        # the process that ran it.
        return (type(self), (self.stop,))


class RunStopped(_Stop, RuntimeError):
    """A run stopped before its end.

    Attributes:
        kind: why, as the summary's ``stop.kind`` (``"plant"``, ``"control"``, ``"probe"``,
            ``"timing"``, ``"requested"``, ``"interrupted"``, ``"other"``).
        stage: where in the sample (``"sample"``, ``"control"``, ``"actuation"``,
            ``"integration"``, ``"recording"``).
        t_s: the time of the sample, s.
        sample: the index of the sample.
        message: the whole message (when, where and why), as the CLI's summary gives it.
        stop: all of the above as the summary's ``stop`` (a dict).
        result: for :func:`rlvsim.run`, the :class:`rlvsim.RunResult` up to the stop (its summary
            and trajectory); ``None`` otherwise.
        simulation: for :class:`rlvsim.Simulation`, the simulation, stopped (its ``summary()``,
            ``trajectory()``, ``state`` and ``last`` hold the run up to the stop); ``None``
            otherwise.
    """


class PlantStopped(RunStopped):
    """The plant could not be evaluated: the state left the model's domain (an angle at a
    singularity, an altitude outside the atmosphere, an aerodynamic table's grid under the
    ``Stop`` policy) or a value was not finite."""


class ControlStopped(RunStopped):
    """The control law could not be evaluated (a singular matrix, a non-finite value)."""


class RecordingStopped(RunStopped):
    """A probe failed or ended the run (recording, a request)."""


class RunInterrupted(_Stop, KeyboardInterrupt):
    """:func:`rlvsim.run` stopped by Ctrl-C (``kind == "interrupted"``) at a whole sample, with
    the attributes of :class:`RunStopped` (``result`` holds the run up to there). It is a
    ``KeyboardInterrupt``, not an ``Exception``, so ``except Exception`` does not swallow it."""


class CampaignInterrupted(KeyboardInterrupt):
    """:func:`rlvsim.campaign` stopped by Ctrl-C between two chunks of runs.

    Attributes:
        result: the :class:`rlvsim.CampaignResult` of the runs done (written; its manifest says
            ``complete: false``; running the campaign again gives the same runs, the rest with
            them).
    """

    def __init__(self, message: str, result: Optional[Any] = None) -> None:
        super().__init__(message)
        self.result = result

    def __reduce__(self) -> Any:
        return (type(self), (str(self),))


_BY_KIND = {
    "plant": PlantStopped,
    "control": ControlStopped,
    "probe": RecordingStopped,
    "requested": RecordingStopped,
    "interrupted": RunInterrupted,
}


def stopped(
    stop: Dict[str, Any],
    result: Optional[Any] = None,
    simulation: Optional[Any] = None,
) -> Union[RunStopped, RunInterrupted]:
    """The exception for the summary's ``stop``: the subclass of its kind."""
    cls = _BY_KIND.get(str(stop.get("kind")), RunStopped)
    return cls(stop, result=result, simulation=simulation)
