"""Hypothesis strategies for the generator tests: feature-rich machines with hostile names,
input scripts and draw sequences.

A machine from :func:`rich_specs` uses every construct of today's format, Moore or Mealy: bool
inputs with integer or text raw values (several raws may mean one value), latched (S18) or not,
enum inputs with and without an encoding, number inputs (S17) with integer, negative, fractional
and wide ranges compared by ``== != < <= > >=``, random sources with integer (negative too) or name
values, several outputs, ``after`` on and off the tick (``after 0ms`` too), ``==`` / ``!=`` on
every kind of name, ``and`` / ``or`` / ``not``, ``true`` / ``false``, and final states. Its
names are drawn from C and Python keywords, names differing only in case, unicode and names
that look like generated ones.
"""

from __future__ import annotations

import json
import math
import unicodedata
from dataclasses import dataclass

from hypothesis import strategies as st

from fsm_engine import Input, load_machine_text
from fsm_engine.providers.inputs import number_cell
from tests.strategies import MachineSpec, machine_specs

__all__ = ["HOSTILE_NAMES", "Case", "cases", "number_cells", "rich_specs"]

# The columns run adds to CSV files: no input, random source or output may be called so (E211).
_CSV_COLUMNS = ("tick", "t", "state", "fired")

HOSTILE_NAMES = (
    "int", "switch", "class", "None", "True", "False_", "bool", "HIGH", "NULL", "main", "self",
    "len", "step", "init", "Machine", "in", "m", "next", "drawn", "hit", "draw",
    "ctx", "i", "r0", "Stop", "stop", "STOP", "_x", "__x", "a__b", "x_", "U_x", "U_78",
    "state_A", "out_A", "é", "É", "ﬁ", "fi", "名前", "Ωmega", "x1", "X1", "def", "return",
)


def _names(count: int) -> st.SearchStrategy[list[str]]:
    plain = st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,6}", fullmatch=True).filter(
        lambda n: n not in ("and", "or", "not", "after", "true", "false", *_CSV_COLUMNS))
    # Names equal after NFKC are one name to the loader (E212): draw them unique that way.
    return st.lists(st.one_of(st.sampled_from(HOSTILE_NAMES), plain), min_size=count,
                    max_size=count, unique_by=lambda n: unicodedata.normalize("NFKC", n))


def _q(text: object) -> str:
    return json.dumps(text, ensure_ascii=False)


@dataclass(frozen=True)
class RichSpec:
    """A machine using every construct, as YAML parts."""

    tick_ms: int
    # (name, kind, values, encoding); kind "bool", "latched" (a latched bool), "enum" or
    # "number", whose values are (low, high, default)
    inputs: tuple[tuple[str, str, tuple[object, ...], tuple[tuple[object, object], ...]], ...]
    random: tuple[tuple[str, tuple[object, ...], object], ...]
    outputs: tuple[tuple[str, tuple[str, ...]], ...]
    states: tuple[tuple[str, tuple[str, ...]], ...]
    transitions: tuple[tuple[str, str, str], ...]
    finals: tuple[str, ...] = ()  # final states (S16), each without transitions
    # A Mealy machine (S25-S27): per transition, the value it sets for each output, or None
    # (the output holds); the first state's chosen values are the initial outputs. None: Moore.
    transition_outputs: tuple[tuple[str | None, ...], ...] | None = None

    def yaml(self) -> str:
        """The machine as a YAML document the loader accepts."""
        lines = ["format: 1", "name: rich", f"tick: {self.tick_ms}ms",
                 f"initial: {_q(self.states[0][0])}"]
        if self.inputs:
            lines.append("inputs:")
        for name, kind, values, encoding in self.inputs:
            if kind == "number":
                low, high, default = values
                lines.append(f"  {_q(name)}: {{type: number, range: [{low}, {high}], "
                             f"default: {default}}}")
                continue
            parts = ["type: bool, latched: true" if kind == "latched" else f"type: {kind}"]
            if kind == "enum":
                parts.append(f"values: [{', '.join(_q(v) for v in values)}]")
            if encoding:
                pairs = ", ".join(f"{{raw: {_q(r)}, value: {_q(v)}}}" for r, v in encoding)
                parts.append(f"encoding: [{pairs}]")
                default = encoding[-1][0]
            else:
                default = values[0] if kind == "enum" else 0
            parts.append(f"default: {_q(default)}")
            lines.append(f"  {_q(name)}: {{{', '.join(parts)}}}")
        if self.random:
            lines.append("random:")
        for name, values, disabled in self.random:
            lines.append(f"  {_q(name)}: {{values: [{', '.join(_q(v) for v in values)}], "
                         f"disabled: {_q(disabled)}}}")
        lines.append("outputs:")
        for name, values in self.outputs:
            lines.append(f"  {_q(name)}: {{values: [{', '.join(_q(v) for v in values)}]}}")
        lines.append("safe_outputs: {" + ", ".join(
            f"{_q(name)}: {_q(values[0])}" for name, values in self.outputs) + "}")
        mealy = self.transition_outputs is not None
        if mealy:
            first = zip(self.outputs, self.states[0][1], strict=True)
            lines += ["kind: mealy", "initial_outputs: {" + ", ".join(
                f"{_q(o)}: {_q(v)}" for (o, _), v in first) + "}"]
        lines.append("states:")
        for name, chosen in self.states:
            pairs = zip(self.outputs, chosen, strict=True)
            outs = ", ".join(f"{_q(o)}: {_q(v)}" for (o, _), v in pairs)
            final = "final: true" if name in self.finals else ""
            if mealy:
                lines.append(f"  {_q(name)}: {{{final}}}")
            else:
                lines.append(f"  {_q(name)}: {{{final + ', ' if final else ''}outputs: "
                             f"{{{outs}}}}}")
        lines.append("transitions:" if self.transitions else "transitions: []")
        for i, (a, b, g) in enumerate(self.transitions):
            sets = "" if self.transition_outputs is None else ", ".join(
                f"{_q(o)}: {_q(v)}" for (o, _), v in zip(
                    self.outputs, self.transition_outputs[i], strict=True) if v is not None)
            outs = f", outputs: {{{sets}}}" if sets else ""
            lines.append(f"  - {{from: {_q(a)}, to: {_q(b)}, guard: {_q(g)}{outs}}}")
        return "\n".join(lines) + "\n"


@st.composite
def rich_specs(draw: st.DrawFn) -> RichSpec:
    """A :class:`RichSpec`: up to 5 states, 3 inputs, 2 random sources, 2 outputs."""
    n_in, n_rnd, n_out = draw(st.integers(0, 3)), draw(st.integers(0, 2)), draw(st.integers(1, 2))
    n_states = draw(st.integers(1, 5))
    names = draw(_names(n_in + n_rnd + n_out + n_states))
    inputs: list[tuple[str, str, tuple[object, ...], tuple[tuple[object, object], ...]]] = []
    numbers: dict[str, tuple[int | float, ...]] = {}
    for name in names[:n_in]:
        kind = draw(st.sampled_from(["bool", "enum", "number"]))
        if kind == "bool":
            style = draw(st.sampled_from(["plain", "low", "text", "many"]))
            encoding = {"plain": (), "low": ((0, True), (1, False)),
                        "text": (("HIGH", True), ("LOW", False)),
                        "many": ((0, False), (1, True), (2, True), ("x", False))}[style]
            inputs.append((name, "latched" if draw(st.booleans()) else "bool", (), encoding))
        elif kind == "number":
            low, high, inside = draw(st.sampled_from(_NUMBER_RANGES))
            numbers[name] = inside
            default = draw(st.sampled_from([low, high, *inside]))
            inputs.append((name, "number", (low, high, default), ()))
        else:
            values = tuple(draw(_names(draw(st.integers(1, 3)))))
            encoding = ()
            if draw(st.booleans()):
                encoding = tuple((k * 3 - 2, values[k % len(values)])
                                 for k in range(len(values) + draw(st.integers(0, 1))))
            inputs.append((name, "enum", values, encoding))
    random = []
    for name in names[n_in:n_in + n_rnd]:
        values = tuple(draw(st.one_of(
            st.lists(st.integers(-3, 3), min_size=1, max_size=3, unique=True),
            _names(draw(st.integers(1, 3))))))
        random.append((name, values, draw(st.sampled_from(values))))
    outputs = []
    for name in names[n_in + n_rnd:n_in + n_rnd + n_out]:
        outputs.append((name, tuple(draw(_names(draw(st.integers(1, 3)))))))
    state_names = names[n_in + n_rnd + n_out:]
    states = tuple((s, tuple(draw(st.sampled_from(values)) for _, values in outputs))
                   for s in state_names)
    atoms: list[st.SearchStrategy[str]] = [st.sampled_from(
        ["after 0ms", "after 100ms", "after 150ms", "after 250ms", "after 1s", "true", "false"])]
    for name, kind, values, _ in inputs:
        if kind in ("bool", "latched"):
            atoms.append(st.sampled_from([name, f"not {name}", f"{name} == true",
                                          f"{name} != true", f"{name} == false"]))
        elif kind == "number":
            # Constants strictly inside the range: never always true or false (E309).
            atoms.append(st.builds(lambda op, v, n=name: f"{n} {op} {v}",
                                   st.sampled_from(["==", "!=", "<", "<=", ">", ">="]),
                                   st.sampled_from(numbers[name])))
        else:
            atoms.append(st.builds(lambda op, v, n=name: f"{n} {op} {v}",
                                   st.sampled_from(["==", "!="]), st.sampled_from(values)))
    for name, values, _ in random:
        atoms.append(st.builds(lambda op, v, n=name: f"{n} {op} {v}",
                               st.sampled_from(["==", "!="]), st.sampled_from(values)))
    guards = st.recursive(st.one_of(atoms), lambda inner: st.one_of(
        inner.map(lambda g: f"not ({g})"),
        st.builds(lambda a, op, b: f"({a}) {op} ({b})", inner, st.sampled_from(["and", "or"]),
                  inner)), max_leaves=4)
    transitions = tuple(draw(st.lists(
        st.tuples(st.sampled_from(state_names), st.sampled_from(state_names), guards),
        max_size=8, unique_by=lambda t: (t[0], t[2]))))
    quiet = [name for name in state_names if name not in {t[0] for t in transitions}]
    finals = tuple(name for name in quiet if draw(st.booleans()))
    sets = None
    if draw(st.booleans()):  # a Mealy machine: each transition sets some, all or no outputs
        sets = tuple(tuple(draw(st.one_of(st.none(), st.sampled_from(values)))
                           for _, values in outputs) for _ in transitions)
    return RichSpec(draw(st.sampled_from([50, 100])), tuple(inputs), tuple(random),
                    tuple(outputs), states, transitions, finals, sets)


# (low, high, constants strictly inside): whole, negative, fractional, tiny, wide, 2^53.
_NUMBER_RANGES: tuple[tuple[int | float, int | float, tuple[int | float, ...]], ...] = (
    (0, 400, (20, 40, 39, 20.5)),
    (-50, 50, (-10, 0, 0.0, 12, -0.5)),
    (0.5, 10.25, (1, 2.5, 9.75, 0.75)),
    (0, 1, (0.1, 0.3, 0.5, 0.9999)),
    (-1000000, 1000000, (-999999.5, 0.001, 123456)),
    (-9007199254740992, 9007199254740992, (9007199254740991, -1, 1e15, 0.5)),
)


def number_cells(item: Input) -> st.SearchStrategy[str]:
    """CSV cells of number input ``item`` as people and sensors write them (``25``, ``007``,
    ``-0``, ``12.50``, ``-0.0``, 20 decimals), each within the range (S17)."""
    assert item.range is not None
    low, high = item.range
    whole = st.integers(math.ceil(low), math.floor(high))
    texts = st.one_of(
        whole.map(str), whole.map(lambda n: f"{n:04d}"),
        st.sampled_from(["0", "-0", "-0.0", "0.0", "1.5", "12.50", "0.1", "0.30000000000000004",
                         "2.4999999999999999", "39.99999999999999999999"]),
        st.builds(lambda n, digits: f"{n}.{digits}", whole,
                  st.from_regex(r"[0-9]{1,20}", fullmatch=True)),
        st.floats(low, high, allow_nan=False, allow_infinity=False).map(repr),
        st.integers(-3, 3).flatmap(lambda k: st.sampled_from(
            [repr(float(low) + k), repr(float(high) - abs(k))])))
    return texts.filter(lambda text: number_cell(text, low, high) is not None)


@dataclass(frozen=True)
class Case:
    """A machine, an input script and a draw sequence for one differential run."""

    yaml: str
    csv: str
    rng: str
    ticks: int


@st.composite
def cases(draw: st.DrawFn) -> Case:
    """A machine (from tests/strategies.py or :func:`rich_specs`) with a script and draws."""
    spec: RichSpec | MachineSpec = draw(st.one_of(machine_specs(variables=True), rich_specs()))
    # Raw values and random values as the loaded machine has them, whatever the spec's shape.
    machine = load_machine_text(spec.yaml(), "<case>")
    cell = {item.name: st.one_of(st.just(""), number_cells(item)) if item.range is not None
            else st.sampled_from(["", *(str(r) for r in item.raw_values)])
            for item in machine.inputs}
    columns = list(cell)
    times = sorted(set(draw(st.lists(st.integers(0, 60), max_size=6))))
    rows = ["t" + "".join(f",{c}" for c in columns)]
    for time in times:
        cells = [draw(cell[c]) for c in columns]
        rows.append(f"{time * 35 / 1000:g}" + "".join(f",{c}" for c in cells))
    choices = [str(v) for source in machine.random_sources for v in source.values]
    rng = "disabled"
    if choices and draw(st.booleans()):
        # With two sources, one's values are outside the other's domain: both implementations
        # must stop at the same tick. (A value of no source at all is refused before tick 0.)
        sequence = draw(st.lists(st.sampled_from(choices), min_size=1, max_size=6))
        rng = "sequence:" + ",".join(sequence)
    return Case(spec.yaml(), "\n".join(rows) + "\n", rng, draw(st.integers(5, 60)))
