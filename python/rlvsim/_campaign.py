"""A Monte Carlo campaign run (:func:`campaign`) and its results folder
(:class:`CampaignResult`)."""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Callable, Dict, List, Optional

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


Progress = Callable[[int, int, int], Any]


def campaign(
    path: PathLike,
    out: Optional[PathLike] = None,
    *,
    jobs: int = 0,
    runs: Optional[int] = None,
    progress: Optional[Progress] = None,
) -> CampaignResult:
    """Run a Monte Carlo campaign file, as ``rlv-sim campaign``: its first ``runs`` runs (all by
    default) on ``jobs`` threads (0: one per core; at most 1024, and never more than the runs)
    into ``out`` (a temporary folder, removed with the result, when omitted). Returns the
    :class:`CampaignResult`; its ``runs`` is the runs table.

    ``progress``, when given, is called as ``progress(done, total, failed)`` on the caller's
    thread after each chunk of runs (32 runs; the last may be shorter): ``done`` runs of
    ``total`` are written, and ``failed`` (run, design) pairs have failed a requirement so far.
    The campaign waits for it to return before it begins the next chunk, so an exception it
    raises stops the campaign right there, as a signal handler's does (below).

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
    keep = None
    if out is None:
        keep = tempfile.TemporaryDirectory(prefix="rlvsim-campaign-")
        out = keep.name
    directory, interrupted = _native.run_campaign(
        os.fspath(path), os.fspath(out), int(jobs), None if runs is None else int(runs), progress
    )
    result = CampaignResult(directory, keep)
    if interrupted:
        done = result.manifest["runs_done"]
        raise CampaignInterrupted(
            f"campaign interrupted: the {done} runs done are written in {directory}", result
        )
    return result
