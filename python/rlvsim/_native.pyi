"""Type stubs of the extension module ``rlvsim._native`` (python/src/lib.rs).

The public API is :mod:`rlvsim`; these functions are what it wraps.
"""

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
COLUMNS: List[str]
UNITS: List[str]
STATE: List[str]

def run(
    path: str,
    overrides: Sequence[Tuple[str, float]] = ...,
    trajectory: bool = ...,
    allow_large: bool = ...,
) -> Dict[str, Any]:
    """``{"summary": JSON text, "trajectory": {column: float64 array} or None}``."""

def check(
    path: str,
    overrides: Sequence[Tuple[str, float]] = ...,
    allow_large: bool = ...,
) -> Dict[str, Any]:
    """The check of a scenario (``kind == "scenario"``, with ``audits``) or a campaign."""

def run_campaign(
    path: str, out: str, jobs: int = ..., runs: Optional[int] = ...
) -> Tuple[str, bool]:
    """Runs a campaign into ``out``; returns the results folder and whether Ctrl-C stopped it."""

def start_simulation(
    path: str,
    overrides: Sequence[Tuple[str, float]] = ...,
    record: bool = ...,
    allow_large: bool = ...,
) -> Tuple[Optional[NativeSimulation], Optional[str]]:
    """``(simulation, None)``, or ``(None, stop JSON)`` when the loop cannot start."""

class NativeSimulation:
    @property
    def status(self) -> str: ...
    @property
    def time(self) -> float: ...
    @property
    def sample_index(self) -> int: ...
    @property
    def sample_time(self) -> float: ...
    @property
    def samples(self) -> int: ...
    def step(self, n: int = ...) -> str: ...
    def step_with_input(self, u: Tuple[float, float, float], n: int = ...) -> str: ...
    def run_until(self, t: float) -> str: ...
    def state(self) -> Dict[str, float]: ...
    def last(self) -> Optional[Dict[str, float]]: ...
    def measured(self) -> Optional[Dict[str, float]]: ...
    def reference(self) -> Dict[str, float]: ...
    def stop(self) -> Optional[str]: ...
    def summary(self) -> str: ...
    def trajectory(self) -> Dict[str, npt.NDArray[np.float64]]: ...
