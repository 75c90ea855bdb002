"""Small machine texts for tests: a template that keeps each test's machine to its point."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from fsm_engine import Machine, load_machine_text

TEMPLATE = """\
format: 1
name: {name}
tick: {tick}
initial: {initial}
inputs:
  Button: {{type: bool, default: 0}}
  Mode: {{type: enum, values: [Slow, Fast], default: Slow}}
random:
  Coin: {{values: [0, 1], disabled: 0}}
outputs:
  Lamp: {{values: [Off, On]}}
states:
{states}
transitions:
{transitions}
"""


def small_machine(
    transitions: list[tuple[str, str, str]],
    *,
    states: tuple[str, ...] = ("A", "B", "C"),
    initial: str = "A",
    tick: str = "100ms",
    lamp: dict[str, str] | None = None,
    name: str = "small",
    final: tuple[str, ...] = (),
) -> Machine:
    """A machine with inputs Button (bool, active high) and Mode (enum), random Coin (0/1),
    output Lamp (Off/On: On in every state but the first unless ``lamp`` says otherwise) and
    the given ``(from, to, guard)`` transitions in order; the ``final`` states are final."""
    lamp = lamp or {s: ("Off" if i == 0 else "On") for i, s in enumerate(states)}
    state_lines = "\n".join(
        f"  {s}: {{{'final: true, ' if s in final else ''}outputs: {{Lamp: {lamp[s]}}}}}"
        for s in states)
    transition_lines = (
        "\n".join(f"  - {{from: {a}, to: {b}, guard: '{g}'}}" for a, b, g in transitions) or "  []"
    )
    text = TEMPLATE.format(
        name=name, tick=tick, initial=initial, states=state_lines, transitions=transition_lines
    )
    if not transitions:
        text = text.replace("transitions:\n  []", "transitions: []")
    return load_machine_text(text, source=f"<{name}>")


# A Mealy machine (docs/semantics.md S25-S28): two motors; Go drives, every 300 ms in Drive the
# self-loop reverses Left only (Right holds), releasing Go stops both.
PULSE = """\
format: 1
name: pulse
kind: mealy
tick: 100ms
initial: Wait
inputs:
  Go: {type: bool, default: 0}
outputs:
  Left: {values: [Stop, Fwd, Rev]}
  Right: {values: [Stop, Fwd, Rev]}
initial_outputs: {Left: Stop, Right: Stop}
states:
  Wait: {}
  Drive: {}
transitions:
  - {from: Wait, to: Drive, guard: Go, outputs: {Left: Fwd, Right: Fwd}}
  - {from: Drive, to: Drive, guard: after 300ms and Go, outputs: {Left: Rev}}
  - {from: Drive, to: Wait, guard: not Go, outputs: {Right: Stop, Left: Stop}}
"""


def pulse() -> Machine:
    """The Mealy machine :data:`PULSE`, loaded."""
    return load_machine_text(PULSE, "<pulse>")


def mealy_text_of(path: Path) -> str:
    """A Moore machine file rewritten as the Mealy machine that behaves the same: each
    transition sets every output of its target, and the initial outputs are the initial
    state's (S26, S27). JSON, which is YAML."""
    data: dict[str, Any] = yaml.safe_load(path.read_text(encoding="utf-8"))
    states = data["states"]
    data["kind"] = "mealy"
    data["initial_outputs"] = states[data["initial"]]["outputs"]
    for transition in data["transitions"]:
        transition["outputs"] = states[transition["to"]]["outputs"]
    data["states"] = {name: {k: v for k, v in state.items() if k != "outputs"}
                      for name, state in states.items()}
    return json.dumps(data, indent=1)


def sonar_with_range(unit: str = "cm", low: float = 0, high: float = 400) -> Machine:
    """The shipped sonar avoider with its Distance input in another ``unit`` and range."""
    from tests.paths import MACHINES

    text = (MACHINES / "sonar_avoider.yaml").read_text(encoding="utf-8").replace(
        "unit: cm\n    range: [0, 400]\n    default: 400",
        f"unit: {unit}\n    range: [{low}, {high}]\n    default: {high}")
    return load_machine_text(text, "sonar.yaml")


LINE_FOLLOWER = """\
format: 1
name: line_follower
tick: 50ms
initial: Straight
inputs:
  Left_eye: {type: bool, default: 0}
  Right_eye: {type: bool, default: 0}
outputs:
  Left_motor: {values: [Fast, Slow]}
  Right_motor: {values: [Fast, Slow]}
states:
  Straight: {outputs: {Left_motor: Fast, Right_motor: Fast}}
  Steer_left: {outputs: {Left_motor: Slow, Right_motor: Fast}}
  Steer_right: {outputs: {Left_motor: Fast, Right_motor: Slow}}
transitions:
  - {from: Straight, to: Steer_left, guard: Left_eye and not Right_eye}
  - {from: Straight, to: Steer_right, guard: Right_eye and not Left_eye}
  - {from: Steer_left, to: Straight, guard: not Left_eye}
  - {from: Steer_right, to: Straight, guard: not Right_eye}
"""
"""A two-eyed line follower: its eyes straddle the line, and the one that sees it steers."""

LINE_ROBOT = """\
format: 1
body: {radius: 0.08, wheel_base: 0.12}
wheels:
  left: {output: Left_motor, speeds: {Fast: 0.2, Slow: 0.05}}
  right: {output: Right_motor, speeds: {Fast: 0.2, Slow: 0.05}}
sensors:
  Left_eye: {type: line, forward: 0.07, left: 0.02, on_line: 1, off_line: 0}
  Right_eye: {type: line, forward: 0.07, left: -0.02, on_line: 1, off_line: 0}
"""
"""The robot file for :data:`LINE_FOLLOWER`: two floor sensors 7 cm ahead, 4 cm apart."""
