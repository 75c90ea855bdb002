"""Signals (issue #11 class 6): each ends a run with the safe outputs and an end record naming it.

Each test starts ``fsm-engine run`` as a real process, waits until its trace has a few ticks,
sends the signal and reads what the process left: the exit status, the last printed tick and
the trace's last records.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

GO = """\
format: 1
name: go
tick: 20ms
initial: Go
outputs:
  Motor: {values: [Stop, Forward]}
states:
  Go: {outputs: {Motor: Forward}}
transitions: []
safe_outputs: {Motor: Stop}
"""


PATIENT = ("--overrun-limit", "5", "--input-deadline", "5")
"""A busy test machine is late now and then: no fault may end the run before the signal."""


def _records(trace: Path) -> list[dict[str, Any]]:
    lines = trace.read_text(encoding="utf-8").splitlines() if trace.exists() else []
    return [json.loads(line) for line in lines if line.endswith("}")]


def _default_sigint() -> None:
    # A shell starts a background job with SIGINT ignored, and an ignored signal stays ignored
    # across exec (Python then installs no handler): a suite started that way would see the run
    # ignore Ctrl-C. Each run here starts as from a terminal, whatever started the tests.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(tmp_path: Path, *options: str) -> tuple[subprocess.Popen[str], Path]:
    machine = tmp_path / "go.yaml"
    machine.write_text(GO, encoding="utf-8")
    trace = tmp_path / "t.jsonl"
    process = subprocess.Popen(
        [sys.executable, "-m", "fsm_engine", "run", str(machine), "--format", "jsonl",
         "--trace", str(trace), *options],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=_default_sigint)
    deadline = time.monotonic() + 30
    while sum(r["type"] == "tick" for r in _records(trace)) < 3:
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the run wrote no ticks"
        time.sleep(0.02)
    return process, trace


@pytest.mark.parametrize("name", ["SIGHUP", "SIGPIPE", "SIGINT", "SIGTERM"])
def test_a_signal_ends_a_realtime_run_on_the_safe_outputs(tmp_path: Path, name: str) -> None:
    process, trace = _start(tmp_path, "--realtime", "--until", "60", *PATIENT)
    number = signal.Signals[name]
    process.send_signal(number)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 128 + number, err
    assert "Traceback" not in err
    assert f"stopped: {name}" in err
    assert "realtime: outputs left at safe values: Motor=Stop" in err
    if name != "SIGPIPE":  # the stdout pipe is still open here; SIGPIPE says it is not
        printed = [json.loads(line)["outputs"] for line in out.splitlines()]
        assert printed[-2:] == [{"Motor": "Forward"}, {"Motor": "Stop"}]
    records = _records(trace)
    assert records[-2]["type"] == "tick"
    assert records[-2]["applied"] == {"Motor": "Forward"}
    end = records[-1]
    assert end["type"] == "end"
    assert end["reason"] == name
    assert end["final_outputs"] == {"Motor": "Stop"}


def test_a_closed_output_pipe_ends_a_realtime_run_as_sigpipe(tmp_path: Path) -> None:
    """`run --realtime | head -1`: the reader exits; the run stops on the safe outputs."""
    machine = tmp_path / "go.yaml"
    machine.write_text(GO, encoding="utf-8")
    trace = tmp_path / "t.jsonl"
    command = (f"{sys.executable} -m fsm_engine run {machine} --realtime --until 60 "
               f"--format jsonl --trace {trace} {' '.join(PATIENT)} | head -1")
    result = subprocess.run(["bash", "-o", "pipefail", "-c", command], capture_output=True,
                            text=True, timeout=60, check=False)
    assert result.returncode == 141, result.stderr
    assert "stopped: SIGPIPE" in result.stderr
    assert "Traceback" not in result.stderr
    end = _records(trace)[-1]
    assert (end["type"], end["reason"], end["final_outputs"]) == ("end", "SIGPIPE",
                                                                  {"Motor": "Stop"})


@pytest.mark.parametrize("name", ["SIGINT", "SIGTERM", "SIGHUP"])
def test_a_signal_on_a_plain_run_is_the_trace_end_reason(tmp_path: Path, name: str) -> None:
    """Ctrl-C on `run --trace` used to record `reason: done`."""
    process, trace = _start(tmp_path, "--until", "100000")
    number = signal.Signals[name]
    process.send_signal(number)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 128 + number, err
    assert err == f"fsm-engine: error: interrupted by {name}\n"
    end = _records(trace)[-1]
    assert end == {"type": "end", "reason": name}


def test_a_plain_run_into_a_closed_pipe_ends_quietly_with_a_sigpipe_end_record(
        tmp_path: Path) -> None:
    machine = tmp_path / "go.yaml"
    machine.write_text(GO, encoding="utf-8")
    trace = tmp_path / "t.jsonl"
    command = (f"{sys.executable} -m fsm_engine run {machine} --until 1000 --format jsonl "
               f"--trace {trace} | head -1")
    result = subprocess.run(["bash", "-o", "pipefail", "-c", command], capture_output=True,
                            text=True, timeout=60, check=False)
    assert (result.returncode, result.stderr) == (0, "")
    assert _records(trace)[-1] == {"type": "end", "reason": "SIGPIPE"}
