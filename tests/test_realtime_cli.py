"""``run --realtime`` options: refused combinations exit 2, a fault exits 3 with a report."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from fsm_engine.cli import main
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
WIRING = ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"


def cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(argv), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def test_wiring_without_realtime_is_refused() -> None:
    status, _, err = cli("run", "--wiring", str(WIRING))
    assert status == 2
    assert "--wiring needs --realtime" in err


def test_hardware_without_safe_outputs_is_refused(tmp_path: Path) -> None:
    machine = tmp_path / "unsafe.yaml"
    machine.write_text(ROBOT.read_text().replace(
        "safe_outputs: {Left_motor: Stop, Right_motor: Stop}", ""))
    status, _, err = cli("run", "--realtime", "--wiring", str(WIRING), str(machine))
    assert status == 2
    assert "E620" in err
    assert "refusing to drive hardware" in err


def test_a_bad_wiring_file_exits_2_with_its_position(tmp_path: Path) -> None:
    wiring = tmp_path / "w.yaml"
    wiring.write_text("format: 1\ninputs: {}\noutputs: {}\nextra: 1\n")
    status, _, err = cli("run", "--realtime", "--wiring", str(wiring), str(ROBOT))
    assert status == 2
    assert f"{wiring}:4:1: E102 unknown property 'extra' in the file" in err


def test_a_fault_stops_the_run_with_exit_3_and_the_report_lists_it(tmp_path: Path) -> None:
    script = tmp_path / "in.csv"
    script.write_text("t,Obstacle_detector\n0,1\n")
    status, out, err = cli("run", "--realtime", "--ticks", "3", "--format", "jsonl",
                           "--overrun-limit", "0", str(ROBOT), "--inputs", str(script))
    assert status == 3
    assert "tick 1: overrun: outputs ready" in err
    assert "outputs left at safe values: Left_motor=Stop, Right_motor=Stop" in err
    assert out.splitlines()[-1].count("Stop") == 2


def test_a_machine_without_safe_outputs_runs_unwired_with_a_warning(tmp_path: Path) -> None:
    machine = tmp_path / "unsafe.yaml"
    machine.write_text(ROBOT.read_text().replace(
        "safe_outputs: {Left_motor: Stop, Right_motor: Stop}", ""))
    status, _, err = cli("run", "--realtime", "--ticks", "1", "--format", "jsonl", str(machine))
    assert status == 0
    assert "declares no safe_outputs; using the initial state's outputs" in err


@pytest.mark.parametrize(("argv", "message"), [
    (("--input-deadline", "0.01"), "--input-deadline needs --realtime"),
    (("--overrun-limit", "0.01"), "--overrun-limit needs --realtime"),
    (("--realtime", "--resume-after", "0"), "--resume-after must be at least 1"),
])
def test_bad_realtime_options_exit_2(argv: tuple[str, ...], message: str) -> None:
    status, _, err = cli("run", "--ticks", "1", *argv, str(ROBOT))
    assert status == 2
    assert f"E503 {message}" in err


def test_hold_safe_keeps_running_through_faults_and_exits_0() -> None:
    status, _, err = cli("run", "--realtime", "--ticks", "2", "--format", "jsonl",
                           "--overrun-limit", "0", "--policy", "hold-safe", str(ROBOT))
    assert status == 0
    assert "realtime: 2 ticks (2 stepped), stopped: done" in err
    assert "2 faults" in err  # with the default policy (stop) the first one ends the run
