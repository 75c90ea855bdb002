"""``fsm-engine convert FILE --to moore``: the Moore machine file, written where asked."""

from __future__ import annotations

import io
from pathlib import Path

from fsm_engine import load_machine
from fsm_engine.cli import main
from fsm_engine.convert import MAX_SPLIT_STATES
from fsm_engine.interpreter import Interpreter
from tests.machine_texts import PULSE
from tests.paths import MACHINES


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), out, err)
    return code, out.getvalue(), err.getvalue()


def test_convert_writes_a_moore_file_that_validates_checks_and_runs_alike(tmp_path: Path) -> None:
    mealy = tmp_path / "pulse.yaml"
    mealy.write_text(PULSE, encoding="utf-8")
    moore = tmp_path / "pulse_moore.yaml"
    code, out, err = run("convert", str(mealy), "--to", "moore", "-o", str(moore))
    assert (code, out) == (0, ""), err
    assert run("validate", str(moore))[0] == 0
    code, out, err = run("check", str(moore))
    assert code == 0, out + err  # warnings only, like the Mealy machine's own check
    first = [dict(s.outputs) for s in Interpreter(load_machine(mealy), inputs={"Go": 1}).run(9)]
    second = [dict(s.outputs) for s in Interpreter(load_machine(moore), inputs={"Go": 1}).run(9)]
    assert first == second
    assert len({tuple(o.values()) for o in first}) == 3


def test_convert_prints_to_stdout_without_o(tmp_path: Path) -> None:
    mealy = tmp_path / "pulse.yaml"
    mealy.write_text(PULSE, encoding="utf-8")
    code, out, _ = run("convert", str(mealy), "--to", "moore")
    assert code == 0
    assert "  Drive__Rev_Fwd: {outputs: {Left: Rev, Right: Fwd}}" in out.splitlines()


def test_convert_refuses_a_moore_machine_and_writing_over_its_input(tmp_path: Path) -> None:
    code, out, err = run("convert", str(MACHINES / "obstacle_avoider.yaml"), "--to", "moore")
    assert (code, out) == (2, "")
    assert "E524 machine 'obstacle_avoider' is already a Moore machine" in err
    mealy = tmp_path / "pulse.yaml"
    mealy.write_text(PULSE, encoding="utf-8")
    code, _, err = run("convert", str(mealy), "--to", "moore", "-o", str(mealy))
    assert code == 2
    assert "E540" in err
    assert mealy.read_text(encoding="utf-8") == PULSE


def test_convert_max_states_limits_the_split_and_must_be_positive(tmp_path: Path) -> None:
    mealy = tmp_path / "pulse.yaml"
    mealy.write_text(PULSE, encoding="utf-8")
    code, _, err = run("convert", str(mealy), "--to", "moore", "--max-states", "2")
    assert code == 2
    assert "E525 machine 'pulse' would split into more than 2 Moore states" in err
    assert run("convert", str(mealy), "--to", "moore", "--max-states", "3")[0] == 0
    code, _, err = run("convert", str(mealy), "--to", "moore", "--max-states", "0")
    assert code == 2
    assert "E503 --max-states must be at least 1" in err


def test_the_documented_default_limit_is_the_conversions() -> None:
    code, out, _ = run("convert", "--help")
    assert code == 0
    assert f"default {MAX_SPLIT_STATES}" in " ".join(out.split())
