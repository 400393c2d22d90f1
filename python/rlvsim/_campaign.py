"""A Monte Carlo campaign run (:func:`campaign`) and its results folder
(:class:`CampaignResult`)."""

from __future__ import annotations

import hashlib
import inspect
import json
import os
import tempfile
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._common import PathLike
from ._errors import CampaignInterrupted, argument_type, argument_value, described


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
                raise described(
                    ValueError,
                    f"{path}: not a campaign manifest ({e})",
                    "campaign.results",
                    file=path,
                ) from None
        missing = [
            k
            for k in ("campaign", "runs_done", "tallies")
            if not isinstance(self.manifest, dict) or k not in self.manifest
        ]
        if missing:
            raise described(
                ValueError,
                f"{path}: not a campaign manifest (no {', '.join(missing)}): give the folder "
                "`rlv-sim campaign` or rlvsim.campaign wrote",
                "campaign.results",
                file=path,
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


#: ``progress(done, total, failed)``, or with a fourth parameter ``by_design``.
Progress = Callable[..., Any]

#: What flies a design of a campaign: a factory called with no arguments at the start of each
#: run for that run's controller (a callable ``view -> (L, M, N)``, as :func:`run` takes), or
#: ``(factory, description)`` to say what the manifest records of it.
ControllerFactory = Union[Callable[[], Any], Tuple[Callable[[], Any], str]]


def _progress_adapter(progress: Callable[..., Any]) -> Callable[[int, int, int, Dict[str, int]], Any]:
    """The native callback, which gives (done, total, failed runs, failed runs by design), for a
    ``progress`` of three parameters or of four (or ``*args``)."""
    try:
        params = inspect.signature(progress).parameters.values()
        four = any(p.kind is p.VAR_POSITIONAL for p in params) or sum(
            p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params
        ) >= 4
    except (TypeError, ValueError):
        four = False
    if four:
        return progress
    return lambda done, total, failed, by_design: progress(done, total, failed)


def _described_controllers(controllers: Mapping[str, ControllerFactory]) -> List[Tuple[str, str, Any]]:
    """(design, description, factory) for each supplied design: the description given, or the
    factory's qualified name with the SHA-256 of its source where Python has it."""
    if not isinstance(controllers, Mapping):
        raise argument_type(
            f"controllers: expected a dict of design name -> controller factory, got {type(controllers).__name__}",
            "controllers",
        )
    out = []
    for design, value in controllers.items():
        if not isinstance(design, str):
            raise argument_type(f"controllers: a design is named by its scenario's name (a str), got {design!r}", "controllers")
        factory, description = value if isinstance(value, tuple) and len(value) == 2 else (value, None)
        if not callable(factory):
            raise argument_type(
                f"controllers[{design!r}]: expected a factory called at the start of each run for its "
                f"controller (lambda: my_controller), got {type(factory).__name__}",
                "controllers",
            )
        if description is None:
            name = f"{getattr(factory, '__module__', None) or '?'}.{getattr(factory, '__qualname__', type(factory).__name__)}"
            try:
                source = inspect.getsource(factory)
                description = f"Python {name}, source SHA-256 {hashlib.sha256(source.encode()).hexdigest()[:16]}"
            except (OSError, TypeError):
                description = f"Python {name} (source not available)"
        elif not isinstance(description, str):
            raise argument_type(f"controllers[{design!r}]: the description must be a str, got {description!r}", "controllers")
        out.append((design, description, factory))
    return out


def campaign(
    path: PathLike,
    out: Optional[PathLike] = None,
    *,
    jobs: int = 0,
    runs: Optional[int] = None,
    progress: Optional[Progress] = None,
    controllers: Optional[Mapping[str, ControllerFactory]] = None,
) -> CampaignResult:
    """Run a Monte Carlo campaign file, as ``rlv-sim campaign``: its first ``runs`` runs (all by
    default) on ``jobs`` threads (0: one per core; at most 1024, and never more than the runs)
    into ``out`` (a temporary folder, removed with the result, when omitted). Returns the
    :class:`CampaignResult`; its ``runs`` is the runs table.

    ``progress``, when given, is called as ``progress(done, total, failed)`` on the caller's
    thread after each run: ``done`` runs of ``total`` are computed (they are written by chunks of
    32), and in ``failed`` of them at least one design failed a requirement; a callable of four
    parameters is also given, as ``by_design``, the runs each design failed so far (a dict by
    design name), as the command's progress bar counts them. The campaign's
    runner waits for it to return, so an exception it raises stops the campaign there, as a
    signal handler's does (below): the chunks written stay, the chunk under way is abandoned.

    ``controllers`` flies designs with controllers written in Python: ``{"design": factory}``,
    the design named by its scenario's ``name``, ``factory()`` called at the start of each of its
    runs for that run's controller, a callable that takes the blocks' view and returns (L, M, N)
    as :func:`run`'s ``controller`` does (``lambda: CascadedPI(0.001)``; a fresh one per run, as
    runs go on in parallel threads). The design keeps its scenario's plant, observer, sensors,
    devices, dispersions and metrics; its scenario's controller and filter sections do not run,
    and a dispersion of them is refused. The manifest records each supplied design with the
    factory's qualified name and the SHA-256 of the factory's own source (a lambda's line; not
    the code it calls: give ``(factory, "description")`` to record a version). The first exception a controller or factory raises stops
    the campaign at once and is raised; the chunks done before are written.

    The GIL is released while it runs; Ctrl-C stops it between two chunks of runs and raises
    :class:`CampaignInterrupted` (a ``KeyboardInterrupt``) whose ``result`` holds the runs done
    (running the campaign again gives the same runs, the rest with them; ``rlv-sim campaign
    resume`` is for sharded campaigns); once the last chunk has begun, the campaign completes
    and is returned. Another exception that a signal handler (or ``progress``) raises stops it
    the same way (the runs done are written) and is raised as it is. ``out`` is a new or empty
    folder or an earlier campaign's results folder; one that holds a ``runs.csv`` or
    ``manifest.json`` of no campaign is refused (``ValueError``), so nothing of the user's is
    replaced. Bad input raises as for :func:`check`.
    """
    for name, value, least in (("jobs", jobs, 0), ("runs", runs, 1)):
        if value is None and name == "runs":
            continue
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise argument_value(f"{name}: expected a whole number ≥ {least}, got {value!r}", name)
    # Beyond the native integers (the thread limit itself is the library's, checked there).
    if jobs >= 2**64:
        raise argument_value(
            f"jobs: {jobs} threads is more than can be counted; 0 gives one per core", "jobs"
        )
    if runs is not None and runs >= 2**64:
        raise argument_value(
            f"runs: {runs} is more runs than a campaign can count (below 2**64)", "runs"
        )
    if progress is not None and not callable(progress):
        raise argument_type(
            f"progress: expected a callable progress(done, total, failed), got {progress!r}",
            "progress",
        )
    supplied = [] if controllers is None else _described_controllers(controllers)
    told = None if progress is None else _progress_adapter(progress)
    keep = None
    if out is None:
        keep = tempfile.TemporaryDirectory(prefix="rlvsim-campaign-")
        out = keep.name
    directory, interrupted = _native.run_campaign(
        os.fspath(path), os.fspath(out), int(jobs), None if runs is None else int(runs), told, supplied
    )
    result = CampaignResult(directory, keep)
    if interrupted:
        done = result.manifest["runs_done"]
        raise CampaignInterrupted(
            f"campaign interrupted: the {done} runs done are written in {directory}", result
        )
    return result
