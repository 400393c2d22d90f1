"""Quick start: the paper's case (Section 4) from Python.

    python examples/python/quickstart.py [--plot FILE]

Runs scenarios/paper.ron, prints the gain audit and the tracking errors, and with Matplotlib
installed (``pip install "./python[plot]"``) plots the attitude against its command (the
paper's Fig. 1) into out/quickstart/attitude.png, or FILE.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

import rlvsim

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper.ron"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", type=Path, help="write the figure to this file (PNG, SVG, ...)")
    args = parser.parse_args()

    audit = rlvsim.check(PAPER)
    print(f"{PAPER.name}: {audit.samples} samples; gain conditions:")
    for a in audit.audits:
        print(f"  {'holds' if a.holds else 'FAILS'}  {a.theorem}")

    result = rlvsim.run(PAPER)
    s = result.summary
    print(f"run: {s['samples']} samples in {s['performance']['wall_time_s']:.3f} s")
    for c in s["channels"]:
        print(f"  {c['name']:>5}: RMS error {c['rms_error_deg']:.4f} deg, settled at {c['settle_time_s']:.3f} s")

    t = result.trajectory
    worst = max(np.max(np.abs(t[f"{x}_rad"] - t[f"{x}_cmd_rad"])[t["t_s"] >= 5.0]) for x in ("alpha", "beta", "mu"))
    print(f"  largest error after 5 s: {math.degrees(worst):.4f} deg")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(
            'no figure: Matplotlib is not installed (pip install "./python[plot]" adds it)',
            file=sys.stderr,
        )
        return
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 6))
    for ax, x, label in zip(axes, ("alpha", "beta", "mu"), ("α", "β", "μ")):
        ax.plot(t["t_s"], np.degrees(t[f"{x}_rad"]), label=label)
        ax.plot(t["t_s"], np.degrees(t[f"{x}_cmd_rad"]), "--", label=f"{label} command")
        ax.set_ylabel(f"{label}, deg")
        ax.legend(loc="upper right")
    axes[-1].set_xlabel("t, s")
    fig.suptitle("Attitude tracking, scenarios/paper.ron")
    fig.tight_layout()
    out = args.plot or ROOT / "out" / "quickstart" / "attitude.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
