"""Helpers shared by the analysis tests: replaying witnesses and random runs."""

from __future__ import annotations

from collections.abc import Sequence

from fsm_engine import Interpreter, Machine, RandomSource
from fsm_engine.analysis import Witness
from fsm_engine.model import Input, RawValue
from fsm_engine.providers import ScriptedInputs, random_from_spec

HEAD = """format: 1
name: m
tick: 100ms
initial: A
inputs:
  go: {type: bool, default: 0}
  stop: {type: bool, default: 0}
outputs:
  Motor: {values: [Stop, Go]}
"""
"""The declarations most analysis test machines share: two bool inputs and a motor."""


def replay(machine: Machine, witness: Witness, ticks: int | None = None) -> Interpreter:
    """An interpreter driven by the witness's CSV and ``--rng`` option, stepped ``ticks``."""
    inputs = ScriptedInputs.from_csv_text(witness.csv_text(), machine)
    interpreter = Interpreter(machine, inputs=inputs, rng=random_from_spec(witness.rng_spec))
    for _ in range(witness.ticks if ticks is None else ticks):
        interpreter.step()
    return interpreter


def brute_raws(item: Input) -> tuple[RawValue, ...]:
    """Raw values to try for ``item``: its raw domain, or for a number input a grid of quarter
    steps over its range, independent of the constants its guards use (so every piece of the
    range between two constants of the generated machines, which are whole or halves, is hit)."""
    if item.range is None:
        return item.raw_values
    low, high = item.range
    steps = int((high - low) * 4)
    return tuple(low + k / 4 if k % 4 else low + k // 4 for k in range(steps + 1))


def scripted(machine: Machine, rolls: Sequence[int]) -> ScriptedInputs:
    """One row per tick; each input's raw value picked from its domain by ``rolls``."""
    rows = []
    for tick, roll in enumerate(rolls, start=1):
        values: dict[str, RawValue] = {}
        for offset, item in enumerate(machine.inputs):
            raws = brute_raws(item)
            values[item.name] = raws[(roll >> (2 * offset)) % len(raws)]
        rows.append((tick * machine.tick_ms, values))
    return ScriptedInputs(rows)


class RolledRandom:
    """Random values picked from each source's domain by a cycling list of rolls."""

    def __init__(self, rolls: Sequence[int]) -> None:
        self.rolls = list(rolls) or [0]
        self.next = 0

    def draw(self, source: RandomSource) -> RawValue:
        """The source value the next roll picks."""
        roll = self.rolls[self.next % len(self.rolls)]
        self.next += 1
        return source.values[roll % len(source.values)]
