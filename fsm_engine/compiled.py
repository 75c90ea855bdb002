"""The compiled tick: a machine turned once into per-state Python functions, cached per machine.

Every consumer of the tick — :class:`~fsm_engine.interpreter.Interpreter`, the pure
:func:`~fsm_engine.interpreter.step`, the real-time runner, replay and the simulation — runs
these functions, so there is one tick path. :mod:`fsm_engine.reference` is the slow, obvious
reading of ``docs/semantics.md`` they are proven equal to (``tests/test_compiled.py``).

The source is generated from the validated guard AST, never from user text: every name, value
and string a machine holds reaches the code as a constant bound in the function's namespace
(``_k0``, ``_k1``, …); only integers we produce (indices, ``after`` thresholds) and ``True`` /
``False`` are written into the source, by the one function :func:`_source_literal`.

Imports the model, the guard AST, evaluator and renderer, and the errors; never a provider,
the loader or the CLI.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, NoReturn

from .actions import VariableRangeError
from .errors import ProviderError
from .expr.ast import (
    After,
    BoolOp,
    Compare,
    Const,
    Edge,
    Expr,
    Guard,
    Name,
    Not,
    Order,
    after_thresholds,
    children,
    edge_names,
    referenced_names,
)
from .expr.evaluate import evaluate
from .expr.render import expression_code
from .model import (
    Machine,
    RandomSource,
    RawValue,
    Transition,
    Value,
    held_after,
    is_number_in,
)

__all__ = ["Action", "CompiledMachine", "Draw", "Rule", "compile_machine", "decode_error"]

Draw = Callable[[int], RawValue]
"""Draws random source number ``j`` (its position in ``machine.random_sources``) for this tick;
the caller caches it, so a source is drawn at most once per tick (S10)."""

Rule = Callable[[int, tuple[Value, ...], Draw, tuple[Value, ...], tuple[int, ...]], int | None]
"""A state's transitions as one function ``rule(time_in_state_ms, values, draw, previous,
memory)``: the position (in ``machine.transitions``) of the first transition whose guard holds,
or ``None`` (S5, S6). ``values`` are the logical input values in declared input order,
``previous`` those of the tick before (read only by ``rose()`` / ``fell()``, S30), ``memory``
the variables' values in declared order (S20)."""

Action = Callable[[tuple[int, ...], int], tuple[int, ...]]
"""A transition's actions as one function ``act(memory, tick)``: the variables' values after
them, in declared order (S21); raises :class:`~fsm_engine.actions.VariableRangeError` (S22)."""

# Deeper guards (only hand-built ASTs: parsed guards stop at 32) would hit Python's nesting
# limits in generated source; they are decided by the guard evaluator instead.
_MAX_INLINE_DEPTH = 48
_CACHE_SIZE = 64
_AFTER_CACHE_SIZE = 4096


@dataclass(frozen=True, slots=True)
class CompiledMachine:
    """One machine, ready to tick.

    Attributes:
        state_names: state names in declared order; a state is its index here.
        state_index: state name -> index.
        rules: per state index, its :data:`Rule`, or ``None`` for a state with no transitions.
        targets: per transition position, the index of its target state.
        outputs: per state index, its Moore outputs (empty in a Mealy machine).
        mealy: the machine's outputs are products of its transitions (S25).
        start_outputs: the outputs at tick 0 (S2, S26).
        sets: per transition position, the outputs it sets (Mealy; empty for Moore).
        full_sets: per transition position, the outputs after it when it sets every output
            (the same whatever was held), else ``None``.
        final: per state index, whether it is a final state (S16).
        input_names: input names in declared order (the order of ``values``).
        decoders: per input name, ``{(type(raw), raw): logical value}``.
        sources: the random sources in declared order (``j`` of :data:`Draw`).
        domains: per random source, ``{(type(value), value)}`` of its declared values.
        default_raw: every input at its declared default.
        default_values: the decoded ``default_raw``.
        same_answer: whether an answer is exactly the copy of a complete earlier one
            (generated; ``False``, or an exception, when it cannot tell quickly: callers take
            an exception for ``False``).
        thresholds: per state index, the distinct ``after`` thresholds (ms, ascending) of its
            guards, or ``None`` if a guard reads a random source. With the same inputs, the
            state's rule gives the same answer until time in state reaches the next one.
        last_step: one slot for the pure ``step()``: the raw inputs it last returned in a
            snapshot (a read-only view nothing else can change) and their values.
        threshold_ticks: per state index, its guards' ``after`` thresholds in ticks in state
            (random sources or not): each the first whole number of ticks whose time reaches
            the threshold, distinct, ascending. A rule evaluation that drew nothing gives the
            same answer, drawing nothing, until the next one (with the same inputs).
        decode_known: the common case of :meth:`decode`, generated: raises ``KeyError`` or
            ``TypeError`` for anything it does not decode.
        edges: per state index, whether a guard of the state reads ``rose()`` / ``fell()``:
            its rule's answer can change at the tick after the inputs changed, with the same
            inputs (S31).
        has_edges: whether any guard of the machine reads ``rose()`` / ``fell()``.
        entry_wait: per state index, the ticks in state from which a rule that says no at
            one tick in state (drawing nothing) may say otherwise: its first ``after``
            threshold past one tick, or ``None`` if none is.
        fires: per transition position, what firing it needs, in one tuple: the target's
            index, whether it is final, its rule, its ``entry_wait``, the transition, and the
            target's outputs (``None`` in a Mealy machine: see :meth:`outputs_after`).
        pulled_step: the :class:`~fsm_engine.interpreter.Interpreter`'s ``step`` for a
            provider read on every tick, generated (see :meth:`_Generator.pulled_step`).
        variable_names: variable names in declared order (the order of ``memory``).
        initial_memory: every variable at its initial value.
        initial_variables: ``initial_memory`` as a read-only name -> value mapping.
        actions: per transition position, its :data:`Action`, or ``None`` if it has none.
    """

    machine: Machine
    state_names: tuple[str, ...]
    state_index: Mapping[str, int]
    rules: tuple[Rule | None, ...]
    targets: tuple[int, ...]
    outputs: tuple[Mapping[str, str], ...]
    final: tuple[bool, ...]
    input_names: tuple[str, ...]
    decoders: Mapping[str, Mapping[tuple[type, RawValue], Value]]
    sources: tuple[RandomSource, ...]
    domains: tuple[frozenset[tuple[type, RawValue]], ...]
    default_raw: Mapping[str, RawValue]
    default_values: tuple[Value, ...]
    same_answer: Callable[[object, dict[str, RawValue]], bool]
    thresholds: tuple[tuple[int, ...] | None, ...]
    last_step: list[tuple[Mapping[str, RawValue], tuple[Value, ...]] | None]
    threshold_ticks: tuple[tuple[int, ...], ...]
    decode_known: Callable[[Mapping[str, RawValue], object],
                           tuple[dict[str, RawValue], tuple[Value, ...]]]
    variable_names: tuple[str, ...]
    initial_memory: tuple[int, ...]
    initial_variables: Mapping[str, int]
    actions: tuple[Action | None, ...]

    def variables_of(self, memory: tuple[int, ...]) -> Mapping[str, int]:
        """``memory`` as a read-only name -> value mapping, for a snapshot."""
        return MappingProxyType(dict(zip(self.variable_names, memory, strict=True)))

    def memory_of(self, variables: Mapping[str, int]) -> tuple[int, ...]:
        """A snapshot's ``variables`` as ``memory``, in declared order."""
        return tuple(variables[name] for name in self.variable_names)
    mealy: bool
    start_outputs: Mapping[str, str]
    sets: tuple[Mapping[str, str], ...]
    full_sets: tuple[Mapping[str, str] | None, ...]
    after_cache: dict[tuple[int, tuple[str, ...]], Mapping[str, str]]
    edges: tuple[bool, ...] = ()
    has_edges: bool = False
    pulled_step: Callable[[Any], Transition | None] | None = None
    entry_wait: tuple[int | None, ...] = ()
    fires: tuple[tuple[int, bool, Rule | None, int | None, Transition,
                       Mapping[str, str] | None], ...] = ()

    def outputs_after(self, position: int, held: Mapping[str, str]) -> Mapping[str, str]:
        """The outputs once transition ``position`` has fired with ``held`` before (S7, S27).

        A Mealy machine's results are interned: the same held outputs come back as the same
        read-only mapping, so a run hands out only as many mappings as it meets combinations.
        """
        if not self.mealy:
            return self.outputs[self.targets[position]]
        full = self.full_sets[position]
        if full is not None:  # it sets every output: nothing held matters
            return full
        key = (position, tuple(held.values()))
        found = self.after_cache.get(key)
        if found is None:
            found = held_after(held, self.sets[position])
            if len(self.after_cache) >= _AFTER_CACHE_SIZE:
                self.after_cache.clear()
            self.after_cache[key] = found
        return found

    def decode(
        self, previous: Mapping[str, RawValue], got: object, tick: int
    ) -> tuple[dict[str, RawValue], tuple[Value, ...]]:
        """``previous`` updated by the provider's answer ``got``, and its logical values (S4).

        The raw values come back as a new dict that nothing else holds: the caller hands out
        read-only views of it.

        Raises:
            ProviderError: ``got`` is not a mapping, names an unknown input, or holds a value
                outside an input's raw domain (an unhashable value included).
        """
        if type(got) is dict or type(got) is MappingProxyType:
            # The common case, in generated code. Anything unusual (an unknown or missing name,
            # a value outside a domain or unhashable) falls through to the loop below, which
            # also names the problem.
            try:
                return self.decode_known(previous, got)
            except Exception:  # noqa: S110 - any surprise: the loop below names it
                pass
        try:
            items = list(got.items())  # type: ignore[attr-defined]
        except Exception as exc:
            raise ProviderError(
                f"returned {got!r}, not a mapping of input names to raw values",
                provider="inputs",
                tick=tick,
            ) from exc
        raw = dict(previous)
        decoders = self.decoders
        for name, value in items:
            decoder = decoders.get(name) if isinstance(name, str) else None
            try:
                known = decoder is not None and (type(value), value) in decoder
            except Exception as exc:  # unhashable ([1], a dict), or an == that raises: no domain
                raise decode_error(self, name, value, tick) from exc
            if not known:
                raise decode_error(self, name, value, tick)
            raw[name] = value
        values = tuple(
            decoders[name][(type(raw[name]), raw[name])] for name in self.input_names
        )
        return raw, values

    def checked_draw(self, j: int, value: object, tick: int) -> RawValue:
        """``value`` if it is one of source ``j``'s declared values (S11), else ProviderError."""
        source = self.sources[j]
        try:
            known = (type(value), value) in self.domains[j]
        except Exception:  # unhashable, or an == that raises: in no domain
            known = False
        if not known:
            raise ProviderError(
                f"drew {value!r} for {source.name}, which is not one of {list(source.values)!r}",
                provider="random",
                tick=tick,
            )
        return value  # type: ignore[return-value]


def decode_error(
    compiled: CompiledMachine, name: object, value: object, tick: int
) -> ProviderError:
    """The ProviderError for an unknown input ``name`` or a ``value`` outside its raw domain."""
    decoder = compiled.decoders.get(name) if isinstance(name, str) else None
    if decoder is None:
        known = ", ".join(compiled.input_names) or "none"
        return ProviderError(
            f"returned unknown input {name!r}; inputs: {known}", provider="inputs", tick=tick
        )
    if isinstance(decoder, NumberDomain):
        item = compiled.machine.input(name)  # type: ignore[arg-type]
        unit = f" {item.unit}" if item.unit else ""
        return ProviderError(
            f"returned {value!r} for {name}, which is not a number in its range "
            f"[{decoder.low!r}, {decoder.high!r}]{unit} (S17)",
            provider="inputs",
            tick=tick,
        )
    domain = ", ".join(repr(r[1]) for r in decoder)
    return ProviderError(
        f"returned {value!r} for {name}, outside its raw values ({domain})",
        provider="inputs",
        tick=tick,
    )


class NumberDomain(Mapping[tuple[type, RawValue], Value]):
    """A number input's decoder: ``(type(raw), raw)`` is in it when ``raw`` is an int or a
    float (not a bool) within ``[low, high]``, and decodes to ``raw`` itself (S17).

    A mapping like the other inputs' ``{(type, raw): value}`` dicts, so one decode path serves
    every input type; it cannot be iterated (the domain is not finite).
    """

    __slots__ = ("high", "low")

    def __init__(self, low: int | float, high: int | float) -> None:
        self.low, self.high = low, high

    def __contains__(self, key: object) -> bool:
        return (type(key) is tuple and len(key) == 2
                and is_number_in(key[1], self.low, self.high))

    def __getitem__(self, key: tuple[type, RawValue]) -> Value:
        if key in self:
            return key[1]
        raise KeyError(key)

    def __iter__(self) -> Iterator[tuple[type, RawValue]]:
        return iter(())

    def __len__(self) -> int:
        return 0


_Decoder = Mapping[tuple[type, RawValue], Value]

_ORDER_SOURCE = {"<": "<", "<=": "<=", ">": ">", ">=": ">="}

_lock = threading.Lock()
_cache: dict[Machine, CompiledMachine] = {}
_last: list[tuple[Machine, CompiledMachine] | None] = [None]


def compile_machine(machine: Machine) -> CompiledMachine:
    """The machine's compiled tick, built on first use and cached by machine (thread-safe).

    Equal machines share one entry: compiled code depends only on what ``==`` compares. The
    cache holds the last 64 machines compiled.
    """
    last = _last[0]
    if last is not None and last[0] is machine:
        # The machine of the call before (the pure step() calls this every tick): no hash.
        return last[1]
    entry = _cache.get(machine)  # one dict lookup: atomic, so safe beside a writer
    if entry is None:
        with _lock:  # every change to the cache, and each compilation, under the lock
            entry = _cache.get(machine)
            if entry is None:
                entry = _build(machine)
                if len(_cache) >= _CACHE_SIZE:
                    del _cache[next(iter(_cache))]
                _cache[machine] = entry
    _last[0] = (machine, entry)  # one slot, replaced whole: thread-safe
    return entry


def _build(machine: Machine) -> CompiledMachine:
    state_names = tuple(state.name for state in machine.states)
    state_index = {name: i for i, name in enumerate(state_names)}
    position = {id(t): i for i, t in enumerate(machine.transitions)}
    # Plain dicts: they are read on every change of the inputs, and nothing hands them out.
    decoders: dict[str, Mapping[tuple[type, RawValue], Value]] = {
        item.name: (NumberDomain(*item.range) if item.range is not None
                    else {(type(raw), raw): value for raw, value in item.encoding})
        for item in machine.inputs
    }
    generator = _Generator(machine)
    rules = tuple(
        generator.rule([(position[id(t)], t) for t in machine.transitions_from(name)], i)
        for i, name in enumerate(state_names)
    )
    default_raw = MappingProxyType({item.name: item.default for item in machine.inputs})
    decode_known = generator.decoder(machine, decoders)
    same_answer = generator.same_answer(machine)
    pulled_step = generator.pulled_step(machine, decode_known)
    thresholds = tuple(_thresholds(machine.transitions_from(name), generator.random_names)
                       for name in state_names)
    edges = tuple(any(edge_names(t.guard) for t in machine.transitions_from(name))
                  for name in state_names)
    threshold_ticks = tuple(
        tuple(sorted({-(-ms // machine.tick_ms) for t in machine.transitions_from(name)
                      for ms in after_thresholds(t.guard)}))
        for name in state_names)
    entry_wait = tuple(next((t for t in ticks if t > 1), None) for ticks in threshold_ticks)
    targets = tuple(state_index[t.target] for t in machine.transitions)
    states = machine.states
    initial_memory = tuple(item.initial for item in machine.variables)
    actions = tuple(generator.actions(machine, transition) if transition.actions else None
                    for transition in machine.transitions)
    return CompiledMachine(
        machine=machine,
        state_names=state_names,
        state_index=MappingProxyType(state_index),
        rules=rules,
        targets=targets,
        outputs=tuple(state.outputs for state in machine.states),
        final=tuple(state.final for state in machine.states),
        input_names=tuple(item.name for item in machine.inputs),
        decoders=MappingProxyType(decoders),
        sources=machine.random_sources,
        domains=tuple(
            frozenset((type(value), value) for value in source.values)
            for source in machine.random_sources
        ),
        default_raw=default_raw,
        decode_known=decode_known,
        same_answer=same_answer,
        pulled_step=pulled_step,
        default_values=decode_known(default_raw, {})[1],
        thresholds=thresholds,
        last_step=[None],
        threshold_ticks=threshold_ticks,
        edges=edges,
        has_edges=any(edges),
        entry_wait=entry_wait,
        fires=tuple((target, states[target].final, rules[target], entry_wait[target], transition,
                     None if machine.is_mealy else states[target].outputs)
                    for target, transition in zip(targets, machine.transitions, strict=True)),
        variable_names=tuple(item.name for item in machine.variables),
        initial_memory=initial_memory,
        initial_variables=MappingProxyType(
            {item.name: item.initial for item in machine.variables}),
        actions=actions,
        mealy=machine.is_mealy,
        start_outputs=machine.start_outputs,
        sets=tuple(t.outputs for t in machine.transitions),
        full_sets=tuple(t.outputs if len(t.outputs) == len(machine.outputs) else None
                        for t in machine.transitions),
        after_cache={},
    )


def _thresholds(transitions: tuple[Transition, ...],
                random_names: frozenset[str]) -> tuple[int, ...] | None:
    found: set[int] = set()
    for transition in transitions:
        if random_names.intersection(referenced_names(transition.guard)):
            return None
        found.update(after_thresholds(transition.guard))
    return tuple(sorted(found))


def _outside(raw: object) -> NoReturn:
    """A generated decoder's refusal of a reading outside a number input's range."""
    raise KeyError(raw)


def _source_literal(value: object) -> str | None:
    """The one escape into generated source: exact ints and bools only; anything else is None.

    ``type(...) is`` rather than isinstance: an int subclass could carry its own ``repr``.
    """
    if type(value) is bool:
        return "True" if value else "False"
    if type(value) is int:
        return repr(value)
    return None


class _Generator:
    """Writes each state's rule as Python source over constants; compiles it with no builtins."""

    def __init__(self, machine: Machine) -> None:
        self.input_index = {item.name: i for i, item in enumerate(machine.inputs)}
        self.source_index = {s.name: j for j, s in enumerate(machine.random_sources)}
        self.random_names = frozenset(self.source_index)
        self.variable_index = {item.name: k for k, item in enumerate(machine.variables)}

    def rule(self, transitions: list[tuple[int, Transition]], state: int) -> Rule | None:
        if not transitions:
            return None
        self.constants: dict[str, object] = {}
        lines = ["def rule(t, v, d, p, m):"]
        for position, transition in transitions:
            lines.append(f"    if {self.guard(transition.guard)}:")
            lines.append(f"        return {position}")
        lines.append("    return None")
        return self.function(lines, f"state #{state}")

    def actions(self, machine: Machine, transition: Transition) -> Action:
        """``act(m, tick)``: each assignment in order on locals ``m0``, ``m1``, …, its range
        checked before it is stored (S21, S22); the new memory as a tuple."""
        self.constants = {"_range_error": VariableRangeError, "_transition": transition}
        count = len(machine.variables)
        lines = ["def act(m, tick):"]
        if count:
            lines.append(f"    ({''.join(f'm{k}, ' for k in range(count))}) = m")
        for position, action in enumerate(transition.actions):
            k = self.variable_index[action.target]
            low, high = machine.variables[k].range
            lines += [f"    x = {self.arithmetic(action.value)}",
                      f"    if x < {self.constant(low)} or x > {self.constant(high)}:",
                      f"        raise _range_error(tick, _transition, {self.constant(position)}, "
                      f"x, {self.constant(low)}, {self.constant(high)})",
                      f"    m{k} = x"]
        lines.append(f"    return ({''.join(f'm{k}, ' for k in range(count))})")
        act: Action = self.function(lines, f"actions of transition #{transition.index}")
        return act

    def arithmetic(self, node: Expr) -> str:
        """An action's expression over the locals ``m0``, ``m1``, … (Python ints: exact)."""
        variable_index = self.variable_index
        return expression_code(node, lambda name: f"m{variable_index[name]}", self.constant)

    def decoder(self, machine: Machine,
                decoders: Mapping[str, _Decoder]) -> Callable[..., Any]:
        """``decode_known(previous, got)``: merge, check every input is there, decode each.

        An answer with as many names as there are inputs is read name by name into a new
        dict (when one is missing, it names something else: ``KeyError``); any other is
        merged into a copy of ``previous`` (``copy()``: a read-only view copies its dict in
        C, where ``dict(view)`` goes key by key, several times slower).
        """
        self.constants = {"_len": len, "_type": type, "_KeyError": KeyError, "_int": int,
                          "_float": float, "_outside": _outside}
        count = len(machine.inputs)
        names = [self.constant(item.name) for item in machine.inputs]
        lines = ["def decode_known(previous, got):", f"    if _len(got) == {count}:"]
        lines += [f"        r{i} = got[{name}]" for i, name in enumerate(names)]
        lines.append("        raw = {" + "".join(f"{name}: r{i}, " for i, name in enumerate(names))
                     + "}")
        lines += ["    else:", "        raw = previous.copy()", "        raw.update(got)",
                  f"        if _len(raw) != {count}:", "            raise _KeyError(raw)"]
        lines += [f"        r{i} = raw[{name}]" for i, name in enumerate(names)]
        values = [self.decoded(f"r{i}", decoders[item.name])
                  for i, item in enumerate(machine.inputs)]
        lines.append(f"    return raw, ({''.join(v + ', ' for v in values)})")
        return self.function(lines, "decoder")

    def decoded(self, raw: str, decoder: _Decoder) -> str:
        """The expression decoding the local ``raw`` with ``decoder``; ``KeyError`` for a value
        outside its domain. A number input's range check is written out (S17, as
        :class:`NumberDomain` checks it): a new reading on every tick is a sonar's common case,
        and the mapping's lookup costs three calls."""
        if isinstance(decoder, NumberDomain):
            low, high = self.constant(decoder.low), self.constant(decoder.high)
            return (f"({raw} if (_type({raw}) is _int or _type({raw}) is _float) "
                    f"and {low} <= {raw} <= {high} else _outside({raw}))")
        return f"{self.constant(decoder)}[(_type({raw}), {raw})]"

    def same_answer(self, machine: Machine) -> Callable[[object, dict[str, RawValue]], bool]:
        """``same_answer(got, last)``: ``got`` is exactly ``last``, a copy of an answer that
        named every input: equal, and each value the very same object (so ``True`` is never
        taken for ``1``). ``False`` or an exception for anything else, a partial ``last``
        included."""
        self.constants = {"_len": len}
        count = len(machine.inputs)
        # ``got`` names exactly the inputs (as many keys, and every input found; a missing one
        # raises KeyError, which the caller takes for "not the same"), and each value is the
        # very object ``last`` holds: so they are equal, without a dict comparison. A partial
        # ``last`` lacks an input: KeyError again.
        checks = "".join(f" and got[{self.constant(item.name)}] is last[{self.constant(item.name)}]"
                         for item in machine.inputs)
        lines = ["def same_answer(got, last):",
                 f"    return _len(got) == {count}{checks}"]
        return self.function(lines, "comparison")

    def pulled_step(self, machine: Machine, decode_known: Callable[..., Any]
                    ) -> Callable[[Any], Transition | None]:
        """``step(interpreter)`` for a provider read on every tick: read, check, decode.

        The common ticks of a plain callable in one function. Read the provider; an answer
        that is a dict naming every input, each value the very object of the answer decoded
        last, is the same answer (S4: decoded only on change): if no guard of the state can
        change its result yet, the tick is counted and that is all, else the rule runs
        (``_evaluate``). A new such answer is decoded here, to be committed with the tick.
        Anything else — a partial answer, not a dict, a value outside its domain, a provider
        whose rows are decoded once each — goes on in the interpreter's ``_pulled_answer``,
        which also names what is wrong. Reads and writes the interpreter's own fields, by
        name: ``_tick``, ``_state``, ``_read``, ``_last``, ``_next_eval``, ``_raw``,
        ``_incoming``, ``_trust_identity``.
        """
        self.constants = {"_dict": dict, "_len": len, "_Exception": Exception,
                          "_final": tuple(state.final for state in machine.states),
                          "_decode": decode_known, "_view": MappingProxyType}
        checks = " and ".join(f"got[{self.constant(item.name)}] is last[{self.constant(item.name)}]"
                              for item in machine.inputs) or "True"
        lines = [
            "def step(self):",
            "    tick = self._tick + 1",
            "    if _final[self._state]:",
            "        return self._step_pulled()",  # raises: the run has ended (S16)
            "    try:",
            f"        got = self._read(tick * {self.constant(machine.tick_ms)})",
            "    except _Exception as exc:",
            "        return self._read_failed(exc, tick)",
            f"    if got.__class__ is _dict and _len(got) == {len(machine.inputs)}:",
            "        try:",
            "            last = self._last",
            f"            same = {checks}",
            "        except _Exception:",  # another name, or no complete answer before
            "            same = False",
            "        if same:",
            "            if tick < self._next_eval:",
            "                self._tick = tick",
            "                return None",
            "            return self._evaluate(tick, tick + 1)",
            "        if not self._trust_identity:",  # S4: a new answer, decoded on change
            "            try:",
            "                raw, values = _decode(self._raw, got)",
            "            except _Exception:",  # the full decode (in _take) names the problem
            "                raw = None",
            "            if raw is not None:",
            # The merged row is the copy to compare the next answer with: it names every input.
            "                self._incoming = (_view(raw), values, raw)",
            "                return self._evaluate(tick, tick + 1)",
            "    return self._pulled_answer(got, tick)",  # partial, not a dict, or refused
        ]
        return self.function(lines, "pulled step")

    def function(self, lines: list[str], what: str) -> Callable[..., Any]:
        """Compile the generated ``lines`` (one function) over the constants collected."""
        # No builtins: the generated code can reach nothing but its own constants.
        namespace: dict[str, object] = {"__builtins__": {}, **self.constants}
        code = compile("\n".join(lines) + "\n", f"<fsm-engine {what}>", "exec")
        exec(code, namespace)  # noqa: S102 - source built from the AST and our own indices only
        function: Callable[..., Any] = namespace[lines[0][4:lines[0].index("(")]]  # type: ignore[assignment]
        return function

    def constant(self, value: object) -> str:
        literal = _source_literal(value)
        if literal is not None:
            return literal
        name = f"_k{len(self.constants)}"
        self.constants[name] = value
        return name

    def read(self, name: str) -> str:
        if name in self.random_names:
            return f"d({self.source_index[name]})"
        if name in self.variable_index:
            return f"m[{self.variable_index[name]}]"
        return f"v[{self.input_index[name]}]"

    def guard(self, node: Guard) -> str:
        if _depth(node) > _MAX_INLINE_DEPTH:
            return self.evaluated(node)
        return self.expression(node)

    def expression(self, node: Guard) -> str:
        if isinstance(node, After):
            return f"t >= {self.constant(node.ms)}"
        if isinstance(node, Const):
            return "True" if node.value else "False"
        if isinstance(node, Name):
            return f"{self.read(node.name)} is True"
        if isinstance(node, Compare):
            return self.compare(node)
        if isinstance(node, Order):  # a number input: always an int or a finite float (S17)
            # The operator through a fixed table: a hand-built node's text never reaches source.
            operator = _ORDER_SOURCE[node.op]
            return f"{self.read(node.name)} {operator} {self.constant(node.value)}"
        if isinstance(node, Edge):  # a bool input: its values are the True / False objects
            i = self.input_index[node.name]
            now, before = ("True", "False") if node.op == "rose" else ("False", "True")
            return f"(v[{i}] is {now} and p[{i}] is {before})"
        if isinstance(node, Not):
            return f"not ({self.expression(node.operand)})"
        if isinstance(node, BoolOp):
            if not node.operands:
                return "True" if node.op == "and" else "False"
            return "(" + f" {node.op} ".join(f"({self.expression(o)})" for o in node.operands) + ")"
        raise TypeError(f"not a guard node: {node!r}")

    def compare(self, node: Compare) -> str:
        """``same_value`` of :mod:`fsm_engine.expr.evaluate`, unrolled on the value's type."""
        read, value = self.read(node.name), node.value
        if isinstance(value, bool):
            test = f"{read} is {self.constant(value)}"
        elif isinstance(value, int):
            # A bool never equals an int (1 != true), whatever Python's 1 == True says.
            self.constants.setdefault("_bool", bool)
            test = f"((_x := {read}) == {self.constant(value)} and _x.__class__ is not _bool)"
        else:
            test = f"{read} == {self.constant(value)}"
        return test if node.op == "==" else f"not ({test})"

    def evaluated(self, node: Guard) -> str:
        """A guard too deep to inline: the guard evaluator over a view of ``t``, ``v``, ``d``."""
        input_index, source_index = self.input_index, self.source_index
        random_names, variable_index = self.random_names, self.variable_index

        def decide(t: int, v: tuple[Value, ...], d: Draw, p: tuple[Value, ...],
                   m: tuple[int, ...]) -> bool:
            values: dict[str, Value] = {name: v[i] for name, i in input_index.items()}
            values.update({name: m[k] for name, k in variable_index.items()})
            view = _View(t, values, lambda name: d(source_index[name]),
                         {name: p[i] for name, i in input_index.items()})
            return evaluate(node, view, random_names)

        return f"{self.constant(decide)}(t, v, d, p, m)"


class _View:
    """A guard's view of one tick, for guards decided by the evaluator."""

    __slots__ = ("_draw", "inputs", "previous", "time_in_state_ms")

    def __init__(
        self, t: int, inputs: Mapping[str, Value], draw: Callable[[str], RawValue],
        previous: Mapping[str, Value],
    ) -> None:
        self.time_in_state_ms = t
        self.inputs = inputs
        self.previous = previous
        self._draw = draw

    def draw(self, name: str) -> RawValue:
        return self._draw(name)


def _depth(guard: Guard) -> int:
    deepest, stack = 0, [(guard, 0)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in children(node))
    return deepest
