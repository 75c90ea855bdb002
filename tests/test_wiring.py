"""Wiring pins: gpiozero's board_info.to_gpio() resolves every pin name when gpiozero is
installed (one physical pin under two names is caught; a pin gpiozero refuses is E614); without
gpiozero, BCM numbers and GPIO/BCM names are still checked and validation still works."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from fsm_engine import Machine, ScriptError, load_machine
from fsm_engine import wiring as wiring_module
from fsm_engine.wiring import load_wiring, pin_key, pin_problem
from tests.paths import ROOT

ACTIONS = "actions: {Forward: forward, Reverse: backward, Stop: stop}"


@pytest.fixture(scope="module")
def robot() -> Machine:
    return load_machine(ROOT / "machines" / "obstacle_avoider.yaml")


@pytest.fixture
def without_gpiozero(monkeypatch: pytest.MonkeyPatch) -> None:
    """As on a machine without the gpio extra: the lookup finds no gpiozero."""
    monkeypatch.setattr(wiring_module, "_board_info", lambda: None)


def wiring_text(sensor: object, left_forward: object) -> str:
    return (f"format: 1\ninputs: {{Obstacle_detector: {{pin: {sensor}}}}}\noutputs:\n"
            f"  Left_motor: {{motor: {{forward: {left_forward}, backward: 6}}, {ACTIONS}}}\n"
            f"  Right_motor: {{motor: {{forward: 7, backward: 8}}, {ACTIONS}}}\n")


def problems(robot: Machine, tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "w.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        load_wiring(path, robot)
    except ScriptError as exc:
        return [str(d).replace(str(path), "w.yaml") for d in exc.diagnostics]
    return []


@pytest.mark.parametrize("name", [17, "17", "GPIO17", "BCM17", "BOARD11", "J8:11", "WPI0"])
def test_gpiozero_resolves_every_name_of_gpio17_to_one_pin(name: object) -> None:
    assert pin_key(name) == "GPIO17"


@pytest.mark.parametrize("other", ["J8:11", "WPI0", "BOARD11"])
def test_one_pin_under_two_names_is_used_twice(robot: Machine, tmp_path: Path,
                                               other: str) -> None:
    assert problems(robot, tmp_path, wiring_text(17, f'"{other}"')) == [
        f"w.yaml:4:33: E602 pin '{other}' is already used by $.inputs.Obstacle_detector.pin "
        "(as 17: the same pin)"]


def test_a_pin_that_is_no_gpio_pin_is_e614_at_its_value(robot: Machine, tmp_path: Path) -> None:
    assert problems(robot, tmp_path, wiring_text("BOARD1", 5)) == [
        "w.yaml:2:35: E614 pin 'BOARD1': BOARD1 is not a GPIO pin"]


def test_the_pins_accepted_are_exactly_those_gpiozero_opens() -> None:
    from gpiozero.pins.mock import MockFactory

    factory = MockFactory()
    specs: list[object] = [*range(-1, 42), "WPI0", "WPI30", "J8:11", "BOARD1", "gpio17", ""]
    for spec in specs:
        try:
            factory.pin(spec)
            opens = True
        except Exception:
            opens = False
        assert (pin_problem(spec) is None) == opens, spec


def test_the_shipped_wiring_loads(robot: Machine) -> None:
    loaded = load_wiring(ROOT / "machines/wiring/obstacle_avoider.wiring.yaml", robot)
    assert len(loaded.outputs) == 2


@pytest.mark.usefixtures("without_gpiozero")
def test_without_gpiozero_bcm_numbers_and_names_are_still_one_pin(
    robot: Machine, tmp_path: Path
) -> None:
    assert [pin_key(p) for p in (17, "17", "GPIO17", "BCM17")] == ["GPIO17"] * 4
    assert pin_problem(28) == "there is no GPIO28; BCM numbers are 0 to 27"
    assert pin_problem("banana") is not None
    assert problems(robot, tmp_path, wiring_text(17, "GPIO17")) == [
        "w.yaml:4:33: E602 pin 'GPIO17' is already used by $.inputs.Obstacle_detector.pin "
        "(as 17: the same pin)"]


@pytest.mark.usefixtures("without_gpiozero")
def test_without_gpiozero_header_names_are_compared_as_written(
    robot: Machine, tmp_path: Path
) -> None:
    """The documented limit: BOARD11 is GPIO17, but only gpiozero knows the header."""
    assert pin_key("BOARD11") == "BOARD11"
    assert problems(robot, tmp_path, wiring_text(17, "BOARD11")) == []
    assert problems(robot, tmp_path, wiring_text("BOARD1", 5)) == []  # checked when opened
    assert problems(robot, tmp_path, wiring_text("BOARD11", "BOARD11")) == [
        "w.yaml:4:33: E602 pin 'BOARD11' is already used by $.inputs.Obstacle_detector.pin"]


def test_without_gpiozero_installed_the_lookup_falls_back_by_itself() -> None:
    probe = ("import sys; sys.modules['gpiozero'] = None\n"
             "from fsm_engine.wiring import pin_key\n"
             "print(pin_key('BOARD11'), pin_key('GPIO17'), pin_key(17))")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True, cwd=ROOT)
    assert result.stdout.split() == ["BOARD11", "GPIO17", "GPIO17"]
