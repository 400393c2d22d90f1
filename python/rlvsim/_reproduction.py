"""The reproduction's check from Python (:func:`reproduction_check`): a fresh run of the
reproduction, or of a few of its scenarios, compared with what a checkout commits."""

from __future__ import annotations

import numbers
import os
from typing import Any, List, Mapping, Optional, Sequence

from . import _native
from ._common import PathLike
from ._errors import argument_type


class Finding:
    """One difference of a fresh run from what the checkout commits.

    Attributes:
        kind: ``"data"`` (a quantity of a scenario's data differs from its
            ``docs/data/<name>.json`` beyond its rule), ``"stale_data"`` (a committed data file
            whose scenario is no longer run) or ``"report"`` (a line of ``docs/reproduction.md``
            that would read differently).
        text: the finding as ``cargo xtask reproduce --check`` prints it (also ``str()``).
        scenario: the scenario's name (``data``, ``stale_data``), else ``None``.
        path: the quantity (``summary.channels[0].rms_error_deg``, ``trajectory.alpha_rad[12]``)
            or the report's line; ``None`` for ``stale_data``.
        committed, now: the committed value and this run's, as text (``None`` for
            ``stale_data``).
        rule: the rule the difference broke (``None`` for ``stale_data``).
    """

    __slots__ = ("kind", "text", "scenario", "path", "committed", "now", "rule")

    def __init__(self, d: Mapping[str, Any]) -> None:
        self.kind: str = d["kind"]
        self.text: str = d["text"]
        self.scenario: Optional[str] = d["scenario"]
        self.path: Optional[str] = d["path"]
        self.committed: Optional[str] = d["committed"]
        self.now: Optional[str] = d["now"]
        self.rule: Optional[str] = d["rule"]

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return f"<Finding {self.kind}: {self.text}>"


def reproduction_check(
    root: Optional[PathLike] = None,
    scenarios: Optional[Sequence[PathLike]] = None,
    perturbation: Optional[float] = None,
) -> List[Finding]:
    """Run the reproduction of the paper's Section 4 and compare it with what the checkout at
    ``root`` commits; return the :class:`Finding` list, empty when the reproduction matches.

    ``root`` is the repository's root folder; by default the nearest folder from the current
    one up that holds ``scenarios/paper.ron``. A folder that holds none raises
    ``FileNotFoundError`` naming it (kind ``reproduce.not_a_checkout``).

    With ``scenarios=None``, the whole check, as ``cargo xtask reproduce --check``: every
    reproduction scenario run, the ablation, the studies and the report, compared with
    ``docs/data/`` and ``docs/reproduction.md`` (about half a minute). With a list of scenario
    files (relative to ``root``), only those scenarios run, their data compared with
    ``docs/data/<name>.json``, no studies. ``perturbation`` scales the disturbance inputs of
    every scenario run (``disturbances.f_omega_fraction`` and ``d_w_amplitude_ftlbf``), the
    probe of the comparison's sensitivity (``1 + 1e-12`` must leave no finding, ``1.01`` must
    leave some).

    Nothing is written. The GIL is released while it runs. Ctrl-C (or another exception of a
    signal handler) stops a list of scenarios between two of them and is raised; the whole
    check cannot stop between its steps, so the exception is raised at once and the check
    finishes on a thread of its own, its result dropped. A scenario that cannot be loaded or
    built raises as for :func:`check` (kind ``reproduce.scenario``, the scenario's error in
    its message).
    """
    files = None
    if scenarios is not None:
        if isinstance(scenarios, (str, bytes)) or not isinstance(scenarios, Sequence):
            raise argument_type(
                "scenarios: expected a list of scenario files relative to root, e.g. "
                f"['scenarios/paper.ron'], got {scenarios!r}",
                "scenarios",
            )
        files = [os.fspath(f) for f in scenarios]
    factor = None
    if perturbation is not None:
        if isinstance(perturbation, bool) or not isinstance(perturbation, numbers.Real):
            raise argument_type(
                f"perturbation: expected a number (the disturbances' scale), got {perturbation!r}",
                "perturbation",
            )
        factor = float(perturbation)
    found = _native.reproduction_check(None if root is None else os.fspath(root), files, factor)
    return [Finding(f) for f in found]
