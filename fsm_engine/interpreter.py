"""The tick: the :class:`Interpreter`, the pure :func:`step`, both running the compiled tick.

The semantics are those of ``docs/semantics.md``, clause by clause; the tick itself is compiled
once per machine (:mod:`fsm_engine.compiled`). The interpreter pulls inputs from its provider
(:meth:`Interpreter.step`) or is handed them (:meth:`Interpreter.step_with`, for the real-time
runner, replay and the simulation). Imports the model, the compiled tick and the provider
Protocols; never the loader, the CLI or an exporter.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Callable, Iterator, Mapping
from operator import is_
from types import MappingProxyType

from .compiled import CompiledMachine, compile_machine
from .errors import ProviderError, RunError
from .model import Machine, RandomSource, RawValue, Transition, Value
from .providers.base import (
    Clock,
    InputsLike,
    RandomLike,
    as_clock,
    as_input_provider,
    as_random_provider,
)
from .snapshot import Snapshot, TickInputs, make_snapshot

__all__ = ["Interpreter", "Snapshot", "TickInputs", "initial_snapshot", "step"]

_EMPTY: Mapping[str, RawValue] = MappingProxyType({})
_NOTHING_READ = object()
_MEMO_SIZE = 256
_NEVER = 1 << 62
"""A tick number no run reaches: "read again at tick _NEVER" is "the answer holds for ever"."""



_Incoming = tuple[Mapping[str, RawValue], tuple[Value, ...], object]
"""A decoded answer: its raw values, its logical values, and what to compare the next with."""


def initial_snapshot(machine: Machine) -> Snapshot:
    """Tick 0: the initial state, time in state 0, its outputs (a Mealy machine's initial
    outputs, S26), inputs at their defaults."""
    compiled = compile_machine(machine)
    index = compiled.state_index[machine.initial]
    return Snapshot(0, 0, machine.initial, 0, compiled.start_outputs,
                    compiled.default_raw, _EMPTY, None, compiled.final[index],
                    compiled.initial_variables)


def _ended(compiled: CompiledMachine, state: int) -> RunError:
    return RunError(f"the run has ended: state {compiled.state_names[state]!r} is final")


class _TickDraws:
    """Draws for one tick of the pure :func:`step`: each source at most once (S10, S11)."""

    __slots__ = ("compiled", "draw", "drawn", "tick")

    def __init__(self, compiled: CompiledMachine, draw: Callable[[RandomSource], RawValue],
                 tick: int) -> None:
        self.compiled, self.draw, self.tick = compiled, draw, tick
        self.drawn: dict[str, RawValue] = {}

    def __call__(self, j: int) -> RawValue:
        source = self.compiled.sources[j]
        drawn = self.drawn
        if source.name in drawn:
            return drawn[source.name]
        value = _draw_checked(self.compiled, j, self.draw, self.tick)
        drawn[source.name] = value
        return value


def _draw_checked(compiled: CompiledMachine, j: int, draw: Callable[[RandomSource], RawValue],
                  tick: int) -> RawValue:
    source = compiled.sources[j]
    try:
        value = draw(source)
    except Exception as exc:
        raise ProviderError(f"drawing {source.name} raised {exc!r}", provider="random",
                            tick=tick) from exc
    return compiled.checked_draw(j, value, tick)


def step(machine: Machine, snapshot: Snapshot, tick_inputs: TickInputs) -> Snapshot:
    """The snapshot one tick after ``snapshot``; does nothing else.

    Runs the same compiled tick as :class:`Interpreter`.

    Raises:
        ProviderError: ``tick_inputs`` holds an unknown input or a raw value outside its domain,
            or drawing a random value failed.
        RunError: ``snapshot`` is in a final state: the run has ended (S16).
        VariableRangeError: the transition's action would leave a variable's range (S22).
    """
    compiled = compile_machine(machine)
    state = compiled.state_index[snapshot.state]
    if compiled.final[state]:
        raise _ended(compiled, state)
    tick = snapshot.tick + 1
    previous, got = snapshot.raw_inputs, tick_inputs.raw
    last = compiled.last_step[0]  # one (raw inputs, values) this function made, or None
    try:
        same = last is not None and last[0] is previous and compiled.same_answer(
            got, previous)  # type: ignore[arg-type]
    except Exception:  # an unknown name, or not a mapping: the decode names the problem
        same = False
    if same:
        raw_inputs, values = previous, last[1]  # type: ignore[index]  # the snapshot before's
    else:
        raw, values = compiled.decode(previous, got, tick)
        raw_inputs = MappingProxyType(raw)
        compiled.last_step[0] = (raw_inputs, values)  # one slot, replaced whole: thread-safe
    time_in_state = snapshot.time_in_state_ms + machine.tick_ms
    rule = compiled.rules[state]
    draws = None
    position = None
    variables = snapshot.variables
    memory = compiled.memory_of(variables) if compiled.variable_names else ()
    if rule is not None:
        # A state whose guards read no random source needs no draws for the tick.
        draws = None if compiled.thresholds[state] is not None else _TickDraws(
            compiled, tick_inputs.draw, tick)
        position = rule(time_in_state, values, _no_draw if draws is None else draws, memory)
    fired = None
    outputs = snapshot.outputs
    if position is not None:
        fired = machine.transitions[position]
        act = compiled.actions[position]
        if act is not None:  # S21, after the guard was decided (S20); S22 raises
            variables = compiled.variables_of(act(memory, tick))
        state, time_in_state = compiled.targets[position], 0
        outputs = compiled.outputs_after(position, outputs)
    elif not compiled.mealy:
        outputs = compiled.outputs[state]
    return make_snapshot(tick, tick * machine.tick_ms, compiled.state_names[state],
                         time_in_state, outputs, raw_inputs,
                         MappingProxyType(draws.drawn) if draws is not None and draws.drawn
                         else _EMPTY, fired, compiled.final[state], variables)


def _no_draw(j: int) -> RawValue:
    raise AssertionError("unreachable: this state's guards read no random source")


class Interpreter:
    """Runs a machine tick by tick against its providers.

    Args:
        machine: the machine to run.
        inputs: raw sensor values: an :class:`~fsm_engine.providers.InputProvider`, a mapping of
            constant raw values, a callable ``f(time_ms) -> mapping``, or ``None`` for the
            declared defaults.
        rng: random values: a :class:`~fsm_engine.providers.RandomProvider`, a callable
            ``f(source) -> value``, or ``None`` for the RNG disabled (declared values).
        clock: paces :meth:`run`; a :class:`~fsm_engine.providers.VirtualClock` by default.
    """

    def __init__(
        self,
        machine: Machine,
        *,
        inputs: InputsLike = None,
        rng: RandomLike = None,
        clock: Clock | None = None,
    ) -> None:
        self.machine = machine
        self._inputs = as_input_provider(inputs)
        self._read = self._inputs.read
        # The optional hold protocol: a provider that can say how long its answer holds is not
        # called again until then.
        self._read_held = getattr(self._inputs, "read_held", None)
        self._trust_identity = getattr(self._inputs, "returns_immutable_rows", False) is True
        self._rng_draw = as_random_provider(rng).draw
        self._tick_draw: Callable[[RandomSource], RawValue] = self._rng_draw
        self.clock: Clock = as_clock(clock)
        compiled = self._compiled = compile_machine(machine)
        self._rules = compiled.rules
        self._state_names = compiled.state_names
        self._targets = compiled.targets
        self._mealy = compiled.mealy
        self._held = compiled.start_outputs  # the outputs now (S7, S27)
        self._final = compiled.final
        self._transitions = machine.transitions
        self._sources = compiled.sources
        self._domains = compiled.domains
        self._period = machine.tick_ms
        # Bound once: the compiled rules receive it every tick.
        self._draw: Callable[[int], RawValue] = self._draw_source
        self._tick = 0
        self._state = compiled.state_index[machine.initial]
        self._entry = 0  # the tick the current state was entered: time in state is derived
        # What fired and what was drawn are stamped with their tick instead of being cleared
        # on every tick that has neither.
        self._fired: Transition | None = None
        self._fired_tick = -1
        self._drawn: dict[str, RawValue] = {}
        self._drawn_tick = -1
        self._drawing: dict[str, RawValue] = {}  # draws of the tick being computed
        self._drawing_tick = -1
        self._raw: Mapping[str, RawValue] = compiled.default_raw
        self._values = compiled.default_values
        self._actions = compiled.actions
        self._memory = compiled.initial_memory  # the variables' values (S19), declared order
        self._variables = compiled.initial_variables
        self._thresholds = compiled.threshold_ticks
        self._next_read = 1  # the first tick at which the provider is read again
        self._next_eval = 1  # the first tick at which the current state's rule runs again
        self._quiet_until = 1  # min(_next_read, _next_eval)
        # The answer last decoded, to compare the next one with: a copy of it, or the answer
        # itself from a provider whose rows are immutable. A sentinel, not None, at first: a
        # provider that returns None must be decoded, and refused.
        self._last: object = _NOTHING_READ
        # An answer decoded during the tick being computed, committed only if the tick is.
        self._incoming: _Incoming | None = None
        self._memo: dict[int, tuple[object, _Incoming]] = {}
        self._input_count = len(compiled.input_names)
        self._same_answer = compiled.same_answer
        if self._read_held is None and type(self).step is Interpreter.step:
            # A provider read on every tick skips step()'s first checks, which never pass for
            # it: one Python call less per tick. (A subclass's own step() is left alone.)
            self.step = self._step_pulled  # type: ignore[method-assign]
        self._decode_known = compiled.decode_known

    @property
    def tick(self) -> int:
        """The current tick number (0 before the first :meth:`step`)."""
        return self._tick

    @property
    def time_ms(self) -> int:
        """The current tick's time in milliseconds."""
        return self._tick * self._period

    @property
    def state(self) -> str:
        """The current state."""
        return self._compiled.state_names[self._state]

    @property
    def finished(self) -> bool:
        """The current state is final: the run has ended and stepping raises (S16)."""
        return self._final[self._state]

    @property
    def outputs(self) -> Mapping[str, str]:
        """The outputs now: the current state's (Moore), or those held (Mealy, S27)."""
        return self._held

    @property
    def time_in_state_ms(self) -> int:
        """Milliseconds spent in the current state (0 on the tick it was entered)."""
        return (self._tick - self._entry) * self._period

    @property
    def time_in_state(self) -> float:
        """Seconds spent in the current state."""
        return self.time_in_state_ms / 1000

    @property
    def raw_inputs(self) -> Mapping[str, RawValue]:
        """The raw input values read at the current tick."""
        return self._raw  # a read-only view

    @property
    def inputs(self) -> Mapping[str, Value]:
        """The logical input values at the current tick."""
        return MappingProxyType(dict(zip(self._compiled.input_names, self._values, strict=True)))

    @property
    def variables(self) -> Mapping[str, int]:
        """Every variable's value at the current tick (after its actions), by name."""
        return self._variables

    @property
    def draws(self) -> Mapping[str, RawValue]:
        """Random values drawn during the current tick."""
        if self._drawing_tick == self._tick:
            return MappingProxyType(self._drawing)
        return MappingProxyType(self._drawn) if self._drawn_tick == self._tick else _EMPTY

    @property
    def fired(self) -> Transition | None:
        """The transition that fired at the current tick, if any."""
        return self._fired if self._fired_tick == self._tick else None

    @property
    def snapshot(self) -> Snapshot:
        """The current tick as a :class:`Snapshot`."""
        tick, state = self._tick, self._state
        return make_snapshot(tick, tick * self._period, self._state_names[state],
                             (tick - self._entry) * self._period, self._held,
                             self._raw, self.draws if self._drawing_tick == tick
                             or self._drawn_tick == tick else _EMPTY,
                             self._fired if self._fired_tick == tick else None,
                             self._final[state], self._variables)

    def step(self) -> Transition | None:
        """Compute the next tick, reading the input provider; return the transition that fired.

        Raises:
            ProviderError: a provider raised or returned a value outside its domain. The
                interpreter is left at the previous tick.
            RunError: the current state is final: the run has ended (S16).
            VariableRangeError: an action would leave a variable's range (S22); the
                interpreter is left at the previous tick.
        """
        tick = self._tick + 1
        if tick < self._quiet_until:
            # The fast path, nearly every tick: the provider's answer still holds and no guard
            # of this state can change its result before then (see _evaluate).
            self._tick = tick
            return None
        if self._final[self._state]:
            # Never on the fast path: entering a state makes the next tick take this one.
            raise _ended(self._compiled, self._state)
        if self._read_held is None:
            return self._step_pulled()
        next_read = self._next_read
        if tick >= next_read:
            try:
                got, until_ms = self._read_held(tick * self._period)
            except Exception as exc:
                raise ProviderError(f"reading inputs raised {exc!r}", provider="inputs",
                                    tick=tick) from exc
            if until_ms is None:
                next_read = _NEVER
            else:  # the first tick at or after until_ms, and never this one again
                next_read = -(-until_ms // self._period)
                if next_read <= tick:
                    next_read = tick + 1
            if got is not self._last:
                # A provider that says how long its rows hold hands out a new row when they
                # change: no comparison, decode it.
                self._take(got, tick)
            elif not self._trust_identity:
                self._take(got, tick)  # the same object, but perhaps changed since
        return self._evaluate(tick, next_read)

    def _step_pulled(self) -> Transition | None:
        """:meth:`step` for a provider read on every tick (a plain callable, a sensor).

        Such an interpreter's ``step`` is this method itself (see ``__init__``): the checks
        :meth:`step` makes first never pass for it.
        """
        tick = self._tick + 1
        if self._final[self._state]:
            raise _ended(self._compiled, self._state)
        try:
            got = self._read(tick * self._period)
        except Exception as exc:
            raise ProviderError(f"reading inputs raised {exc!r}", provider="inputs",
                                tick=tick) from exc
        last = self._last
        if got is not last or not self._trust_identity:
            try:
                # Equal, and every value the very same object: exactly the answer decoded last
                # time (an equal value of another type, 1 for True, is decoded and refused).
                # The generated check first; it knows complete answers only.
                same = self._same_answer(got, last) or (  # type: ignore[arg-type]
                    got == last and all(map(is_, got.values(), last.values())))
            except Exception:  # not a mapping, or a strange one: the decode judges it
                same = False
            if not same:
                self._take(got, tick)
                return self._evaluate(tick, tick + 1)
        if tick < self._next_eval:
            # The quiet tick of _evaluate, without the call. _next_read and _quiet_until may
            # stay behind: this provider is read on every tick anyway.
            self._tick = tick
            return None
        return self._evaluate(tick, tick + 1)

    def step_with(self, raw: Mapping[str, RawValue],
                  draw: Callable[[RandomSource], RawValue] | None = None) -> Transition | None:
        """Compute the next tick from raw inputs handed in; return the transition that fired.

        The push-style entry for a caller that reads the world itself (the real-time runner,
        replay, the simulation): ``raw`` is what the input provider would have returned (inputs
        left out keep their value), ``draw`` draws random sources this tick (the interpreter's
        ``rng`` by default). The input provider is not read.

        Raises:
            ProviderError: as :meth:`step`; the interpreter is left at the previous tick.
            RunError: the current state is final: the run has ended (S16).
        """
        if self._final[self._state]:
            raise _ended(self._compiled, self._state)
        tick = self._tick + 1
        if not self._unchanged(raw, False):
            self._take(raw, tick, False)
        elif tick < self._next_eval:
            # The quiet tick of _evaluate, without the call; the provider is read at the
            # next pull, as a push may have changed what holds.
            self._tick = tick
            self._next_read = self._quiet_until = tick + 1
            return None
        if draw is None:
            # The provider is read at the next pull: a push may have changed what holds.
            return self._evaluate(tick, tick + 1)
        self._tick_draw = draw
        try:
            return self._evaluate(tick, tick + 1)
        finally:
            self._tick_draw = self._rng_draw

    def _evaluate(self, tick: int, next_read: int) -> Transition | None:
        """Run the current state's rule at ``tick`` unless its result cannot have changed, and
        commit the tick; nothing changes if it raises (S12)."""
        incoming = self._incoming
        if incoming is None and tick < self._next_eval:
            # Same inputs, and time in state has not reached the next `after` threshold of
            # this state's guards (which read no random source): the rule would say no again.
            self._tick, self._next_read = tick, next_read
            self._quiet_until = min(next_read, self._next_eval)
            return None
        rule = self._rules[self._state]
        position = None
        memory = self._memory
        if rule is not None:
            try:
                position = rule((tick - self._entry) * self._period,
                                self._values if incoming is None else incoming[1], self._draw,
                                memory)
                if position is not None:
                    act = self._actions[position]
                    if act is not None:  # S21: after the guard was decided; S22 raises
                        memory = act(memory, tick)
            except BaseException:
                self._refused()
                raise
        if memory is not self._memory:
            self._memory = memory
            self._variables = self._compiled.variables_of(memory)
        if incoming is not None:
            self._raw, self._values, self._last = incoming
            self._incoming = None
        self._tick, self._next_read = tick, next_read
        if position is None:
            # The first tick at which the rule, having said no, could say yes with the same
            # inputs: guards compare time in state only with the state's `after` thresholds,
            # so their results stay the same until it reaches the next one.
            thresholds = self._thresholds[self._state]
            if thresholds is None:  # its guards read a random source: each tick draws (S10)
                next_eval = tick + 1
            elif not thresholds:  # its guards never look at time
                next_eval = _NEVER
            else:
                entry = self._entry
                index = bisect_right(thresholds, tick - entry)
                next_eval = _NEVER if index == len(thresholds) else entry + thresholds[index]
            self._next_eval = next_eval
            self._quiet_until = next_read if next_read < next_eval else next_eval
            return None
        state = self._state = self._targets[position]
        self._entry = self._fired_tick = tick
        self._held = self._compiled.outputs_after(position, self._held) if self._mealy \
            else self._compiled.outputs[state]
        # A new state: its rule runs next tick, unless that can be decided now. With these
        # inputs, a rule that reads no random source says at time in state one tick what it
        # says until the state's next `after` threshold past it: one call of the rule here
        # instead of a tick through this method.
        next_eval = tick + 1
        thresholds = self._thresholds[state]
        if thresholds is not None and not self._final[state]:  # a final state's tick raises
            rule = self._rules[state]
            try:
                says = None if rule is None else rule(self._period, self._values, _no_draw,
                                                      memory)
            except Exception:  # the tick through this method decides it, and raises
                says = -1
            if says is None:
                index = bisect_right(thresholds, 1)
                next_eval = _NEVER if index == len(thresholds) else tick + thresholds[index]
        self._next_eval = next_eval
        self._quiet_until = next_read if next_read < next_eval else next_eval
        fired = self._fired = self._transitions[position]
        return fired

    def _unchanged(self, got: object, trusted: bool = True) -> bool:
        """Whether ``got`` is exactly the answer decoded last time (S4: decode on change)."""
        last = self._last
        if got is last and trusted and self._trust_identity:
            return True
        try:
            # Equal, and every value the very same object: exactly the same answer (an equal
            # value of another type, 1 for True, goes to the decode, which refuses it).
            return self._same_answer(got, last) or bool(  # type: ignore[arg-type]
                got == last and all(map(is_, got.values(), last.values())))  # type: ignore[attr-defined]
        except Exception:  # not a mapping, or a strange one: the decode judges it
            return False

    def _take(self, got: object, tick: int, trusted: bool = True) -> None:
        """Decode a new answer; it is committed with the tick (S12: nothing changes on a
        refusal)."""
        previous = self._raw
        if trusted and self._trust_identity and len(got) == self._input_count:  # type: ignore[arg-type]
            # An immutable row naming every input decodes the same whatever came before, and
            # such rows come back (a script that alternates, a sensor's few readings): each
            # is decoded once.
            memo = self._memo
            entry = memo.get(id(got))
            if entry is not None and entry[0] is got:
                self._incoming = entry[1]
                return
            raw, values = self._compiled.decode(previous, got, tick)
            if len(memo) >= _MEMO_SIZE:
                memo.clear()
            incoming = self._incoming = (MappingProxyType(raw), values, got)
            memo[id(got)] = (got, incoming)  # holding the row keeps its id unique
            return
        if type(got) is dict:
            try:
                raw, values = self._decode_known(previous, got)
            except Exception:  # anything unusual: the full decode names the problem
                raw, values = self._compiled.decode(previous, got, tick)
        else:
            raw, values = self._compiled.decode(previous, got, tick)
        # What to compare the next answer with: a copy of this one, which the provider cannot
        # change. The merged row is that copy when the answer named every input.
        self._incoming = (MappingProxyType(raw), values, raw if len(raw) == len(got)  # type: ignore[arg-type]
                          else dict(got.items()))  # type: ignore[attr-defined]

    def _refused(self) -> None:
        """The tick being computed is refused: forget what it decoded and drew."""
        self._incoming = None
        # The refused tick's answer is read again, and its rule run, when it is retried.
        self._next_read = self._quiet_until = 0
        if self._drawing_tick == self._tick + 1:
            self._drawing_tick = -1

    def _draw_source(self, j: int) -> RawValue:
        """Random source ``j`` for the tick being computed, drawn at most once (S10, S11)."""
        source = self._sources[j]
        tick = self._tick + 1
        drawn = self._drawing
        if self._drawing_tick != tick:
            if self._drawing_tick == self._tick:  # the current tick's draws: keep them
                self._drawn, self._drawn_tick = drawn, self._drawing_tick
            drawn = self._drawing = {}
            self._drawing_tick = tick
        elif source.name in drawn:
            return drawn[source.name]
        try:
            value = self._tick_draw(source)
        except Exception as exc:
            raise ProviderError(f"drawing {source.name} raised {exc!r}", provider="random",
                                tick=tick) from exc
        try:
            known = (type(value), value) in self._domains[j]
        except Exception:  # unhashable, or an == that raises: in no domain
            known = False
        if not known:
            raise ProviderError(f"drew {value!r} for {source.name}, which is not one of "
                                f"{list(source.values)!r}", provider="random", tick=tick)
        drawn[source.name] = value
        return value

    def run(self, ticks: int | None = None, *, until_ms: int | None = None) -> Iterator[Snapshot]:
        """Yield the current tick's snapshot, then step and yield, pacing by the clock.

        Runs ``ticks`` more ticks, or until the tick time passes ``until_ms``, or forever if both
        are ``None``; ends early at the tick that enters a final state (S16).
        """
        yield self.snapshot
        done = 0
        while (ticks is None or done < ticks) and not self._final[self._state]:
            next_ms = (self._tick + 1) * self._period
            if until_ms is not None and next_ms > until_ms:
                return
            self.clock.sleep_until_ns(next_ms * 1_000_000)
            self.step()
            done += 1
            yield self.snapshot
