"""Small machine texts for tests: a template that keeps each test's machine to its point."""

from __future__ import annotations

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


def sonar_with_range(unit: str = "cm", low: int = 0, high: int = 400) -> Machine:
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
