"""The exceptions of a run that stopped before its end.

Bad input (a malformed scenario, an unknown override path, a value out of its range) raises
``ValueError`` (``FileNotFoundError`` for a missing file) with the message ``rlv-sim`` prints.
A run that stops early raises a subclass of :class:`RunStopped` (a ``RuntimeError``) that carries
the typed reason and everything computed up to the stop.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Union

__all__ = [
    "RunStopped",
    "PlantStopped",
    "ControlStopped",
    "RecordingStopped",
    "RunInterrupted",
    "CampaignInterrupted",
]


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
