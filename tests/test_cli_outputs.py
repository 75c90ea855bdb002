"""Output files (issue #11 class 5): never over an input, never half a file, no traceback.

Every ``-o`` / ``--trace`` / generated-file option is tried against each input file of its
command; stdout and the trace failing are clean errors.
"""

from __future__ import annotations

import errno
import io
import json
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from fsm_engine.cli import main
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
SCENARIO = ROOT / "machines" / "scenarios" / "obstacle_avoider.csv"
WIRING = ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"
ARENA = ROOT / "fsm_engine" / "sim" / "arenas" / "corridor.yaml"
ROBOT_FILE = ROOT / "fsm_engine" / "sim" / "robots" / "obstacle_avoider.yaml"


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(args), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def _copy(source: Path, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(source, target)
    return target


# (name, files to lay out: name -> source, argv with {name} placeholders, the input at risk)
CASES = [
    ("run --trace MACHINE", {"m.yaml": ROBOT}, ["run", "{m.yaml}", "--trace", "{m.yaml}"],
     "m.yaml"),
    ("run --trace INPUTS", {"m.yaml": ROBOT, "in.csv": SCENARIO},
     ["run", "{m.yaml}", "--inputs", "{in.csv}", "--trace", "{in.csv}"], "in.csv"),
    ("run --realtime --trace WIRING", {"m.yaml": ROBOT, "w.yaml": WIRING},
     ["run", "{m.yaml}", "--realtime", "--wiring", "{w.yaml}", "--trace", "{w.yaml}"],
     "w.yaml"),
    ("run --realtime --trace MACHINE", {"m.yaml": ROBOT},
     ["run", "{m.yaml}", "--realtime", "--ticks", "1", "--trace", "{m.yaml}"], "m.yaml"),
    ("diagram -o MACHINE", {"m.yaml": ROBOT}, ["diagram", "{m.yaml}", "-o", "{m.yaml}"],
     "m.yaml"),
    ("diagram -o MACHINE as svg", {"m.svg": ROBOT}, ["diagram", "{m.svg}", "-o", "{m.svg}"],
     "m.svg"),
    ("simulate --trace MACHINE", {"m.yaml": ROBOT},
     ["simulate", "{m.yaml}", "--seconds", "1", "-o", "{out.svg}", "--trace", "{m.yaml}"],
     "m.yaml"),
    ("simulate -o MACHINE", {"m.svg": ROBOT},
     ["simulate", "{m.svg}", "--seconds", "1", "-o", "{m.svg}"], "m.svg"),
    ("simulate --trace ARENA", {"a.yaml": ARENA},
     ["simulate", "--arena", "{a.yaml}", "--seconds", "1", "-o", "{out.svg}",
      "--trace", "{a.yaml}"], "a.yaml"),
    ("simulate -o ARENA", {"a.svg": ARENA},
     ["simulate", "--arena", "{a.svg}", "--seconds", "1", "-o", "{a.svg}"], "a.svg"),
    ("simulate --trace ROBOT", {"r.yaml": ROBOT_FILE},
     ["simulate", "--robot", "{r.yaml}", "--seconds", "1", "-o", "{out.svg}",
      "--trace", "{r.yaml}"], "r.yaml"),
    ("docs -o: a page over its machine file", {"pages/m.md": ROBOT},
     ["docs", "{pages/m.md}", "-o", "{pages}"], "pages/m.md"),
]


@pytest.mark.parametrize(("files", "argv", "at_risk"), [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_no_output_option_writes_over_an_input_file(
        tmp_path: Path, files: dict[str, Path], argv: list[str], at_risk: str) -> None:
    for name, source in files.items():
        _copy(source, tmp_path / name)
    before = (tmp_path / at_risk).read_bytes()
    names = {name: str(tmp_path / name) for name in [*files, "out.svg", "pages"]}
    status, _, err = cli(*(names[arg[1:-1]] if arg.startswith("{") else arg for arg in argv))
    assert status == 2, err
    assert "E540 refusing to write the" in err
    assert f"over the input file {tmp_path / at_risk}" in err
    assert (tmp_path / at_risk).read_bytes() == before
    assert not (tmp_path / "out.svg").exists()  # refused before anything was written


def test_a_witness_script_is_not_written_over_the_machine_file(tmp_path: Path) -> None:
    # check names witnesses <machine>-NN-CODE.csv; a machine file of that name is protected.
    status, out, _ = cli("check", str(ROBOT), "--format", "json")
    (finding,) = [f for f in json.loads(out)["findings"] if f["witness"]][:1]
    index = json.loads(out)["findings"].index(finding)
    machine = _copy(ROBOT, tmp_path / f"obstacle_avoider-{index + 1:02d}-{finding['code']}.csv")
    status, _, err = cli("check", str(machine), "--witness-dir", str(tmp_path))
    assert status == 2
    assert "E540" in err
    assert machine.read_bytes() == ROBOT.read_bytes()


def test_a_link_to_the_input_is_the_input(tmp_path: Path) -> None:
    machine = _copy(ROBOT, tmp_path / "m.yaml")
    (tmp_path / "link.mmd").symlink_to(machine)
    status, _, err = cli("diagram", str(machine), "-o", str(tmp_path / "link.mmd"))
    assert status == 2
    assert "E540" in err
    assert machine.read_bytes() == ROBOT.read_bytes()


def test_a_failed_write_leaves_the_old_file_whole_and_no_temporary(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from fsm_engine import output

    target = tmp_path / "d.mmd"
    target.write_text("the old diagram\n")

    def full_disk(source: str, destination: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(output.os, "replace", full_disk)
    status, _, err = cli("diagram", str(ROBOT), "-o", str(target))
    assert status == 2
    assert f"{target}: E504 cannot write {target}: No space left on device" in err
    assert target.read_text() == "the old diagram\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.mmd"]


def test_an_output_file_keeps_its_permissions(tmp_path: Path) -> None:
    target = tmp_path / "d.mmd"
    target.write_text("old\n")
    target.chmod(0o640)
    assert cli("diagram", str(ROBOT), "-o", str(target))[0] == 0
    assert target.stat().st_mode & 0o777 == 0o640
    assert target.read_text().startswith("stateDiagram")


def test_simulate_png_into_a_missing_directory_is_e504_not_a_traceback(tmp_path: Path) -> None:
    status, out, err = cli("simulate", "--seconds", "1", "-o", str(tmp_path / "no" / "x.png"))
    assert (status, out) == (2, "")
    assert "E504 cannot write" in err
    assert "Traceback" not in err


def test_docs_into_an_existing_file_is_a_clean_error(tmp_path: Path) -> None:
    taken = tmp_path / "taken"
    taken.write_text("a file\n")
    status, _, err = cli("docs", str(ROBOT), "-o", str(taken))
    assert status == 2
    assert err == (f"{taken}: E504 cannot write the pages to {taken.as_posix()}: it is a file, "
                   "not a directory (-o names the directory for the pages)\n")


def _subprocess(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "fsm_engine", *args], capture_output=True,
                          text=True, timeout=60, check=False)


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (Linux)")
def test_run_into_a_full_stdout_ends_with_exit_3_and_no_traceback() -> None:
    with open("/dev/full", "w") as full:
        result = subprocess.run([sys.executable, "-m", "fsm_engine", "run", str(ROBOT)],
                                stdout=full, stderr=subprocess.PIPE, text=True, timeout=60,
                                check=False)
    assert result.returncode == 3
    assert result.stderr == ("fsm-engine: error: cannot write the ticks to stdout: No space "
                             "left on device\n")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (Linux)")
def test_validate_into_a_full_stdout_is_e504_and_no_traceback() -> None:
    with open("/dev/full", "w") as full:
        result = subprocess.run([sys.executable, "-m", "fsm_engine", "validate", str(ROBOT)],
                                stdout=full, stderr=subprocess.PIPE, text=True, timeout=60,
                                check=False)
    assert result.returncode == 2
    assert result.stderr == ("fsm-engine: error: E504 cannot write to stdout: No space left "
                             "on device\n")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (Linux)")
def test_a_trace_on_a_full_device_is_refused_before_tick_0() -> None:
    status, out, err = cli("run", str(ROBOT), "--trace", "/dev/full")
    assert (status, out) == (2, "")
    assert err == "/dev/full: E701 cannot write the trace: No space left on device\n"


def _filling_up(after: int) -> Callable[..., None]:
    """A ``TraceWriter.tick`` that fails with a full disk after ``after`` tick lines."""
    from fsm_engine.trace import TraceWriter

    original = TraceWriter.tick
    calls = [0]

    def tick(writer: TraceWriter, *args: Any, **kwargs: Any) -> None:
        calls[0] += 1
        if calls[0] > after:
            raise OSError(errno.ENOSPC, "No space left on device")
        original(writer, *args, **kwargs)

    return tick


def test_a_trace_failing_mid_run_ends_a_plain_run_with_exit_3(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from fsm_engine.trace import TraceWriter

    monkeypatch.setattr(TraceWriter, "tick", _filling_up(5))
    trace = tmp_path / "t.jsonl"
    status, out, err = cli("run", str(ROBOT), "--trace", str(trace), "--format", "jsonl")
    assert status == 3
    assert err == f"fsm-engine: error: cannot write the trace {trace}: No space left on device\n"
    assert len(out.splitlines()) == 6  # the tick whose trace line failed was still printed
    records = [json.loads(line) for line in trace.read_text().splitlines()]
    assert [r["type"] for r in records] == ["header"] + ["tick"] * 5 + ["end"]
    assert records[-1] == {"type": "end", "reason": "trace-error"}  # it fitted, here


def test_a_trace_failing_mid_run_ends_a_realtime_run_on_the_safe_outputs(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from fsm_engine.trace import TraceWriter

    monkeypatch.setattr(TraceWriter, "tick", _filling_up(5))
    trace = tmp_path / "t.jsonl"
    machine = tmp_path / "go.yaml"
    machine.write_text(GO)
    status, out, err = cli("run", str(machine), "--realtime", "--trace", str(trace),
                           "--format", "jsonl", "--ticks", "1000",
                           "--overrun-limit", "5", "--input-deadline", "5")  # busy machine
    assert status == 3
    assert "realtime: 5 ticks (5 stepped), stopped: trace-error" in err
    assert "realtime: outputs left at safe values: Motor=Stop" in err
    assert err.endswith("fsm-engine: error: cannot write the trace: No space left on device\n")
    printed = [json.loads(line)["outputs"] for line in out.splitlines()]
    assert printed[-2:] == [{"Motor": "Forward"}, {"Motor": "Stop"}]


GO = """\
format: 1
name: go
tick: 10ms
initial: Go
outputs:
  Motor: {values: [Stop, Forward]}
states:
  Go: {outputs: {Motor: Forward}}
transitions: []
safe_outputs: {Motor: Stop}
"""
