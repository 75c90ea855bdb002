"""The `fsm-engine` command: validate and run, exit codes, errors without tracebacks."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from fsm_engine.cli import main
from tests.paths import ROOT

ROBOT = str(ROOT / "machines" / "obstacle_avoider.yaml")


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(args), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_validate_accepts_the_shipped_machine() -> None:
    status, out, err = cli("validate", ROBOT)
    assert (status, err) == (0, "")
    assert "ok (obstacle_avoider: 6 states, 7 transitions)" in out


def test_validate_reports_every_file_and_exits_2(tmp_path: Path) -> None:
    text = Path(ROBOT).read_text(encoding="utf-8")
    broken = write(
        tmp_path,
        "broken.yaml",
        text.replace("Turn_left:    {", "Turn_Left:    {").replace(
            "Right_motor: Forward}}", "Right_motor: Froward}}"
        ),
    )
    status, out, err = cli("validate", broken, ROBOT)
    assert status == 2
    assert "obstacle_avoider.yaml: ok" in out
    lines = err.splitlines()
    assert len(lines) >= 3
    assert all(line.startswith(f"{broken}:") for line in lines)
    assert "Traceback" not in err
    assert any("'Froward'" in line and "did you mean 'Forward'?" in line for line in lines)
    assert any("'Turn_left'" in line and "E201" in line for line in lines)


def test_validate_of_a_missing_file_is_a_one_line_error(tmp_path: Path) -> None:
    status, _, err = cli("validate", str(tmp_path / "nope.yaml"))
    assert status == 2
    assert err.count("\n") == 1
    assert "nope.yaml" in err


def test_run_without_arguments_runs_the_demo() -> None:
    status, out, err = cli("run", "--format", "jsonl")
    assert (status, err) == (0, "")
    records = [json.loads(line) for line in out.splitlines()]
    assert records[-1]["tick"] == 100
    assert {r["state"] for r in records} == {
        "Start",
        "Move_forward",
        "Obstacle",
        "Move_back",
        "Turn_right",
    }


def test_run_ticks_counts_ticks_after_tick_0() -> None:
    _, out, _ = cli("run", ROBOT, "--ticks", "5", "--format", "jsonl")
    assert [json.loads(line)["tick"] for line in out.splitlines()] == [0, 1, 2, 3, 4, 5]


def test_run_until_is_in_seconds() -> None:
    _, out, _ = cli("run", ROBOT, "--until", "0.35", "--format", "jsonl")
    assert [json.loads(line)["t"] for line in out.splitlines()] == [0.0, 0.1, 0.2, 0.3]


def test_run_of_a_machine_without_inputs_uses_the_declared_defaults() -> None:
    _, out, _ = cli("run", ROBOT, "--until", "20", "--format", "jsonl")
    states = {json.loads(line)["state"] for line in out.splitlines()}
    assert states == {"Start", "Move_forward"}


def test_run_table_shows_the_ticks_where_something_happens() -> None:
    status, out, _ = cli("run", "--format", "table")
    assert status == 0
    lines = out.splitlines()
    assert lines[0].split()[:3] == ["tick", "t", "(s)"]
    ticks = [int(line.split()[0]) for line in lines[1:]]
    assert ticks == [0, 30, 40, 45, 50, 58, 80, 85, 90, 95, 100]
    assert "Start -> Move_forward [after 3s]" in lines[2]
    assert "drew Rnd_num_generator=0" in lines[5]
    widths = {line.index("Move_") for line in lines if "Move_" in line.split()[2]}
    assert len(widths) == 1  # aligned


def test_run_csv_has_a_column_per_signal() -> None:
    _, out, _ = cli("run", "--format", "csv", "--ticks", "1")
    assert out.splitlines() == [
        "tick,t,state,Left_motor,Right_motor,Obstacle_detector,Rnd_num_generator,fired",
        "0,0.0,Start,Stop,Stop,1,,",
        "1,0.1,Start,Stop,Stop,1,,",
    ]


def test_run_with_an_rng_sequence_turns_left() -> None:
    _, out, _ = cli("run", "--rng", "sequence:1", "--format", "jsonl")
    assert "Turn_left" in {json.loads(line)["state"] for line in out.splitlines()}


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--rng", "dice"], "E501"),
        (["--until", "soon"], "E502"),
        (["--until", "-1"], "E502"),
        (["--ticks", "-3"], "must be 0 or more"),
        (["--ticks", "2", "--until", "1"], "not allowed"),
        (["--format", "xml"], "invalid choice"),
    ],
)
def test_run_option_errors_exit_2_without_traceback(args: list[str], message: str) -> None:
    status, out, err = cli("run", *args)
    assert (status, out) == (2, "")
    assert message in err
    assert "Traceback" not in err


def test_run_reports_a_bad_input_script_with_line_and_column(tmp_path: Path) -> None:
    script = write(tmp_path, "in.csv", "t,Obstacle_detector\n0,1\n1.5,yes\n")
    status, out, err = cli("run", ROBOT, "--inputs", script)
    assert (status, out) == (2, "")
    assert err == (
        f"{script}:3:5: E518 'yes' is not a raw value of Obstacle_detector (raw values: 0, 1)\n"
    )


def test_an_undeclared_rng_value_is_refused_before_tick_0(tmp_path: Path) -> None:
    """Issue #9: it used to fail only at tick 50 (the first draw) with exit 3."""
    machine = write(tmp_path, "m.yaml", Path(ROBOT).read_text(encoding="utf-8"))
    status, out, err = cli(
        "run",
        machine,
        "--rng",
        "fixed:7",
        "--inputs",
        write(tmp_path, "in.csv", "t,Obstacle_detector\n0,1\n4,0\n"),
    )
    assert (status, out) == (2, "")
    assert err.startswith("--rng: E541 --rng fixed:7: 7 is not a value of random source "
                          "'Rnd_num_generator' (values: 0, 1)")


@pytest.mark.parametrize("spec", ["sequence:1,7", "sequence:7"])
def test_a_sequence_value_no_random_source_has_is_refused(spec: str) -> None:
    status, out, err = cli("run", ROBOT, "--rng", spec, "--ticks", "1")
    assert (status, out) == (2, "")
    assert "E541" in err
    assert "7 is not a value of any random source" in err


def test_no_command_prints_usage_and_exits_2() -> None:
    status, _, err = cli()
    assert status == 2
    assert "usage: fsm-engine" in err


def test_help_and_version_exit_0() -> None:
    status, out, _ = cli("--help")
    assert status == 0
    assert "validate" in out
    assert "run" in out
    status, out, _ = cli("--version")
    assert (status, out.strip()) == (0, "fsm-engine 0.1.0")


def test_python_m_fsm_engine_is_the_cli() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "fsm_engine", "validate", ROBOT],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
    )
    assert result.returncode == 0
    assert "ok" in result.stdout
