"""Bad input raises, never crashes: each failure is the right exception class with what failed as
its attributes (kind, file, field, line, column), and its message is the CLI's."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rlvsim
from support import CLI, PAPER, SHORT, needs_cli, raises, without_wall_time, write


def test_a_malformed_scenario_is_a_value_error_with_file_line_column(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8").replace("sample_time_s: 0.001", "sample_time_s: -0.001")
    bad = write(tmp_path, "bad.ron", text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "sample_time_s" in l)
    for call in (rlvsim.run, rlvsim.check, rlvsim.Simulation):
        with raises(ValueError, "scenario.parse", "sample_time_s", file=str(bad), line=line) as e:
            call(bad)
        # The message is located as a compiler's is (the form editors jump to).
        assert str(e.value).startswith(f"{bad}:{line}:{e.value.column}: field `sample_time_s`: ")


@needs_cli
def test_the_message_is_the_clis(tmp_path: Path) -> None:
    text = PAPER.read_text(encoding="utf-8").replace("k1: 80.0", "k1: -80.0", 1)
    bad = write(tmp_path, "negative.ron", text)
    cli = subprocess.run([CLI, "check", str(bad)], capture_output=True, text=True)
    assert cli.returncode == 2
    with raises(ValueError, "scenario.parse", "observer.Ftsmdo.attitude.k1") as e:
        rlvsim.check(bad)
    assert cli.stderr.strip() == f"error: {e.value}"


def test_mutated_scenarios_raise_value_errors_or_pass_never_crash(tmp_path: Path) -> None:
    import random

    rng = random.Random(0)
    text = PAPER.read_text(encoding="utf-8")
    alphabet = "()[],:.-+eE0123456789 \n\"abcxyz_NaNinf"
    outcomes = {"valid": 0, "ValueError": 0}
    for i in range(300):
        chars = list(text)
        for _ in range(rng.randint(1, 4)):
            at = rng.randrange(len(chars))
            action = rng.random()
            if action < 0.4:
                chars[at] = rng.choice(alphabet)
            elif action < 0.7:
                del chars[at]
            else:
                chars.insert(at, rng.choice(alphabet))
        path = write(tmp_path, f"m{i}.ron", "".join(chars))
        try:
            rlvsim.check(path)
            outcomes["valid"] += 1
        except ValueError as e:
            assert e.kind.startswith(("scenario.", "budget.")), (e.kind, str(e))
            assert e.file == str(path) and f"m{i}.ron" in str(e), str(e)
            outcomes["ValueError"] += 1
    assert outcomes["ValueError"] > 100, outcomes


def test_ron_syntax_errors_are_value_errors(tmp_path: Path) -> None:
    with raises(ValueError, "scenario.parse", "name", line=1, column=16):
        rlvsim.run(write(tmp_path, "broken.ron", "Scenario(name: "))


def test_a_missing_file_is_file_not_found(tmp_path: Path) -> None:
    absent = tmp_path / "absent.ron"
    with raises(FileNotFoundError, "scenario.io", None, file=str(absent), line=None):
        rlvsim.run(absent)
    with raises(FileNotFoundError, "scenario.io", None, file=str(absent)):
        rlvsim.Simulation(absent)


@pytest.mark.parametrize(
    "overrides, kind, field",
    [
        ({"initial.no_such_field": 1.0}, "override.unknown_field", "initial.no_such_field"),
        ({"initial.beta_deg..x": 1.0}, "override.bad_path", "initial.beta_deg..x"),
        ({"sample_time_s": float("nan")}, "override.refused", "sample_time_s"),
        ({"disturbances.inertia_scale[0]": -1.0}, "override.refused", "disturbances.inertia_scale[0]"),
        ({"name": 3.0}, "override.not_a_number", "name"),
        ({"disturbances.aero_scale[9]": 1.0}, "override.index_out_of_range", "disturbances.aero_scale[9]"),
        ({"devices.seed": 0.5}, "override.not_an_integer", "devices.seed"),
    ],
)
def test_bad_overrides_are_value_errors(overrides: dict, kind: str, field: str) -> None:
    with raises(ValueError, kind, field, file=str(PAPER)) as e:
        rlvsim.run(PAPER, overrides)
    assert str(e.value).startswith(f"{PAPER}: override: ")


@pytest.mark.parametrize(
    "overrides, field",
    [({"initial.beta_deg": b"1"}, "initial.beta_deg"), ({"initial.beta_deg": True}, "initial.beta_deg"), ([("a", 1.0)], "overrides")],
)
def test_overrides_of_the_wrong_type_are_type_errors(overrides: object, field: str) -> None:
    with raises(TypeError, "argument.type", field):
        rlvsim.run(PAPER, overrides)  # type: ignore[arg-type]


def test_an_override_as_text_is_the_value_written_in_a_file() -> None:
    # Text is read as the field's value in a scenario file: "1" is the number 1, "x1" is not one.
    as_text = rlvsim.run(PAPER, {**SHORT, "initial.beta_deg": "1"}, trajectory=False)
    as_number = rlvsim.run(PAPER, {**SHORT, "initial.beta_deg": 1.0}, trajectory=False)
    assert without_wall_time(as_text.summary) == without_wall_time(as_number.summary)
    with raises(ValueError, "override.refused", "initial.beta_deg"):
        rlvsim.run(PAPER, {"initial.beta_deg": "x1"})


def test_bad_stepping_arguments_are_value_errors() -> None:
    sim = rlvsim.Simulation(PAPER)
    for n in (0, -1, 1.5, True):
        with raises(ValueError, "argument.value", "n"):
            sim.step(n)  # type: ignore[arg-type]
    with raises(ValueError, "argument.controller", "u"):
        sim.step(u=(0.0, 0.0, 0.0))
    with raises(ValueError, "argument.value", "t"):
        sim.run_until(float("nan"))
    ext = rlvsim.Simulation(PAPER, controller="external")
    with raises(ValueError, "argument.controller", "u"):
        ext.step()
    with raises(ValueError, "argument.value", "u"):
        ext.step(u=(0.0, float("inf"), 0.0))
    with raises(ValueError, "argument.value", "u"):
        ext.step(u=(0.0, 0.0))
    with raises(ValueError, "argument.controller", None):
        ext.run_until(1.0)
    with raises(ValueError, "argument.value", "controller"):
        rlvsim.Simulation(PAPER, controller="mine")
    assert sim.sample_index == 0 and ext.sample_index == 0


@pytest.mark.parametrize(
    "u",
    ["123", b"\x01\x02\x03", iter((1.0, 2.0, 3.0)), (1.0, "2", 3.0), 5.0, {5.0: 1, 6.0: 2, 7.0: 3}, {3e5, 1e5, 2e5}],
)
def test_a_moment_command_that_is_not_three_numbers_is_a_type_error(u: object) -> None:
    ext = rlvsim.Simulation(PAPER, controller="external")
    with raises(TypeError, "argument.type", "u"):
        ext.step(u=u)  # type: ignore[arg-type]
    assert ext.sample_index == 0
    assert ext.step(u=np.array([0.0, 0.0, 0.0])) == "running"


def test_other_wrong_types_and_uses() -> None:
    sim = rlvsim.Simulation(PAPER)
    for t in ("5", None, True):
        with raises(TypeError, "argument.type", "t"):
            sim.run_until(t)  # type: ignore[arg-type]
    with pytest.raises(AttributeError):
        sim.controller = "external"  # type: ignore[misc]
    with raises(ValueError, "argument.no_trajectory", "record"):
        sim.trajectory()
    assert sim.sample_index == 0


def test_numbers_that_do_not_fit_are_value_errors_naming_the_field() -> None:
    with raises(ValueError, "argument.value", "initial.beta_deg"):
        rlvsim.run(PAPER, {"initial.beta_deg": 10**400})
    # A seed beyond 2**53 would be rounded to another seed, silently.
    with raises(ValueError, "argument.value", "devices.seed") as e:
        rlvsim.check(PAPER, {"devices.seed": 2**53 + 1})
    assert "2**53" in str(e.value)
    rlvsim.check(PAPER, {"devices.seed": 2**53})
    ext = rlvsim.Simulation(PAPER, controller="external")
    with raises(ValueError, "argument.value", "u"):
        ext.step(u=[10**400, 0, 0])
    assert ext.sample_index == 0


def test_flags_take_true_or_false_only() -> None:
    for field, call in (
        ("trajectory", lambda: rlvsim.run(PAPER, SHORT, trajectory="no")),  # type: ignore[arg-type]
        ("raise_on_stop", lambda: rlvsim.run(PAPER, SHORT, raise_on_stop="False")),  # type: ignore[arg-type]
        ("allow_large", lambda: rlvsim.check(PAPER, allow_large=1)),  # type: ignore[arg-type]
        ("record", lambda: rlvsim.Simulation(PAPER, record="yes")),  # type: ignore[arg-type]
    ):
        with raises(TypeError, "argument.type", field):
            call()


def test_the_output_limit_counts_only_a_kept_trajectory() -> None:
    long = {"duration_s": 3000.0, "log_every": 1}
    with raises(ValueError, "budget.too_large", "log_every", file=str(PAPER)) as e:
        rlvsim.check(PAPER, long)
    # The way out it names is the call's, not the command's.
    assert "allow_large=True" in str(e.value) and "--allow-large" not in str(e.value)
    with raises(ValueError, "budget.too_large", "log_every"):
        rlvsim.Simulation(PAPER, long, record=True)
    # Without a trajectory the same run is inside the limits (it is built, not run, here).
    sim = rlvsim.Simulation(PAPER, long, record=False)
    assert sim.sample_index == 0


def test_missing_files_are_file_not_found_naming_the_file(tmp_path: Path) -> None:
    absent = tmp_path / "absent.ron"
    with raises(FileNotFoundError, "file.io", file=str(absent)) as e:
        rlvsim.check(absent)
    assert str(e.value).startswith(f"{absent}: ")
    with raises(FileNotFoundError, "campaign.input", file=str(absent)):
        rlvsim.campaign(absent, tmp_path / "out")
    with raises(ValueError, "file.not_regular", file=str(tmp_path)):
        rlvsim.check(tmp_path)
    vehicle = PAPER.read_text(encoding="utf-8").replace(
        "    initial:", '    vehicle: File("gone.vehicle.ron"),\n    initial:', 1
    )
    scenario = write(tmp_path, "s.ron", vehicle)
    with raises(FileNotFoundError, "scenario.input", "vehicle", file=str(scenario)) as e:
        rlvsim.run(scenario)
    assert "gone.vehicle.ron" in str(e.value)


def test_a_malformed_vehicle_file_is_located_in_it(tmp_path: Path) -> None:
    vehicle = write(tmp_path, "bad.vehicle.ron", "Vehicle(mass: ")
    text = PAPER.read_text(encoding="utf-8").replace(
        "    initial:", f'    vehicle: File("{vehicle.name}"),\n    initial:', 1
    )
    with raises(ValueError, "scenario.vehicle", file=str(vehicle), line=1) as e:
        rlvsim.check(write(tmp_path, "s.ron", text))
    assert e.value.column is not None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="address-space limit (Linux)")
@pytest.mark.parametrize("call", ["rlvsim.run(p, o, allow_large=True)", "rlvsim.Simulation(p, o, record=True, allow_large=True)"])
def test_a_trajectory_too_large_for_memory_is_a_memory_error(call: str) -> None:
    # In a child process with its address space capped at 1 GiB above what it holds: the
    # trajectory of 90,000 s at 1 ms, every 10th sample (9e6 rows, some 7 GB), cannot be had.
    code = f"""
import resource, rlvsim
with open("/proc/self/statm") as f:
    held = int(f.read().split()[0]) * resource.getpagesize()
resource.setrlimit(resource.RLIMIT_AS, (held + 2**30, resource.RLIM_INFINITY))
p, o = {str(PAPER)!r}, {{"duration_s": 9e4}}
try:
    {call}
except MemoryError as e:
    print("MemoryError:", e.kind, e.file == p, e)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("MemoryError: memory.trajectory True "), out.stdout
    assert "log_every" in out.stdout, out.stdout
