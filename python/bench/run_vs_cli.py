"""rlvsim.run against the rlv-sim command on the same scenario: the time of the run.

    python python/bench/run_vs_cli.py --cli target/release/rlv-sim [--repeat 5] [scenario]

Both sides time the same loop the same way (the summary's ``performance.wall_time_s``: the
closed loop with its full-rate metrics, from the first sample to the last): the CLI with
``--format none`` (no trajectory file), Python without the trajectory (``trajectory=False``) and
with it (every ``log_every``-th row kept in memory and handed over as NumPy arrays). The whole
call as Python sees it (reading and building the scenario, the arrays) is given too. Each figure
is the fastest of ``--repeat`` runs: on a shared machine, wall time varies by ±10 % or more.
Prints a markdown table (docs/performance.md, "Python").
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

import rlvsim

ROOT = Path(__file__).resolve().parents[2]


def cli_run(cli: str, scenario: Path) -> float:
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(
            [cli, "run", str(scenario), "--out", out, "--format", "none"],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        summary = json.loads((Path(out) / "summary.json").read_text(encoding="utf-8"))
    return float(summary["performance"]["wall_time_s"])


def python_run(scenario: Path, trajectory: bool) -> tuple:
    t0 = time.perf_counter()
    result = rlvsim.run(scenario, trajectory=trajectory)
    call = time.perf_counter() - t0
    return float(result.summary["performance"]["wall_time_s"]), call


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", required=True, help="the rlv-sim binary (a release build)")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper.ron"))
    args = parser.parse_args()
    scenario = Path(args.scenario)

    cli = min(cli_run(args.cli, scenario) for _ in range(args.repeat))
    bare = [python_run(scenario, False) for _ in range(args.repeat)]
    full = [python_run(scenario, True) for _ in range(args.repeat)]
    rows = [
        ("rlv-sim run --format none", cli, None),
        ("rlvsim.run(trajectory=False)", min(b[0] for b in bare), min(b[1] for b in bare)),
        ("rlvsim.run() (trajectory as arrays)", min(f[0] for f in full), min(f[1] for f in full)),
    ]
    print(f"{scenario.name}, fastest of {args.repeat}:\n")
    print("| | run (summary wall time), s | vs the CLI | whole call, s |")
    print("|---|---|---|---|")
    for name, run, call in rows:
        ratio = f"{run / cli:.3f}"
        whole = "" if call is None else f"{call:.4f}"
        print(f"| `{name}` | {run:.4f} | {ratio} | {whole} |")


if __name__ == "__main__":
    main()
