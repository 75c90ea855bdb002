"""The runner on the real clock: no drift over a second; SIGTERM leaves safe outputs and a trace."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from fsm_engine import load_machine
from fsm_engine.realtime import RealtimeRunner
from fsm_engine.trace import read_trace
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"


def test_a_one_second_real_run_ticks_ten_times_without_drift() -> None:
    machine = load_machine(ROBOT)
    wakes: list[int] = []
    runner = RealtimeRunner(machine, on_tick=lambda r: wakes.append(time.monotonic_ns()))
    start = time.monotonic_ns()
    report = runner.run(10)
    assert report.ticks == 10
    assert len(wakes) == 11
    period = 100_000_000
    for k, wake in enumerate(wakes[1:], start=1):
        assert 0 <= wake - (start + k * period) < period  # never early, never a tick behind
    assert abs(report.lateness.drift_ms) < 100
    assert report.lateness.max_ms < 100


def fast_robot(tmp_path: Path) -> Path:
    path = tmp_path / "fast.yaml"
    path.write_text(ROBOT.read_text().replace("guard: after 3s}", "guard: after 0.2s}"))
    return path


def test_sigterm_stops_with_safe_outputs_printed_last_and_a_readable_trace(tmp_path: Path) -> None:
    trace = tmp_path / "t.jsonl"
    process = subprocess.Popen(
        [sys.executable, "-m", "fsm_engine", "run", "--realtime", "--format", "jsonl",
         "--trace", str(trace), "--until", "30", str(fast_robot(tmp_path))],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    assert process.stdout is not None
    lines = []
    for line in process.stdout:  # wait until the motors run forward
        lines.append(json.loads(line))
        if lines[-1]["outputs"]["Left_motor"] == "Forward":
            break
    process.send_signal(signal.SIGTERM)
    rest, err = process.communicate(timeout=10)
    lines += [json.loads(line) for line in rest.splitlines()]
    assert process.returncode == 128 + signal.SIGTERM
    assert lines[-1]["outputs"] == {"Left_motor": "Stop", "Right_motor": "Stop"}
    assert "stopped: SIGTERM" in err
    assert "Traceback" not in err
    recorded = read_trace(trace)
    assert recorded.end is not None
    assert recorded.end["reason"] == "SIGTERM"
    assert recorded.end["final_outputs"] == {"Left_motor": "Stop", "Right_motor": "Stop"}
    assert recorded.ticks[-1].state == "Move_forward"


def test_run_with_wiring_drives_mock_pins_from_the_command_line(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "fsm_engine", "run", "--realtime", "--ticks", "3", "--format",
         "jsonl", "--wiring", str(ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"),
         str(ROBOT)],
        capture_output=True, text=True, cwd=ROOT, timeout=30,
        env={**os.environ, "GPIOZERO_PIN_FACTORY": "mock"}, check=False)
    assert done.returncode == 0, done.stderr
    assert "realtime: 3 ticks" in done.stderr
    assert json.loads(done.stdout.splitlines()[-1])["inputs"] == {"Obstacle_detector": 1}
