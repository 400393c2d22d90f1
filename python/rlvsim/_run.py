"""A scenario run to its end (:func:`run`) and its results (:class:`RunResult`)."""

from __future__ import annotations

import json
from typing import Any, Callable, Dict, Optional

import numpy as np

from . import _native
from ._common import UNITS, Overrides, ScenarioLike, flag, overrides_pairs, scenario_source
from ._errors import argument_type, argument_value, stopped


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
            raise argument_value(
                "this run kept no trajectory: run it with trajectory=True",
                "trajectory",
                kind="argument.no_trajectory",
            )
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
    path: ScenarioLike,
    overrides: Overrides = None,
    *,
    trajectory: bool = True,
    allow_large: bool = False,
    raise_on_stop: bool = True,
    controller: Optional[Callable[[Dict[str, Any]], Any]] = None,
) -> RunResult:
    """Run a scenario file, as ``rlv-sim run`` does, and return its :class:`RunResult`. ``path``
    may be a scenario dict instead (:func:`scenario_dict`: ``{"base": "scenarios/paper.ron",
    "duration_s": 5.0}``), named ``<dict>`` in errors.

    ``controller``, when given, replaces the scenario's controller: it is called at every
    sample with the blocks' view of the vehicle, a dict of the measured state (``alpha_rad``,
    ``beta_rad``, ``mu_rad``, ``p_radps``, ``q_radps``, ``r_radps``, through the scenario's
    sensors), the model terms there (``g_omega``, ``f_omega``, ``g_w``, ``f_w`` of Eqs.
    (21)–(25), 3×3 and 3 nested tuples), the nominal inertia ``inertia_kgm2``, the command
    (``alpha_cmd_rad``, ``alpha_cmd_dot_radps``, …), the observer's estimates ``d_omega_hat``,
    ``d_w_hat`` and the time ``t_s``, and returns the moment command (L, M, N), N·m, which the
    scenario's actuation applies (in surface actuation its allocation turns it into
    deflections); in surface actuation it may return ``{"deflections_rad": (aileron, flap,
    tail)}`` instead, held within the surfaces' limits in place of the allocation, the moment
    command recorded being the one they make (the aerodynamic data's at them with the elastic
    increment); paper actuation refuses it and the run stops. The run keeps the scenario's
    plant, sensors, devices and metrics. The first
    exception it raises (or a return that is neither three finite numbers nor such a dict) stops the run and is
    raised. Each call holds the GIL, so it costs what the Python code costs.

    ``overrides`` maps field paths to numbers (``{"initial.beta_deg": 0.5,
    "disturbances.aero_scale[2]": 1.1}``): the paths of campaign dispersions, checked the same
    way; or to text, the field's value written as in a scenario file, for any field, enums
    included (``{"filter": "FirstOrder(tau_s: 0.05)", "controller.derivative": "AsPrinted"}``,
    as ``rlv-sim run --set``). A run that stops early raises the :class:`RunStopped` subclass of its reason, whose
    ``result`` holds the run up to the stop; with ``raise_on_stop=False`` it is returned
    instead (``completed`` false). A trajectory too large for memory raises ``MemoryError``
    before the run starts; bad input raises as for :func:`check`. The GIL is released while
    the run goes; Ctrl-C stops it at a whole sample and raises :class:`RunInterrupted` (a ``KeyboardInterrupt``, whatever
    ``raise_on_stop``) with the run up to there. Another exception that a signal handler of
    the caller's raises while the run goes (``SystemExit`` from a SIGTERM handler, a
    ``TimeoutError`` from a SIGALRM one) stops the run the same way and is raised as it is.
    """
    keep = flag("trajectory", trajectory)
    raise_on_stop = flag("raise_on_stop", raise_on_stop)
    if controller is not None and not callable(controller):
        raise argument_type(
            f"controller: expected a callable taking the blocks' view (a dict) and returning (L, M, N); got {type(controller).__name__}",
            "controller",
        )
    source, dict_json = scenario_source(path)
    raw = _native.run(
        source, overrides_pairs(overrides), keep, flag("allow_large", allow_large), controller, dict_json
    )
    result = RunResult(json.loads(raw["summary"]), raw["trajectory"])
    stop = result.stop
    if stop is not None and not result.completed:
        if raise_on_stop or stop.get("kind") == "interrupted":
            raise stopped(stop, result=result)
    return result
