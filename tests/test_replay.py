"""Replay: a recorded run is confirmed; an edited table's first divergence is pinpointed."""

from __future__ import annotations

import io
from pathlib import Path

from fsm_engine import load_machine
from fsm_engine.cli import main
from fsm_engine.replay import replay
from fsm_engine.trace import read_trace
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"


def cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(argv), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def record(tmp_path: Path, *options: str) -> Path:
    path = tmp_path / "run.jsonl"
    status, _, _ = cli("run", str(ROBOT), "--inputs", str(ROBOT.parent / "scenarios" /
                                                          "obstacle_avoider.csv"),
                       "--trace", str(path), "--format", "jsonl", *options)
    assert status == 0
    return path


def edited(tmp_path: Path, old: str, new: str) -> Path:
    path = tmp_path / "edited.yaml"
    text = ROBOT.read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    return path


def test_replaying_a_recorded_run_on_its_machine_is_identical(tmp_path: Path) -> None:
    trace = record(tmp_path, "--rng", "seed:3")
    status, out, err = cli("replay", str(trace))
    assert status == 0
    assert "identical" in out
    assert "101 ticks" in out
    assert err == ""


def test_an_edited_table_diverges_at_the_first_tick_it_behaves_differently(
        tmp_path: Path) -> None:
    trace = record(tmp_path)
    machine = edited(tmp_path, "guard: after 3s}", "guard: after 2s}")
    status, out, err = cli("replay", str(trace), str(machine))
    assert status == 1
    assert "at tick 20 (trace line 22): state: expected 'Start', got 'Move_forward'" in out
    assert "SHA-256 differs" in err


def test_strict_makes_a_different_machine_file_an_error(tmp_path: Path) -> None:
    trace = record(tmp_path)
    machine = edited(tmp_path, "description: initial state", "description: the start")
    assert cli("replay", str(trace), str(machine))[0] == 0  # same behaviour, only a warning
    status, _, err = cli("replay", "--strict", str(trace), str(machine))
    assert status == 2
    assert "E705" in err


def test_a_draw_the_recording_does_not_have_is_a_divergence(tmp_path: Path) -> None:
    trace = record(tmp_path)
    machine = edited(tmp_path, "guard: Obstacle_detector}",
                     "guard: Obstacle_detector and Rnd_num_generator == 0}")
    result = replay(read_trace(trace), load_machine(machine))
    assert result.divergence is not None
    assert result.divergence.what == "draws"
    assert "which the trace does not record" in str(result.divergence.got)


def test_replay_tolerates_a_trace_cut_short_by_a_kill(tmp_path: Path) -> None:
    trace = record(tmp_path)
    text = trace.read_text()
    trace.write_text(text[: len(text) - 40])
    status, out, err = cli("replay", str(trace))
    assert status == 0
    assert "W701" in err
    assert "100 ticks" in out


def test_a_missing_tick_line_is_a_divergence(tmp_path: Path) -> None:
    trace = record(tmp_path)
    lines = trace.read_text().splitlines(keepends=True)
    del lines[11]  # tick 10
    trace.write_text("".join(lines))
    result = replay(read_trace(trace), load_machine(ROBOT))
    assert result.ticks == 10
    assert str(result.divergence) == "tick 11 (trace line 12): tick: expected 10, got 11"


def test_a_recorded_input_the_edited_machine_does_not_accept_is_a_divergence(
        tmp_path: Path) -> None:
    trace = record(tmp_path)
    machine = edited(tmp_path, "{raw: 0, value: true}", "{raw: 2, value: true}")
    result = replay(read_trace(trace), load_machine(machine))
    assert result.divergence is not None
    assert result.divergence.what == "inputs"
    assert "outside its raw values" in str(result.divergence.got)


def test_a_trace_naming_no_machine_file_needs_file(tmp_path: Path) -> None:
    trace = record(tmp_path)
    lines = trace.read_text().splitlines(keepends=True)
    lines[0] = lines[0].replace('"machine_file":', '"was":')
    trace.write_text("".join(lines))
    status, _, err = cli("replay", str(trace))
    assert status == 2
    assert "E704 the trace header names no machine file" in err
    assert cli("replay", str(trace), str(ROBOT))[0] == 0
