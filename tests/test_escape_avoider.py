"""machines/escape_avoider.yaml: the obstacle-avoider with a counter that escapes the stuck
pattern — it checks clean (the count provably never leaves its range), runs its scenario as
documented, drives mock GPIO motors, and spends clearly less time stuck than the spec's machine
in the default simulation."""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest
from gpiozero.pins.mock import MockFactory

from fsm_engine import Interpreter, Machine, load_machine
from fsm_engine.analysis import analyse
from fsm_engine.cli import main
from fsm_engine.errors import Severity
from fsm_engine.providers import ScriptedInputs
from fsm_engine.realtime import RealtimeRunner, TickRecord
from fsm_engine.wiring import load_wiring
from tests.paths import MACHINES, ROOT

MACHINE = MACHINES / "escape_avoider.yaml"
WIRING = MACHINES / "wiring" / "escape_avoider.wiring.yaml"
SCENARIO = MACHINES / "scenarios" / "escape_avoider.csv"


@pytest.fixture
def machine() -> Machine:
    return load_machine(MACHINE)


def test_it_checks_clean_and_no_action_can_leave_the_range(machine: Machine) -> None:
    for mode in ("enabled", "disabled"):
        report = analyse(machine, mode)  # type: ignore[arg-type]
        assert [f for f in report.findings if f.severity is Severity.ERROR] == []
        assert report.exploration.overflows == {}  # 'obstacles + 1' never passes 3 (S22)
        assert report.overlap_count[mode] == 0
        assert report.deterministic["disabled"] is True
    report = analyse(machine)
    assert report.unreachable == ()
    assert report.dead == ()
    # As in the spec's machine, only the random source turns left.
    assert analyse(machine, "disabled").unreachable == ("Turn_left",)
    # Every count from 0 to 3 is reached, and only a turn sees 3.
    counts = {(c.state, c.memory) for c in analyse(machine).configurations}
    assert {m for _, m in counts} == {(0,), (1,), (2,), (3,)}
    assert {s for s, m in counts if m == (3,)} <= {"Obstacle", "Move_back", "Turn_left",
                                                   "Turn_right"}


def _changes(machine: Machine, seconds: float) -> list[tuple[float, str, int]]:
    script = ScriptedInputs.from_csv(SCENARIO, machine)
    changes: list[tuple[float, str, int]] = []
    for snapshot in Interpreter(machine, inputs=script).run(until_ms=int(seconds * 1000)):
        entry = (snapshot.time_ms / 1000, snapshot.state, snapshot.variables["obstacles"])
        if not changes or changes[-1][1:] != entry[1:]:
            changes.append(entry)
    return changes


def test_the_third_obstacle_in_a_row_turns_for_longer_and_a_clear_run_forgets(
        machine: Machine) -> None:
    changes = _changes(machine, 30)
    # Obstacles at 4.0, 6.5 and 9.0 s, with no 5 s clear run between them: two of the spec's
    # 0.5 s turns, then at the third a 1.4 s turn, and the count starts again.
    assert changes[:14] == [
        (0.0, "Start", 0), (3.0, "Move_forward", 0),
        (4.0, "Obstacle", 1), (4.5, "Move_back", 1), (5.0, "Turn_right", 1),
        (5.5, "Move_forward", 1),
        (6.5, "Obstacle", 2), (7.0, "Move_back", 2), (7.5, "Turn_right", 2),
        (8.0, "Move_forward", 2),
        (9.0, "Obstacle", 3), (9.5, "Move_back", 3), (10.0, "Turn_right", 3),
        (11.4, "Move_forward", 0)]
    # The obstacle at 14.0 s counts 1; 5 s of clear run after its turn forget it.
    assert changes[14:] == [
        (14.0, "Obstacle", 1), (14.5, "Move_back", 1), (15.0, "Turn_right", 1),
        (15.5, "Move_forward", 1), (20.5, "Move_forward", 0)]


def test_the_mock_gpio_motors_follow_the_machine(machine: Machine) -> None:
    from fsm_engine.gpio import GpioInputs, GpioOutputs

    factory = MockFactory()
    try:
        wiring = load_wiring(WIRING, machine)
        inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
        sensor = factory.pin(17)
        seen: dict[int, tuple[str, int, tuple[int, ...]]] = {}

        def on_tick(record: TickRecord) -> None:
            pins = tuple(int(factory.pin(p).state) for p in (5, 6, 13, 19))
            seen[record.tick] = (record.snapshot.state, record.snapshot.variables["obstacles"],
                                 pins)
            # An obstacle at 3.5 s, 6.0 s and 8.5 s, each seen for 0.3 s.
            if record.tick in (35, 60, 85):
                sensor.drive_low()
            if record.tick in (38, 63, 88):
                sensor.drive_high()

        runner = RealtimeRunner(machine, inputs=inputs, outputs=[outputs], clock=_StepTime(),
                                threaded_providers=False, on_tick=on_tick)
        runner.run(120)
        forward, back, stop = (1, 0, 1, 0), (0, 1, 0, 1), (0, 0, 0, 0)
        right = (1, 0, 0, 1)  # RNG disabled: turn right
        assert seen[36] == ("Obstacle", 1, stop)
        assert seen[46] == ("Turn_right", 1, right)
        assert seen[51] == ("Move_forward", 1, forward)
        assert seen[86] == ("Obstacle", 3, stop)
        assert seen[91][0] == "Move_back"
        assert seen[91][2] == back
        assert seen[96][0] == "Turn_right"
        assert seen[105] == ("Turn_right", 3, right)  # 0.9 s into the long turn
        assert seen[110] == ("Move_forward", 0, forward)  # 1.4 s: done, the count forgotten
        assert factory.pin(5).state == 0  # the end of the run leaves the safe outputs
        inputs.close()
        outputs.close()
    finally:
        factory.reset()


class _StepTime:
    """A fake clock for the real-time runner: sleeping moves it forward."""

    def __init__(self) -> None:
        self.now = 0

    def now_ns(self) -> int:
        return self.now

    def sleep_until_ns(self, deadline_ns: int) -> None:
        self.now = max(self.now, deadline_ns)


def _time_stuck(path: Path, tmp_path: Path) -> float:
    out = io.StringIO()
    assert main(["simulate", str(path), "-o", str(tmp_path / f"{path.stem}.svg")], out,
                io.StringIO()) == 0
    found = re.search(r"time stuck\s+([0-9.]+) s", out.getvalue())
    assert found, out.getvalue()
    return float(found[1])


def test_in_the_default_simulation_it_is_stuck_far_less_than_the_spec_machine(
        tmp_path: Path) -> None:
    spec = _time_stuck(MACHINES / "obstacle_avoider.yaml", tmp_path)
    escape = _time_stuck(MACHINE, tmp_path)
    assert escape < spec / 2
    # The numbers docs/simulation.md shows.
    page = (ROOT / "docs" / "simulation.md").read_text(encoding="utf-8")
    assert f"time stuck           {spec:.1f} s" in page
    assert f"time stuck           {escape:.1f} s" in page
