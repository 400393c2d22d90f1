"""rlvsim.run(controller=...): a controller written in Python receives the blocks' view of each
sample (the measured state, the model terms there, the nominal inertia, the command, the
estimates, the time), its moment command drives the scenario's loop, and what it raises stops
the run and is raised."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rlvsim
from support import PAPER, ROOT, SHORT

REALISTIC = ROOT / "scenarios" / "realistic" / "proposed.ron"


class CascadedPI:
    """w_d = G_Ω⁻¹ (Ω̇_d + k_Ω e_Ω − F_Ω − d̂_Ω); u = J (k_w e_w + k_i ∫ e_w − G_w w − d̂_w),
    from the view alone (J = inertia_kgm2, which is F_w⁻¹)."""

    def __init__(self, h: float) -> None:
        self.h, self.integral, self.views = h, np.zeros(3), []

    def __call__(self, view: dict) -> tuple:
        self.views.append(view)
        omega = np.array([view["alpha_rad"], view["beta_rad"], view["mu_rad"]])
        w = np.array([view["p_radps"], view["q_radps"], view["r_radps"]])
        cmd = np.array([view[f"{c}_cmd_rad"] for c in ("alpha", "beta", "mu")])
        cmd_dot = np.array([view[f"{c}_cmd_dot_radps"] for c in ("alpha", "beta", "mu")])
        g_omega, f_omega = np.array(view["g_omega"]), np.array(view["f_omega"])
        w_d = np.linalg.solve(g_omega, cmd_dot + 2.0 * (cmd - omega) - f_omega - np.array(view["d_omega_hat"]))
        e_w = w_d - w
        self.integral += self.h * e_w
        drift = np.array(view["g_w"]) @ w + np.array(view["d_w_hat"])
        u = np.array(view["inertia_kgm2"]) @ (20.0 * e_w + 100.0 * self.integral - drift)
        return (float(u[0]), float(u[1]), float(u[2]))


def test_a_python_controller_flies_the_loop_on_the_blocks_view() -> None:
    c = CascadedPI(0.001)
    five = {"duration_s": 5.0}
    r = rlvsim.run(PAPER, five, controller=c)
    assert r.completed and len(c.views) == 5000
    view = c.views[0]
    assert view["t_s"] == 0.0 and set(view) >= {"g_omega", "f_w", "inertia_kgm2", "d_w_hat"}
    # The nominal inertia is F_w⁻¹.
    assert np.allclose(np.array(view["inertia_kgm2"]) @ np.array(view["f_w"]), np.eye(3), atol=1e-12)
    # Its commands drove the loop: the trajectory's moment is the controller's, not the design's.
    paper = rlvsim.run(PAPER, five)
    assert r.summary["channels"] != paper.summary["channels"]
    assert not np.array_equal(r.trajectory["roll_moment_cmd_nm"], paper.trajectory["roll_moment_cmd_nm"])
    # And it tracks: every channel settles (β from 28.65°) and its error after settling is below
    # a tenth of a degree.
    for ch in r.summary["channels"]:
        assert isinstance(ch["settle_time_s"], float), ch
        assert isinstance(ch["rms_error_deg"], float) and ch["rms_error_deg"] < 0.1, ch


def test_the_view_is_what_the_sensors_read() -> None:
    c = CascadedPI(0.001)
    r = rlvsim.run(REALISTIC, {"duration_s": 0.05}, controller=c)
    truth = r.trajectory
    # The realistic loop's sensors are noisy, biased and delayed: the view is not the truth.
    seen = [v["alpha_rad"] for v in c.views[:: 10]]
    assert len(seen) == len(truth["alpha_rad"])
    assert any(abs(a - b) > 1e-6 for a, b in zip(seen, truth["alpha_rad"]))


def test_what_the_controller_raises_stops_the_run_and_is_raised() -> None:
    calls = []

    def failing(view: dict) -> tuple:
        calls.append(view["t_s"])
        if len(calls) == 5:
            raise ZeroDivisionError("the controller's own mistake")
        return (0.0, 0.0, 0.0)

    with pytest.raises(ZeroDivisionError, match="own mistake"):
        rlvsim.run(PAPER, SHORT, controller=failing)
    assert len(calls) == 5


@pytest.mark.parametrize("returned", [(1.0, 2.0), "LMN", (0.0, float("nan"), 0.0)])
def test_a_return_that_is_not_a_moment_is_refused(returned: object) -> None:
    with pytest.raises((TypeError, ValueError), match="three"):
        rlvsim.run(PAPER, SHORT, controller=lambda view: returned)


def test_a_controller_that_is_not_callable_is_refused() -> None:
    with pytest.raises(TypeError, match="controller"):
        rlvsim.run(PAPER, SHORT, controller=42)


def pi_campaign(tmp_path: Path, runs: int, more: str = "") -> Path:
    """The paper's case cut to 0.5 s and a copy of it named `pi`, over `runs` runs of an
    initial sideslip (and the dispersions `more`)."""
    text = PAPER.read_text(encoding="utf-8").replace("duration_s: 40.0", "duration_s: 0.5")
    (tmp_path / "paper.ron").write_text(text, encoding="utf-8")
    (tmp_path / "pi.ron").write_text('Scenario(base: "paper.ron", name: "pi")', encoding="utf-8")
    path = tmp_path / "campaign.ron"
    path.write_text(
        f"""Campaign(
    name: "python-pi",
    scenarios: ["paper.ron", "pi.ron"],
    runs: {runs},
    seed: 2,
    dispersions: [
        (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
        {more}
    ],
    requirements: [Completes(name: "completes")],
)""",
        encoding="utf-8",
    )
    return path


def test_a_python_controller_flies_a_design_of_a_campaign(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    made = []

    def factory() -> CascadedPI:
        made.append(1)
        return CascadedPI(0.001)

    result = rlvsim.campaign(pi_campaign(tmp_path, 4), tmp_path / "out", jobs=2, controllers={"pi": factory})
    (entry,) = result.manifest["controllers"]
    assert entry["design"] == "pi"
    assert entry["controller"].startswith("Python ")
    assert ".test_a_python_controller_flies_a_design_of_a_campaign.<locals>.factory, source SHA-256 " in entry["controller"]
    # A fresh controller for each run of the design (and for the runs that judged the
    # dispersion's effect before the campaign).
    assert len(made) >= 4
    rows = result.runs.to_pylist()
    rms = "m.channels.beta.rms_error_deg"
    for run in range(4):
        (paper,) = [r for r in rows if r["run"] == run and r["design"] == "paper"]
        (pi,) = [r for r in rows if r["run"] == run and r["design"] == "pi"]
        assert paper["d.beta0"] == pi["d.beta0"]
        # The design's row is the run of its scenario with the Python controller, bit for bit.
        alone = rlvsim.run(tmp_path / "pi.ron", {"initial.beta_deg": pi["d.beta0"]}, controller=CascadedPI(0.001))
        assert alone.summary["channels"][1]["rms_error_deg"] == pi[rms]
        assert paper[rms] != pi[rms]


def test_what_a_campaigns_controller_raises_stops_it_and_is_raised(tmp_path: Path) -> None:
    def failing() -> object:
        first = []

        def controller(view: dict) -> tuple:
            first.append(view["beta_rad"]) if not first else None
            # Only between the dispersion's ends (20° and 35°), which the check runs first.
            if view["t_s"] > 0.1 and np.radians(20.5) < first[0] < np.radians(34.5):
                raise ZeroDivisionError("the controller's own mistake")
            return (0.0, 0.0, 0.0)

        return controller

    # One run, which raises: it is abandoned, not written as a stopped run.
    with pytest.raises(ZeroDivisionError, match="own mistake"):
        rlvsim.campaign(pi_campaign(tmp_path, 1), tmp_path / "out", jobs=1, controllers={"pi": failing})
    manifest = rlvsim.CampaignResult(str(tmp_path / "out")).manifest
    assert not manifest["complete"] and manifest["runs_done"] == 0
    # Forty runs on two threads: the chunk under way is abandoned.
    with pytest.raises(ZeroDivisionError, match="own mistake"):
        rlvsim.campaign(pi_campaign(tmp_path, 40), tmp_path / "forty", jobs=2, controllers={"pi": failing})
    assert not rlvsim.CampaignResult(str(tmp_path / "forty")).manifest["complete"]
    calls = []

    def factory() -> object:
        calls.append(1)
        if len(calls) > 2:
            raise RuntimeError("the factory's own mistake")
        return lambda view: (0.0, 0.0, 0.0)

    with pytest.raises(RuntimeError, match="factory's own mistake"):
        rlvsim.campaign(pi_campaign(tmp_path, 4), tmp_path / "other", controllers={"pi": factory})
    with pytest.raises(TypeError, match="factory must return the run's controller"):
        rlvsim.campaign(pi_campaign(tmp_path, 4), tmp_path / "third", controllers={"pi": lambda: 42})


def test_a_campaigns_controllers_are_checked_before_anything_runs(tmp_path: Path) -> None:
    gain = '(name: "l0", path: "controller.outer_surface.l0", distribution: Uniform(low: 0.9, high: 1.0)),'
    with pytest.raises(ValueError, match="controller section, which does not run"):
        rlvsim.campaign(pi_campaign(tmp_path, 4, gain), tmp_path / "out", controllers={"pi": lambda: CascadedPI(0.001)})
    with pytest.raises(ValueError, match="`own`, which is not a design of this campaign"):
        rlvsim.campaign(pi_campaign(tmp_path, 4), tmp_path / "out", controllers={"own": lambda: CascadedPI(0.001)})
    with pytest.raises(TypeError, match="controllers"):
        rlvsim.campaign(pi_campaign(tmp_path, 4), tmp_path / "out", controllers={"pi": 42})  # type: ignore[dict-item]
    with pytest.raises(TypeError, match="controllers"):
        rlvsim.campaign(pi_campaign(tmp_path, 4), tmp_path / "out", controllers=[("pi", CascadedPI)])  # type: ignore[arg-type]


def test_in_surface_actuation_a_controller_may_command_the_surfaces() -> None:
    surfaces = ROOT / "scenarios" / "paper-surfaces.ron"
    wanted = (0.01, -0.02, 0.005)
    r = rlvsim.run(surfaces, {"duration_s": 0.05, "log_every": 1}, controller=lambda view: {"deflections_rad": wanted})
    t = r.trajectory
    # Held at every sample (a computation delay line starts full of the first command).
    for name, want in zip(("delta_a_rad", "delta_f_rad", "delta_t_rad"), wanted):
        assert np.all(t[name] == want), (name, t[name][:3])
    # The moment command recorded is what they make, not the zero the controller left.
    assert np.all(np.abs(t["pitch_moment_cmd_nm"]) > 0.0)
    # Paper actuation applies a moment: the run stops, saying so.
    with pytest.raises(rlvsim.ControlStopped, match="does not take"):
        rlvsim.run(PAPER, SHORT, controller=lambda view: {"deflections_rad": wanted})
    with pytest.raises(TypeError, match="deflections_rad"):
        rlvsim.run(surfaces, SHORT, controller=lambda view: {"deflection": wanted})
