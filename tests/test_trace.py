"""Trace files: header, one flushed line per tick, a tolerant reader with file:line errors."""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

import pytest

from fsm_engine import Interpreter, ScriptError, load_machine
from fsm_engine.cli import main
from fsm_engine.trace import TraceWriter, read_trace
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"


def cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(argv), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def write_trace(path: Path, ticks: int = 40) -> None:
    machine = load_machine(ROBOT)
    writer = TraceWriter.open(path, machine, {"inputs": "constant"})
    for snapshot in Interpreter(machine, inputs={"Obstacle_detector": 0}).run(ticks):
        writer.tick(snapshot)
    writer.close(reason="done")


def test_the_header_names_the_machine_its_hash_providers_and_versions(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    write_trace(path)
    header = json.loads(path.read_text().splitlines()[0])
    assert header["type"] == "header"
    assert header["format"] == 1
    assert header["machine"] == "obstacle_avoider"
    assert header["sha256"] == hashlib.sha256(ROBOT.read_bytes()).hexdigest()
    assert header["providers"] == {"inputs": "constant"}
    assert header["started"].endswith("+00:00")
    assert header["fsm_engine"]


def test_each_line_is_on_disk_as_soon_as_it_is_written(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    machine = load_machine(ROBOT)
    writer = TraceWriter.open(path, machine, {})
    snapshots = Interpreter(machine).run(2)
    writer.tick(next(snapshots))
    assert len(path.read_text().splitlines()) == 2  # header and tick 0, before any close
    writer.close()


def test_reading_gives_back_every_tick(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    write_trace(path)
    trace = read_trace(path)
    assert [t.tick for t in trace.ticks] == list(range(41))
    assert trace.ticks[30].fired == {"index": 0, "from": "Start", "to": "Move_forward",
                                     "guard": "after 3s"}
    assert trace.ticks[31].state == "Obstacle"
    assert trace.end is not None
    assert trace.end["reason"] == "done"
    assert trace.warnings == ()


def test_a_truncated_last_line_is_dropped_with_a_warning(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    write_trace(path)
    text = path.read_text()
    path.write_text(text[: text.rindex("\n", 0, len(text) - 1) + 15])  # kill mid-line
    trace = read_trace(path)
    assert len(trace.ticks) == 41
    assert trace.end is None
    assert [w.code for w in trace.warnings] == ["W701"]
    assert "cut short" in str(trace.warnings[0])


def test_a_garbage_line_is_an_error_naming_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    write_trace(path)
    lines = path.read_text().splitlines(keepends=True)
    lines[5] = "{not json\n"
    lines[7] = '{"type":"tick","tick":"six"}\n'
    path.write_text("".join(lines))
    with pytest.raises(ScriptError) as caught:
        read_trace(path)
    shown = [str(d) for d in caught.value.diagnostics]
    assert shown[0].startswith(f"{path}:6:2: E703 not JSON")
    assert shown[1].startswith(f"{path}:8: E703 tick record has no valid 'tick'")


@pytest.mark.parametrize(("text", "message"), [
    ("", "the trace is empty"),
    ('{"type":"tick"}\n', "not a trace header"),
    ('{"type":"header","format":9}\n', "format 9 is not supported"),
    ('[1]\n', "not a trace record"),
])
def test_a_file_that_is_not_a_trace_is_refused(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "t.jsonl"
    path.write_text(text)
    with pytest.raises(ScriptError, match=message):
        read_trace(path)


def test_run_trace_writes_the_same_ticks_it_prints(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    status, out, _ = cli("run", "--format", "jsonl", "--trace", str(path), "--until", "5")
    assert status == 0
    printed = [json.loads(line) for line in out.splitlines()]
    trace = read_trace(path)
    assert [t.state for t in trace.ticks] == [p["state"] for p in printed]
    assert trace.header["providers"]["inputs"].startswith("script:")


def test_an_unwritable_trace_path_exits_2(tmp_path: Path) -> None:
    status, _, err = cli("run", "--trace", str(tmp_path / "no" / "such" / "dir.jsonl"))
    assert status == 2
    assert "E701 cannot write the trace" in err
    assert "Traceback" not in err
