"""The check of a scenario or a campaign file (:func:`check`) and its gain audit."""

from __future__ import annotations

import json
import math
from typing import Any, Dict, List, Mapping, Optional

from . import _native
from ._common import Overrides, ScenarioLike, flag, overrides_pairs, scenario_source


def _number(v: Optional[float]) -> float:
    """A number of the check's JSON: ``None`` (JSON has no NaN or infinity) is NaN."""
    return math.nan if v is None else float(v)


class Condition:
    """One inequality of a gain condition, both sides evaluated: ``lhs relation rhs``.

    ``lhs`` and ``rhs`` are floats; a side that is not a finite number (NaN, or ∞ when it is
    undefined for these gains) is NaN here, and ``holds`` is the engine's verdict.
    """

    __slots__ = ("lhs_name", "lhs", "relation", "rhs_name", "rhs", "holds")

    def __init__(self, d: Mapping[str, Any]) -> None:
        self.lhs_name: str = d["lhs_name"]
        self.lhs: float = _number(d["lhs"])
        self.relation: str = d["relation"]
        self.rhs_name: str = d["rhs_name"]
        self.rhs: float = _number(d["rhs"])
        self.holds: bool = d["holds"]

    def __repr__(self) -> str:
        verdict = "holds" if self.holds else "FAILS"
        return (
            f"<Condition [{verdict}] {self.lhs_name} = {self.lhs:.6g} {self.relation} "
            f"{self.rhs_name} = {self.rhs:.6g}>"
        )


class Audit:
    """A theorem's gain conditions at the scenario's bounds (Theorems 1–4, or the SMC's
    reaching condition): ``holds`` when every condition does and every bound is a finite
    non-negative number; ``invalid_bounds`` names the bounds that are not (the audit cannot
    hold with them)."""

    __slots__ = ("theorem", "bounds", "invalid_bounds", "conditions", "holds")

    def __init__(self, d: Mapping[str, Any]) -> None:
        self.theorem: str = d["theorem"]
        self.bounds: Dict[str, float] = {k: _number(v) for k, v in d["bounds"].items()}
        self.invalid_bounds: List[str] = list(d.get("invalid_bounds", []))
        self.conditions: List[Condition] = [Condition(c) for c in d["conditions"]]
        self.holds: bool = d["holds"]

    def __repr__(self) -> str:
        verdict = "all conditions hold" if self.holds else "NOT satisfied"
        return f"<Audit {self.theorem}: {verdict}>"


class CheckResult:
    """What :func:`check` found in a valid file.

    ``kind`` is ``"scenario"`` or ``"campaign"``; ``text`` is what ``rlv-sim check`` prints of
    the file (for a campaign, without the cost the command measures on a short run of each
    design). A scenario's has ``file``, ``name``, ``duration_s``, ``sample_time_s``,
    ``samples``, ``cost``, ``notes`` (what the build changed) and ``audits``. ``cost`` is the
    estimate of what the run asks of the machine, a dict of ints: ``samples``,
    ``plant_substeps`` (RK4 steps per sample), ``rk4_steps``, ``filter_substeps`` (per
    sample), ``filter_steps``, ``output_rows`` (trajectory rows), ``output_bytes`` (of CSV
    trajectory, at most) and ``memory_bytes`` (at most). A campaign's has ``file``, ``name``,
    ``runs``, ``seed``, ``sampling``, ``designs`` (each with its ``name``, ``file``,
    ``duration_s``, ``sample_time_s``, ``samples`` and ``audits``), ``dispersions``,
    ``requirements`` (each with the ``metrics`` it matches) and ``metrics``, and its ``audits``
    are those of every design's scenario, in the order of ``designs``. ``info`` holds all of it
    as a dict; each of its keys reads as an attribute.
    """

    def __init__(self, info: Dict[str, Any]) -> None:
        self.info: Dict[str, Any] = info
        self.kind: str = info["kind"]
        self.text: str = info["text"]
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


def check(path: ScenarioLike, overrides: Overrides = None, *, allow_large: bool = False) -> CheckResult:
    """Validate a scenario file (with ``overrides``) or a campaign file, as ``rlv-sim check``.

    Raises ``ValueError`` naming the file, line, column and field of what is wrong and what to
    write instead, and ``FileNotFoundError`` for a missing file; each carries what failed as
    ``kind``, ``file``, ``field``, ``line`` and ``column`` (see :mod:`rlvsim._errors`).
    ``allow_large`` accepts a scenario above the size limits (samples, RK4 steps, output bytes).
    """
    source, dict_json = scenario_source(path)
    raw = _native.check(source, overrides_pairs(overrides), flag("allow_large", allow_large), dict_json)
    return CheckResult(json.loads(raw))
