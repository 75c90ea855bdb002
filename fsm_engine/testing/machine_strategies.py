"""Hypothesis strategies for random valid machines, as YAML text and as loaded Machines.

A generated machine has 1-4 states, one output, up to two bool inputs (active high or low, or
encoded with text raws or several raws per value; some ``latched: true``, S18), an optional
enum input, an optional number
input, an optional random source (integer or name values), maybe ``safe_outputs`` and
``exclusive_guards: true``, and up to six transitions whose guards mix ``after`` (on and off
the tick, and ``not after``: a way out that closes), inputs, their edges (``rose(b0)``,
``fell(b1)``; leave them out with ``edges=False``), random comparisons, ``and`` /
``or`` / ``not`` and ``true`` / ``false``; a state without transitions may be final. A Mealy
machine (``mealy=True``, or either kind with ``mealy=None``) has two outputs, ``Motor`` and
``Lamp``, initial outputs, and transitions that set some, all or none of them; with
``variables=True`` a machine may have a bounded variable ``v0`` that guards compare and
transition actions change (some of which can leave its range at run time, S22). They hold what
real files hold: enum encodings that cover only some values, several raw values per logical
value, text raws (``HIGH``, ``lo``), input, value and state names that look like keywords or
YAML 1.1 booleans (``notX``, ``AND``, ``On``, ``yes``), overlapping guards the declared order
decides, and self-loops. Sizes are small on purpose: fsm-engine's own analysis tests compare
against brute force. Import them from :mod:`fsm_engine.testing`.

Imports Hypothesis and the loader; nothing imports this module but :mod:`fsm_engine.testing`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from hypothesis import strategies as st

from ..loader import load_machine_text
from ..model import Machine

__all__ = ["MachineSpec", "machine_specs", "machine_texts", "machines"]


@dataclass(frozen=True)
class MachineSpec:
    """The parts of a generated machine, before rendering to YAML."""

    tick_ms: int
    bools: tuple[tuple[str, bool], ...]  # (name, active_low)
    enum_values: tuple[str, ...]  # empty: no enum input
    # (raw, value) pairs, the first one's raw is the default; empty: the default encoding
    enum_encoding: tuple[tuple[int | str, str], ...]
    random_values: tuple[int | str, ...]  # empty: no random source
    random_disabled: int | str
    states: tuple[tuple[str, str], ...]  # (name, Motor value)
    transitions: tuple[tuple[str, str, str], ...]  # (from, to, guard)
    finals: tuple[str, ...] = ()  # final states (each without transitions)
    number_default: int | float | None = None  # a number input n0 in [0, 6]; None: no n0
    variable_initial: int | None = None  # a variable v0 in VARIABLE_RANGE; None: no v0
    actions: tuple[tuple[str, ...], ...] = ()  # per transition (by position), its actions
    # kind: mealy: initial (Motor, Lamp) values, and per transition the outputs it sets
    mealy_initial: tuple[str, str] | None = None
    transition_outputs: tuple[tuple[tuple[str, str], ...], ...] = ()
    # (name, (raw, value) rows) for bools with their own encoding, which then replaces
    # active_low; the first row's raw is the default
    bool_encodings: tuple[tuple[str, tuple[tuple[int | str, bool], ...]], ...] = ()
    safe_motor: str | None = None  # safe_outputs' Motor value; then Motor also has Slow
    exclusive_guards: bool = False
    latched: tuple[str, ...] = ()  # the bools declared `latched: true` (S18)

    @property
    def mealy(self) -> bool:
        """Whether the machine is a Mealy machine (outputs on transitions)."""
        return self.mealy_initial is not None

    def yaml(self) -> str:
        """The machine as a YAML document the loader accepts."""
        lines = ["format: 1", "name: generated", f"tick: {self.tick_ms}ms",
                 f"initial: {self.states[0][0]}"]
        if self.mealy_initial is not None:
            motor, lamp = self.mealy_initial
            lines += ["kind: mealy", f"initial_outputs: {{Motor: {motor}, Lamp: {lamp}}}"]
        if self.bools or self.enum_values or self.number_default is not None:
            lines.append("inputs:")
        if self.number_default is not None:
            lines.append(f"  n0: {{type: number, unit: cm, range: [{NUMBER_RANGE[0]}, "
                         f"{NUMBER_RANGE[1]}], default: {self.number_default}}}")
        own = dict(self.bool_encodings)
        for name, active_low in self.bools:
            kind = "type: bool, latched: true" if name in self.latched else "type: bool"
            if name in own:
                rows = ", ".join(f"{{raw: {json.dumps(raw)}, value: {json.dumps(value)}}}"
                                 for raw, value in own[name])
                lines.append(f"  {name}: {{{kind}, default: {json.dumps(own[name][0][0])}, "
                             f"encoding: [{rows}]}}")
                continue
            encoding = (", encoding: [{raw: 0, value: true}, {raw: 1, value: false}]"
                        if active_low else "")
            lines.append(f"  {name}: {{{kind}, default: 0{encoding}}}")
        if self.enum_values and self.enum_encoding:
            rows = ", ".join(f"{{raw: {json.dumps(raw)}, value: {value}}}"
                             for raw, value in self.enum_encoding)
            lines.append(f"  e0: {{type: enum, values: [{', '.join(self.enum_values)}], "
                         f"encoding: [{rows}], default: {json.dumps(self.enum_encoding[0][0])}}}")
        elif self.enum_values:
            values, first = ", ".join(self.enum_values), self.enum_values[0]
            lines.append(f"  e0: {{type: enum, values: [{values}], default: {first}}}")
        if self.random_values:
            values = ", ".join(str(v) for v in self.random_values)
            lines += ["random:", f"  r0: {{values: [{values}], disabled: {self.random_disabled}}}"]
        if self.variable_initial is not None:
            low, high = VARIABLE_RANGE
            lines += ["variables:",
                      f"  v0: {{range: [{low}, {high}], initial: {self.variable_initial}}}"]
        # Slow is driven by safe_outputs at most: W411 only when it is not.
        motor = "[Stop, Go]" if self.safe_motor is None else "[Stop, Go, Slow]"
        lines += ["outputs:", f"  Motor: {{values: {motor}}}"]
        if self.mealy:
            lines.append("  Lamp: {values: [Off, 'On']}")
        if self.safe_motor is not None:
            lamp = ", Lamp: Off" if self.mealy else ""
            lines.append(f"safe_outputs: {{Motor: {self.safe_motor}{lamp}}}")
        if self.exclusive_guards:
            lines.append("exclusive_guards: true")
        if self.mealy:
            lines += ["states:"]
            lines += [f"  {name}: {{{'final: true' if name in self.finals else ''}}}"
                      for name, _ in self.states]
        else:
            lines += ["states:"]
            lines += [f"  {name}: {{{'final: true, ' if name in self.finals else ''}"
                      f"outputs: {{Motor: {value}}}}}" for name, value in self.states]
        lines.append("transitions:" if self.transitions else "transitions: []")
        for i, (a, b, g) in enumerate(self.transitions):
            sets = self.transition_outputs[i] if self.mealy else ()
            outputs = (", outputs: {" + ", ".join(f"{o}: '{v}'" for o, v in sets) + "}"
                       if sets else "")
            actions = self.actions[i] if i < len(self.actions) else ()
            more = f", actions: {json.dumps(list(actions))}" if actions else ""
            lines.append(f"  - {{from: {a}, to: {b}, guard: {json.dumps(g)}{outputs}{more}}}")
        return "\n".join(lines) + "\n"


def _atoms(spec_bools: tuple[str, ...], enum_values: tuple[str, ...],
           random_values: tuple[int | str, ...], number: bool = False,
           variable: bool = False, edges: bool = False) -> st.SearchStrategy[str]:
    options: list[st.SearchStrategy[str]] = [
        st.sampled_from(["after 100ms", "after 200ms", "after 250ms", "after 300ms", "true",
                         "false"]),
    ]
    if variable:
        # 1 and 2 lie strictly inside [0, 3]: no comparison is always true or false (E309).
        options.append(st.builds(lambda op, c: f"v0 {op} {c}",
                                 st.sampled_from(["<", "<=", ">", ">=", "==", "!="]),
                                 st.sampled_from(["1", "2"])))
    if number:
        # Constants strictly inside the range: never a load-time E308 / E309.
        options.append(st.builds(lambda op, c: f"n0 {op} {c}",
                                 st.sampled_from(["<", "<=", ">", ">=", "==", "!="]),
                                 st.sampled_from(NUMBER_CONSTANTS)))
    if spec_bools:
        options.append(st.sampled_from(spec_bools))
        if edges:
            options.append(st.builds(lambda op, name: f"{op}({name})",
                                     st.sampled_from(["rose", "fell"]),
                                     st.sampled_from(spec_bools)))
    if enum_values:
        options.append(st.builds(lambda op, v: f"e0 {op} {v}", st.sampled_from(["==", "!="]),
                                 st.sampled_from(enum_values)))
    if random_values:
        options.append(st.builds(lambda op, v: f"r0 {op} {v}", st.sampled_from(["==", "!="]),
                                 st.sampled_from(random_values)))
    return st.one_of(options)


def _guards(atoms: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    return st.recursive(
        atoms,
        lambda inner: st.one_of(
            inner.map(lambda g: f"not ({g})"),
            st.builds(lambda a, op, b: f"({a}) {op} ({b})", inner,
                      st.sampled_from(["and", "or"]), inner),
        ),
        max_leaves=3,
    )


NUMBER_RANGE = (0, 6)
VARIABLE_RANGE = (0, 3)
# Each can give a value in range for some v0 (never E219); + 1, - 1 and * 2 can also leave it.
ACTIONS = ("v0 = v0 + 1", "v0 = v0 - 1", "v0 = 0", "v0 = 3 - v0", "v0 = v0 * 2",
           "v0 = (v0 + 1) * (2 - 1)")
NUMBER_CONSTANTS = ("1", "2", "2.5", "3", "4", "5")

# Names a tokenizer or a YAML 1.1 reader could take for something else.
BOOL_NAMES = ("b0", "b1", "notX", "AND", "On", "or_", "true_")
ENUM_VALUES = ("A", "B", "On", "notX", "Off", "NOT")
STATE_NAMES = ("On", "Off", "yes", "notX", "AND", "after_", "S")
RANDOM_NAMES = ("Left", "Right", "On", "no")
RAWS: tuple[int | str, ...] = (0, 1, 2, 7, "HIGH", "lo", "Off")
# Bool encodings real files hold besides 0/1: text raws, several raws per value.
BOOL_ENCODINGS: tuple[tuple[tuple[int | str, bool], ...], ...] = (
    (("LOW", False), ("HIGH", True)),
    ((0, False), (1, True), (2, True)),
    (("on", True), ("off", False), (7, False)),
)


@st.composite
def _encodings(draw: st.DrawFn, values: tuple[str, ...]) -> tuple[tuple[int | str, str], ...]:
    """Empty (the default encoding), or raws for only some values, maybe several per value."""
    if not values or draw(st.integers(0, 2)) == 0:
        return ()
    covered = draw(st.lists(st.sampled_from(values), min_size=1, max_size=len(values),
                            unique=True))
    raws = draw(st.lists(st.sampled_from(RAWS), min_size=len(covered),
                         max_size=len(covered) + 2, unique=True))
    # Every covered value gets a raw; the extra raws go to covered values too.
    return tuple((raw, covered[i] if i < len(covered) else draw(st.sampled_from(covered)))
                 for i, raw in enumerate(raws))


@st.composite
def machine_specs(draw: st.DrawFn, max_states: int = 4,
                  mealy: bool | None = None, edges: bool = True, *,
                  variables: bool = False) -> MachineSpec:
    """A :class:`MachineSpec` for a small random valid machine.

    Args:
        max_states: at most this many states.
        mealy: a Mealy machine (``True``), a Moore machine (``False``) or either (``None``,
            the default).
        edges: guards may read ``rose(X)`` / ``fell(X)`` of the bool inputs.
        variables: sometimes give it the variable ``v0`` and transition actions.
    """
    tick_ms = draw(st.sampled_from([50, 100]))
    bool_count = draw(st.integers(0, 2))
    bool_names = draw(st.lists(st.sampled_from(BOOL_NAMES), min_size=bool_count,
                               max_size=bool_count, unique=True))
    bools = tuple((name, draw(st.booleans())) for name in bool_names)
    bool_encodings = tuple((name, draw(st.sampled_from(BOOL_ENCODINGS))) for name in bool_names
                           if draw(st.integers(0, 2)) == 0)
    enum_count = draw(st.sampled_from([0, 2, 2, 3]))
    enum_values = tuple(draw(st.lists(st.sampled_from(ENUM_VALUES), min_size=enum_count,
                                      max_size=enum_count, unique=True)))
    enum_encoding = draw(_encodings(enum_values))
    random_values: tuple[int | str, ...] = draw(st.sampled_from(
        [(), (0, 1), (0, 1, 2), (RANDOM_NAMES[0], RANDOM_NAMES[1]), RANDOM_NAMES[1:]]))
    random_disabled = draw(st.sampled_from(random_values)) if random_values else 0
    count = draw(st.integers(1, max_states))
    # S0, S1, ... or, for some, names that look like keywords or YAML 1.1 booleans.
    names = [draw(st.sampled_from([f"S{i}", f"S{i}", *STATE_NAMES])) for i in range(count)]
    names = [name if names.index(name) == i else f"S{i}" for i, name in enumerate(names)]
    states = tuple((name, draw(st.sampled_from(["Stop", "Go"]))) for name in names)
    number_default = draw(st.sampled_from([None, None, 0, 6, 2.5]))
    variable_initial = draw(st.sampled_from([None, None, 0, 1, 3])) if variables else None
    guards = _guards(_atoms(tuple(n for n, _ in bools), enum_values, random_values,
                            number_default is not None, variable_initial is not None,
                            edges))
    if bools:
        # Whole guards of two shapes real files hold: a way out that closes after a while
        # (the machine can get stuck, W406) and the sensor beside a time-out (an overlap the
        # declared order decides, W415).
        sensors = st.sampled_from([n for n, _ in bools])
        guards = st.one_of(guards, st.builds(lambda b, ms: f"{b} and not after {ms}ms", sensors,
                                             st.sampled_from([100, 200, 250])),
                           sensors, st.just("after 200ms"))
    # Self-loops are drawn on purpose, not only when the two names happen to match.
    # So are edges to the next state: a ring, as real machines cycle through their states.
    edge = st.one_of(st.tuples(st.sampled_from(names), st.sampled_from(names)),
                     st.sampled_from(names).map(lambda n: (n, n)),
                     st.sampled_from([(n, names[(i + 1) % count]) for i, n in enumerate(names)]))
    transitions = tuple(draw(st.lists(
        st.builds(lambda e, g: (*e, g), edge, guards), max_size=6,
        unique_by=lambda t: (t[0], t[2]))))
    if draw(st.integers(0, 3)) == 0:
        # Every way out of the initial state closes after 200 ms: it can get stuck (W406).
        transitions = tuple((a, b, f"({g}) and not after 200ms" if a == names[0] else g)
                            for a, b, g in transitions)
    # A state without transitions may be final (S16); a final state may have none.
    quiet = [name for name in names if all(t[0] != name for t in transitions)]
    finals = tuple(name for name in quiet if draw(st.booleans()))
    if mealy is None:
        mealy = draw(st.booleans())
    mealy_initial = None
    transition_outputs: tuple[tuple[tuple[str, str], ...], ...] = ()
    if mealy:
        mealy_initial = (draw(st.sampled_from(["Stop", "Go"])),
                         draw(st.sampled_from(["Off", "On"])))
        sets = st.tuples(st.sampled_from([None, "Stop", "Go"]),
                         st.sampled_from([None, "Off", "On"]))
        transition_outputs = tuple(
            tuple((o, v) for o, v in zip(("Motor", "Lamp"), draw(sets), strict=True) if v)
            for _ in transitions)
    actions: tuple[tuple[str, ...], ...] = ()
    if variable_initial is not None:
        actions = tuple(tuple(draw(st.lists(st.sampled_from(ACTIONS), max_size=2)))
                        for _ in transitions)
    safe_motor = draw(st.sampled_from([None, None, "Stop", "Slow"]))
    exclusive = draw(st.integers(0, 4)) == 0
    # Drawn last, so the draws before it make the machines they made before latching came.
    latched = tuple(name for name in bool_names if draw(st.integers(0, 2)) == 0)
    return MachineSpec(tick_ms, bools, enum_values, enum_encoding, random_values,
                       random_disabled, states, transitions, finals, number_default,
                       variable_initial=variable_initial, actions=actions,
                       mealy_initial=mealy_initial, transition_outputs=transition_outputs,
                       bool_encodings=bool_encodings, safe_motor=safe_motor,
                       exclusive_guards=exclusive, latched=latched)


def machine_texts(max_states: int = 4, mealy: bool | None = None, edges: bool = True, *,
                  variables: bool = False) -> st.SearchStrategy[str]:
    """YAML text of small random valid machines (``mealy``, ``edges`` and ``variables`` as
    :func:`machine_specs`)."""
    return machine_specs(max_states, mealy, edges, variables=variables).map(MachineSpec.yaml)


def machines(max_states: int = 4, mealy: bool | None = None, edges: bool = True, *,
             variables: bool = False) -> st.SearchStrategy[Machine]:
    """Small random valid machines, loaded through the real loader (``mealy``, ``edges`` and
    ``variables`` as :func:`machine_specs`)."""
    return machine_texts(max_states, mealy, edges, variables=variables).map(
        lambda text: load_machine_text(text, "<generated>"))
