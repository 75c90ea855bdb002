"""examples/arduino/obstacle_avoider: its generated C is current, and the sketch drives the motor
pins exactly as the interpreter drives the machine's outputs.

No Arduino toolchain is installed, so the sketch is compiled as the Arduino IDE would (an
``#include "Arduino.h"`` before it, C++ for the sketch, C for the generated file) against a
small stub of the Arduino API, then run on the PC with simulated time and pins.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

from fsm_engine import Interpreter, load_machine
from fsm_engine.cli import main
from fsm_engine.providers import FixedRandom
from tests.generate_tools import compiler
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
EXAMPLE = ROOT / "examples" / "arduino" / "obstacle_avoider"
STUB = ROOT / "tests" / "c" / "arduino"
STRICT = ("-Wall", "-Wextra", "-Werror", "-pedantic")

# The sketch's pins, as its comment documents: IN1 high = forward, IN2 high = reverse.
MOTOR_PINS = {"Left_motor": (5, 6), "Right_motor": (9, 10)}


def test_the_examples_generated_c_is_up_to_date() -> None:
    assert main(["generate", str(ROBOT), "--lang", "c", "-o", str(EXAMPLE), "--check", "-q"]) == 0


def test_the_sketch_compiles_and_drives_the_pins_as_the_interpreter_drives_the_outputs(
    tmp_path: Path,
) -> None:
    sketch = tmp_path / "sketch.cpp"
    ino = EXAMPLE / "obstacle_avoider.ino"
    sketch.write_text(f'#include "Arduino.h"\n#line 1 "{ino.name}"\n' + ino.read_text())
    machine_object = tmp_path / "obstacle_avoider.o"
    subprocess.run([compiler("gcc"), "-std=c99", *STRICT, "-c", str(EXAMPLE / "obstacle_avoider.c"),
                    "-o", str(machine_object)], check=True)
    program = tmp_path / "sketch"
    subprocess.run([compiler("g++"), "-std=c++11", *STRICT, f"-I{STUB}", f"-I{EXAMPLE}",
                    str(sketch), str(STUB / "sketch_main.cpp"), str(machine_object),
                    "-o", str(program)], check=True)
    printed = subprocess.run([str(program)], check=True, capture_output=True, text=True).stdout
    assert printed.splitlines() == _expected_pin_changes()


def _expected_pin_changes() -> list[str]:
    """What sketch_main.cpp prints, from the interpreter: the IR pin reads an obstacle (LOW,
    raw 0) from 4.0 s to 4.2 s, every draw is 0 (turn right), 7 s of 100 ms ticks."""
    machine = load_machine(ROBOT)
    interpreter = Interpreter(
        machine,
        inputs=lambda t: {"Obstacle_detector": 0 if 4000 <= t < 4200 else 1},
        rng=FixedRandom(0),
    )
    pins = dict.fromkeys((pin for pair in MOTOR_PINS.values() for pin in pair), 0)
    lines = []
    for snapshot in interpreter.run(70):
        for output, (in1, in2) in MOTOR_PINS.items():
            value = snapshot.outputs[output]
            for pin, level in ((in1, value == "Forward"), (in2, value == "Reverse")):
                if pins[pin] != int(level):
                    pins[pin] = int(level)
                    lines.append(f"{snapshot.tick * machine.tick_ms} {pin} {int(level)}")
    assert lines, "the scenario must move the motors"
    return lines
