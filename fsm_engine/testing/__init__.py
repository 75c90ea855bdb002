"""Property-test your own machines with Hypothesis: input scripts, draws, random machines.

Needs the optional ``testing`` extra (``pip install 'robot-fsm-engine[testing]'``, which brings
Hypothesis); ``import fsm_engine`` never imports this package. A typical test::

    machine = load_machine("machines/robot.yaml")

    @given(input_scripts(machine), draw_sequences(machine))
    def test_never_forward_into_a_wall(script, draws):
        for snapshot in run_script(machine, script, draws):
            ...

- :func:`input_scripts`: scripts of raw input values the machine declares, changing on ticks;
- :func:`raw_values`: raw readings of one input (any number in range, for a number input);
- :func:`draw_sequences`: values for each random source, from its declared domain;
- :func:`run_script`: every :class:`~fsm_engine.Snapshot` of a run on a script and draws;
- :func:`machines`, :func:`machine_texts`, :func:`machine_specs`: small random valid machines.

A consumer of the interpreter, the loader and the providers, like the cli; nothing in
fsm_engine imports it.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

try:
    from hypothesis import strategies as st
except ImportError as exc:  # the extra is missing: say which one
    raise ImportError(
        "fsm_engine.testing needs Hypothesis: pip install 'robot-fsm-engine[testing]'"
    ) from exc

from ..analysis.explore import input_domain
from ..interpreter import Interpreter, Snapshot
from ..model import Input, Machine, RandomSource, RawValue
from ..providers import RandomProvider, ScriptedInputs
from .machine_strategies import MachineSpec, machine_specs, machine_texts, machines

__all__ = [
    "DrawSequence",
    "InputScript",
    "MachineSpec",
    "draw_sequences",
    "input_scripts",
    "machine_specs",
    "machine_texts",
    "machines",
    "raw_values",
    "run_script",
]


@dataclass(frozen=True)
class InputScript:
    """Raw input values over time, as an input scenario CSV holds them.

    Attributes:
        rows: ``(time_ms, {input: raw})`` pairs, times strictly increasing and on the tick; each
            row holds from its time on (inputs a row leaves out keep their value).
        ticks: how many ticks a run on this script lasts.
    """

    rows: tuple[tuple[int, Mapping[str, RawValue]], ...]
    ticks: int

    def provider(self) -> ScriptedInputs:
        """A fresh input provider that replays the script."""
        return ScriptedInputs(self.rows, source="<hypothesis>")

    def csv(self, machine: Machine) -> str:
        """The script as an input scenario CSV (header ``t`` and one column per input).

        Paste a shrunk counterexample into a file and ``fsm-engine run --inputs`` shows it.
        """
        names = [i.name for i in machine.inputs]
        held: dict[str, RawValue] = {i.name: i.default for i in machine.inputs}
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["t", *names])
        for time_ms, values in self.rows:
            held.update(values)
            writer.writerow([_seconds(time_ms), *(held[name] for name in names)])
        return out.getvalue()


@dataclass(frozen=True)
class DrawSequence:
    """Values each random source returns, in order, one per draw; cycled when used up.

    Attributes:
        values: per source name, its values in draw order. A source left out (or given no
            values) returns its declared ``disabled`` value.
    """

    values: Mapping[str, tuple[RawValue, ...]]

    def provider(self) -> RandomProvider:
        """A fresh random provider that draws these values, each source from its start."""
        return _CycledDraws(self.values)


class _CycledDraws:
    """The :class:`~fsm_engine.providers.RandomProvider` behind :meth:`DrawSequence.provider`."""

    def __init__(self, values: Mapping[str, tuple[RawValue, ...]]) -> None:
        self._values = values
        self._next: dict[str, int] = {}

    def draw(self, source: RandomSource) -> RawValue:
        sequence = self._values.get(source.name, ())
        if not sequence:
            return source.disabled
        position = self._next.get(source.name, 0)
        self._next[source.name] = position + 1
        return sequence[position % len(sequence)]


def _seconds(time_ms: int) -> str:
    return f"{time_ms / 1000:g}"


@st.composite
def input_scripts(
    draw: st.DrawFn, machine: Machine, *, max_rows: int = 10, max_ticks: int = 100
) -> InputScript:
    """Scripts for ``machine``: rows of raw values from each input's declared encoding.

    Rows fall on tick times (``k * machine.tick_ms``, ``k >= 1``), so every row is read by a
    tick; the run lasts up to ``max_ticks`` ticks and always past the last row.

    Args:
        machine: whose inputs and tick to respect.
        max_rows: the most rows a script has.
        max_ticks: the most ticks a run lasts.
    """
    if max_ticks < 1:
        raise ValueError("max_ticks must be at least 1")
    ticks = draw(st.integers(1, max_ticks))
    row_ticks = draw(st.lists(st.integers(1, ticks), max_size=max_rows, unique=True).map(sorted))
    rows = []
    for tick in row_ticks:
        values = {i.name: draw(raw_values(machine, i)) for i in machine.inputs}
        rows.append((tick * machine.tick_ms, MappingProxyType(values)))
    return InputScript(tuple(rows), ticks)


def raw_values(machine: Machine, item: Input) -> st.SearchStrategy[RawValue]:
    """Raw readings of ``machine``'s input ``item``: its declared raw values, or for a number
    input any int or finite float in its range, often exactly a constant its guards use."""
    if item.range is None:
        return st.sampled_from(item.raw_values)
    low, high = item.range
    edges = st.sampled_from(input_domain(machine, item))
    inside: list[st.SearchStrategy[RawValue]] = [
        edges, st.floats(low, high, allow_nan=False, allow_infinity=False)]
    if math.ceil(low) <= math.floor(high):
        inside.append(st.integers(math.ceil(low), math.floor(high)))
    return st.one_of(inside)


def draw_sequences(machine: Machine, *, max_length: int = 10) -> st.SearchStrategy[DrawSequence]:
    """Draws for each of ``machine``'s random sources, each from its declared values.

    Args:
        machine: whose random sources to draw for.
        max_length: the most values a source's sequence has before it repeats.
    """
    per_source = {
        source.name: st.lists(st.sampled_from(source.values), min_size=1,
                              max_size=max_length).map(tuple)
        for source in machine.random_sources
    }
    return st.fixed_dictionaries(per_source).map(DrawSequence)


def run_script(
    machine: Machine, script: InputScript, draws: DrawSequence | None = None
) -> list[Snapshot]:
    """Run ``machine`` on ``script`` for ``script.ticks`` ticks; every snapshot, tick 0 first.

    The run ends early at the tick that enters a final state (S16).

    Without ``draws`` the RNG is disabled: each random source takes its declared value. Each call
    starts the draws afresh, so the same arguments give the same run.
    """
    rng = None if draws is None else draws.provider()
    robot = Interpreter(machine, inputs=script.provider(), rng=rng)
    return list(robot.run(script.ticks))
