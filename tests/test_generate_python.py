"""The Python generator: one standalone module, dispatch by table, the interpreter's errors."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from fsm_engine import load_machine
from tests.generate_tools import load_module, python_subprocess_ok, robot_ring, write_python
from tests.paths import ROOT

GOLDEN = ROOT / "tests" / "golden" / "generated" / "obstacle_avoider.py"


def test_the_module_imports_nothing_at_all() -> None:
    """No fsm_engine, PyYAML, typing or dataclasses: nothing MicroPython lacks."""
    tree = ast.parse(GOLDEN.read_text("utf-8"))
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.Import | ast.ImportFrom)]
    assert python_subprocess_ok(GOLDEN)


def test_a_step_dispatches_through_a_table_of_state_functions(tmp_path: Path) -> None:
    """The cost of a tick does not grow with the states: step indexes _STEP, never scans."""
    module = load_module(write_python(robot_ring(1667), "ring_py", tmp_path))
    assert len(module._STEP) == len(module.STATES) == 10_002
    tree = ast.parse((tmp_path / "ring_py.py").read_text("utf-8"))
    (step,) = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "step"]
    body = [n for n in step.body if not isinstance(n, ast.Expr) or not isinstance(
        n.value, ast.Constant)]
    assert ast.unparse(body[0]) == "_STEP[m.state](m, inputs, draw, m.time_in_state_ms + TICK_MS)"
    state_functions = [n for n in tree.body if isinstance(n, ast.FunctionDef)
                       and n.name.startswith("_s")]
    assert max(len(f.body) for f in state_functions) <= 5  # a state's own guards, no more


def test_a_bad_draw_raises_and_leaves_the_machine_as_it_was() -> None:
    module = load_module(GOLDEN)
    m = module.init()
    m.state, m.time_in_state_ms = module.STATE_Move_back, 400
    with pytest.raises(ValueError, match="drew 2 for Rnd_num_generator"):
        module.step(m, [False], lambda source: 2)
    assert (m.state, m.time_in_state_ms, m.fired) == (module.STATE_Move_back, 400, None)
    with pytest.raises(ValueError, match="drew True"):
        module.step(m, [False], lambda source: True)  # True is not the integer 1


def test_decode_is_type_exact_like_the_interpreter() -> None:
    module = load_module(GOLDEN)
    assert module.decode(module.IN_Obstacle_detector, 0) is True
    with pytest.raises(ValueError, match="not a raw value"):
        module.decode(module.IN_Obstacle_detector, False)
    with pytest.raises(ValueError, match="not a raw value"):
        module.decode(module.IN_Obstacle_detector, "0")


def test_the_robot_runs_the_spec_with_names_for_logging() -> None:
    module = load_module(GOLDEN)
    machine = load_machine(str(ROOT / "machines" / "obstacle_avoider.yaml"))
    assert machine.state_names == module.STATES
    assert module.SAFE_OUTPUTS == ("Stop", "Stop")
    m = module.init()
    for _ in range(30):
        module.step(m, [False])
    assert module.STATES[m.state] == "Move_forward"
    assert m.outputs == ("Forward", "Forward")
    assert module.TRANSITIONS[m.fired] == (0, 1, "after 3s")


def test_s17_decode_of_a_number_input_is_the_reading_within_its_range(tmp_path: Path) -> None:
    """Like the interpreter: an int or a float within the range, kept as it is (20 stays an
    int, 35.5 a float); a bool, text, NaN, ±inf or a reading outside the range is refused."""
    machine = load_machine(str(ROOT / "machines" / "sonar_avoider.yaml"))
    module = load_module(write_python(machine, "sonar_py", tmp_path))
    k = module.IN_Distance
    assert module.INPUT_RANGES[k] == (0, 400)
    assert module.decode(k, 20) == 20
    assert type(module.decode(k, 20)) is int
    assert module.decode(k, 35.5) == 35.5
    assert module.decode(k, 0) == 0
    assert module.decode(k, 400.0) == 400.0
    for bad in (True, "20", float("nan"), float("inf"), -0.5, 400.01, None):
        with pytest.raises(ValueError, match="not a number in the range of input Distance"):
            module.decode(k, bad)
    m = module.init()
    for reading in (400,) * 30 + (19.9,):
        module.step(m, [module.decode(k, reading)])
    assert module.STATES[m.state] == "Obstacle"
