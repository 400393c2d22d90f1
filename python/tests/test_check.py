"""rlvsim.check: the gain audit of a scenario (with overrides) or a campaign, its cost, and the
text rlv-sim check prints."""

from __future__ import annotations

import math
import subprocess

import rlvsim
from support import CAMPAIGN, CLI, PAPER, needs_cli


def test_check_gives_the_gain_audit() -> None:
    c = rlvsim.check(PAPER)
    assert c.kind == "scenario" and c.samples == 40_000 and c.name == "paper"
    theorems = [a.theorem for a in c.audits]
    assert any("Theorem 1" in t for t in theorems) and any("Theorem 2" in t for t in theorems)
    assert any("Theorem 3" in t for t in theorems)
    for a in c.audits:
        assert a.conditions and a.holds == all(x.holds for x in a.conditions)
        assert a.invalid_bounds == [] and all(math.isfinite(v) for v in a.bounds.values())
        for x in a.conditions:
            assert x.relation in (">", ">=")
            assert x.holds == ((x.lhs > x.rhs) if x.relation == ">" else (x.lhs >= x.rhs))


def test_the_cost_is_the_budgets_fields() -> None:
    cost = rlvsim.check(PAPER).cost
    assert cost == {
        "samples": 40_000,
        "plant_substeps": 1,
        "rk4_steps": 40_000,
        "filter_substeps": 1,
        "filter_steps": 40_000,
        "output_rows": 4_000,
        "output_bytes": cost["output_bytes"],
        "memory_bytes": cost["memory_bytes"],
    }
    assert 0 < cost["output_bytes"] < 2**30 and cost["memory_bytes"] > 0
    assert rlvsim.check(PAPER, {"duration_s": 2.0}).cost["samples"] == 2000


def test_check_audits_the_gains_an_override_sets() -> None:
    # λ₂ of the outer loop far below (2 B_Ω)^{1/2}: Theorem 2's condition fails, and says so.
    c = rlvsim.check(PAPER, {"controller.outer_reaching.lambda2": 1e-6})
    failing = [x for a in c.audits for x in a.conditions if not x.holds]
    assert failing and not c.holds


def test_check_a_campaign() -> None:
    c = rlvsim.check(CAMPAIGN)
    assert c.kind == "campaign" and c.runs >= 1000
    assert c.designs and c.dispersions and c.requirements
    # Its audits are each design's scenario's, as checking that file gives them.
    for d in c.designs:
        alone = rlvsim.check(d["file"])
        assert [a["theorem"] for a in d["audits"]] == [a.theorem for a in alone.audits]
        assert [a["holds"] for a in d["audits"]] == [a.holds for a in alone.audits]
        assert d["samples"] == alone.samples
    assert len(c.audits) == sum(len(d["audits"]) for d in c.designs) > 0
    # A requirement on metrics names those it matches.
    assert any(r["metrics"] for r in c.requirements)


@needs_cli
def test_the_text_is_what_the_cli_prints() -> None:
    scenario = subprocess.run([CLI, "check", str(PAPER)], capture_output=True, text=True, check=True)
    assert rlvsim.check(PAPER).text == scenario.stdout
    # A campaign's, without the cost the command measures on a short run of each design.
    campaign = subprocess.run([CLI, "check", str(CAMPAIGN)], capture_output=True, text=True, check=True)
    *lines, cost = campaign.stdout.splitlines(keepends=True)
    assert cost.startswith("  cost: ")
    assert rlvsim.check(CAMPAIGN).text == "".join(lines)
