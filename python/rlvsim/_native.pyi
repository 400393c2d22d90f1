"""Type stubs of the extension module ``rlvsim._native`` (python/src/).

The public API is :mod:`rlvsim`; these functions are what it wraps.

Every exception these functions raise for bad input (``ValueError``, ``FileNotFoundError``,
``PermissionError``, ``OSError``, ``MemoryError``) carries what failed as attributes (see
:mod:`rlvsim._errors`): ``kind: str`` (the error type and its variant, ``"scenario.parse"``,
``"override.unknown_field"``, ``"budget.too_large"``, ``"campaign.selection"``, …), and
``file: Optional[str]``, ``field: Optional[str]``, ``line: Optional[int]``,
``column: Optional[int]`` (``None`` where the error does not know them).
"""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
COLUMNS: List[str]
UNITS: List[str]
STATE: List[str]

def run(
    path: str,
    overrides: Sequence[Tuple[str, Union[float, str]]] = ...,
    trajectory: bool = ...,
    allow_large: bool = ...,
    controller: Optional[Callable[[Dict[str, Any]], Any]] = ...,
    dict: Optional[str] = ...,
) -> Dict[str, Any]:
    """``{"summary": JSON text, "trajectory": {column: float64 array} or None}``. With ``dict``
    (a scenario dict's JSON text), the scenario is the dict's, ``path`` its name in errors."""

def check(
    path: str,
    overrides: Sequence[Tuple[str, Union[float, str]]] = ...,
    allow_large: bool = ...,
    dict: Optional[str] = ...,
) -> str:
    """The JSON text of the check of a scenario or a campaign (``rlv_sim::check::ScenarioCheck``,
    ``rlv_campaign::CampaignCheck``) with ``"kind"`` (``"scenario"`` or ``"campaign"``) and
    ``"text"`` (what ``rlv-sim check`` prints; a campaign's without its measured cost). A
    scenario's ``"cost"`` is the budget's fields: ``samples``, ``plant_substeps``,
    ``rk4_steps``, ``filter_substeps``, ``filter_steps``, ``output_rows``, ``output_bytes``,
    ``memory_bytes``. Each audit has ``theorem``, ``bounds``, ``holds``, ``invalid_bounds``
    and ``conditions`` (a value that is not a finite number is ``null``)."""

def run_campaign(
    path: str,
    out: str,
    jobs: int = ...,
    runs: Optional[int] = ...,
    progress: Optional[Callable[[int, int, int, Dict[str, int]], Any]] = ...,
    controllers: List[Tuple[str, str, Any]] = ...,
) -> Tuple[str, bool]:
    """Runs a campaign into ``out``; returns the results folder and whether Ctrl-C stopped it.
    ``progress(done, total, failed_runs, failed_by_design)`` is called on the caller's thread
    after each run, the
    campaign waiting for it to return; an exception it raises stops the campaign there and
    is raised (a ``KeyboardInterrupt`` as the stopped result: ``(folder, True)``).
    ``controllers`` lists (design, description, factory): the design is flown by the controller
    ``factory()`` returns for each run; the first exception one raises is raised."""

def scenario_json(path: str) -> str:
    """The scenario file at ``path`` (its bases merged) as the JSON text of its dict."""

def start_simulation(
    path: str,
    overrides: Sequence[Tuple[str, Union[float, str]]] = ...,
    record: bool = ...,
    allow_large: bool = ...,
    dict: Optional[str] = ...,
) -> Tuple[Optional[NativeSimulation], Optional[str]]:
    """``(simulation, None)``, or ``(None, stop JSON)`` when the loop cannot start."""

def reproduction_check(
    root: Optional[str] = ...,
    scenarios: Optional[Sequence[str]] = ...,
    perturbation: Optional[float] = ...,
) -> List[Dict[str, Optional[str]]]:
    """The findings of the reproduction's check of ``root`` (``None``: the nearest folder from
    the current one up holding ``scenarios/paper.ron``), each ``{"kind", "text", "scenario",
    "path", "committed", "now", "rule"}``: the whole check, or with ``scenarios`` (files
    relative to ``root``) their data alone, their disturbances scaled by ``perturbation``."""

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
