"""The tick: the :class:`Interpreter`, the pure :func:`step`, both running the compiled tick.

The semantics are those of ``docs/semantics.md``, clause by clause; the tick itself is compiled
once per machine (:mod:`fsm_engine.compiled`). The interpreter pulls inputs from its provider
(:meth:`Interpreter.step`) or is handed them (:meth:`Interpreter.step_with`, for the real-time
runner, replay and the simulation). Imports the model, the compiled tick and the provider
Protocols; never the loader, the CLI or an exporter.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from operator import is_
from types import MappingProxyType

from .compiled import CompiledMachine, compile_machine
from .errors import ProviderError
from .model import Machine, RandomSource, RawValue, Transition, Value
from .providers.base import (
    Clock,
    InputsLike,
    RandomLike,
    as_clock,
    as_input_provider,
    as_random_provider,
)
from .snapshot import Snapshot, TickInputs

__all__ = ["Interpreter", "Snapshot", "TickInputs", "initial_snapshot", "step"]

_EMPTY: Mapping[str, RawValue] = MappingProxyType({})
_NOTHING_READ = object()
_NEVER = 1 << 62
"""A tick number no run reaches: "read again at tick _NEVER" is "the answer holds for ever"."""

_Decoded = tuple[Mapping[str, RawValue], tuple[Value, ...], object, dict[str, RawValue]]
"""A newly decoded answer: raw values, logical values, the answer, and a copy to compare with."""


def initial_snapshot(machine: Machine) -> Snapshot:
    """Tick 0: the initial state, time in state 0, its outputs, inputs at their defaults."""
    compiled = compile_machine(machine)
    return Snapshot(0, 0, machine.initial, 0,
                    compiled.outputs[compiled.state_index[machine.initial]],
                    compiled.default_raw, _EMPTY, None)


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
    """
    compiled = compile_machine(machine)
    tick = snapshot.tick + 1
    raw, values = compiled.decode(snapshot.raw_inputs, tick_inputs.raw, tick)
    draws = _TickDraws(compiled, tick_inputs.draw, tick)
    state = compiled.state_index[snapshot.state]
    time_in_state = snapshot.time_in_state_ms + machine.tick_ms
    rule = compiled.rules[state]
    position = None if rule is None else rule(time_in_state, values, draws)
    fired = None
    if position is not None:
        fired = machine.transitions[position]
        state, time_in_state = compiled.targets[position], 0
    return Snapshot(tick, tick * machine.tick_ms, compiled.state_names[state], time_in_state,
                    compiled.outputs[state], raw,
                    MappingProxyType(draws.drawn) if draws.drawn else _EMPTY, fired)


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
        # The optional hold protocol: a provider that can say how long its answer holds is not
        # called again until then.
        self._read_held = getattr(self._inputs, "read_held", None)
        self._rng_draw = as_random_provider(rng).draw
        self._tick_draw: Callable[[RandomSource], RawValue] = self._rng_draw
        # Bound once: the compiled rules receive it every tick.
        self._draw: Callable[[int], RawValue] = self._draw_source
        self.clock: Clock = as_clock(clock)
        compiled = self._compiled = compile_machine(machine)
        self._rules = compiled.rules
        self._targets = compiled.targets
        self._state_outputs = compiled.outputs
        self._transitions = machine.transitions
        self._sources = compiled.sources
        self._domains = compiled.domains
        self._period = machine.tick_ms
        self._tick = 0
        self._state = compiled.state_index[machine.initial]
        self._entry = 0  # the tick the current state was entered: time in state is derived
        self._fired: Transition | None = None
        self._raw: Mapping[str, RawValue] = compiled.default_raw
        self._values = compiled.default_values
        self._draws: Mapping[str, RawValue] = _EMPTY
        self._pending: dict[str, RawValue] | None = None
        self._next_read = 1
        # The answer last decoded (a sentinel, not None: a provider returning None is refused)
        # and a copy of it, so an equal answer is not decoded again.
        self._last_got: object = _NOTHING_READ
        self._last_copy: dict[str, RawValue] | None = None
        self._trust_identity = getattr(self._inputs, "returns_immutable_rows", False) is True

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
    def outputs(self) -> Mapping[str, str]:
        """The current state's Moore outputs."""
        return self._state_outputs[self._state]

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
        return self._raw

    @property
    def inputs(self) -> Mapping[str, Value]:
        """The logical input values at the current tick."""
        return MappingProxyType(dict(zip(self._compiled.input_names, self._values, strict=True)))

    @property
    def draws(self) -> Mapping[str, RawValue]:
        """Random values drawn during the current tick."""
        return self._draws if self._draws is _EMPTY else MappingProxyType(self._draws)

    @property
    def fired(self) -> Transition | None:
        """The transition that fired at the current tick, if any."""
        return self._fired

    @property
    def snapshot(self) -> Snapshot:
        """The current tick as a :class:`Snapshot`."""
        return Snapshot(self._tick, self._tick * self._period, self.state,
                        (self._tick - self._entry) * self._period,
                        self._state_outputs[self._state], self._raw, self.draws, self._fired)

    def step(self) -> Transition | None:
        """Compute the next tick, reading the input provider; return the transition that fired.

        Raises:
            ProviderError: a provider raised or returned a value outside its domain. The
                interpreter is left at the previous tick.
        """
        tick = self._tick + 1
        if tick < self._next_read:
            # The provider said its last answer still holds: the fast path, written out here
            # rather than shared with _finish because it runs on nearly every tick.
            self._pending = None
            rule = self._rules[self._state]
            position = (None if rule is None
                        else rule((tick - self._entry) * self._period, self._values, self._draw))
            self._tick = tick
            pending = self._pending
            self._draws = _EMPTY if pending is None else pending
            if position is None:
                self._fired = None
                return None
            self._state = self._targets[position]
            self._entry = tick
            fired = self._fired = self._transitions[position]
            return fired
        time_ms = tick * self._period
        try:
            if self._read_held is None:
                got, next_read = self._inputs.read(time_ms), tick + 1
            else:
                got, until_ms = self._read_held(time_ms)
                next_read = (_NEVER if until_ms is None
                             else max(tick + 1, -(-until_ms // self._period)))
        except Exception as exc:
            raise ProviderError(f"reading inputs raised {exc!r}", provider="inputs",
                                tick=tick) from exc
        decoded = self._decoded(got, tick, self._trust_identity)
        values = self._values if decoded is None else decoded[1]
        return self._finish(tick, decoded, values, next_read)

    def step_with(self, raw: Mapping[str, RawValue],
                  draw: Callable[[RandomSource], RawValue] | None = None) -> Transition | None:
        """Compute the next tick from raw inputs handed in; return the transition that fired.

        The push-style entry for a caller that reads the world itself (the real-time runner,
        replay, the simulation): ``raw`` is what the input provider would have returned (inputs
        left out keep their value), ``draw`` draws random sources this tick (the interpreter's
        ``rng`` by default). The input provider is not read.

        Raises:
            ProviderError: as :meth:`step`; the interpreter is left at the previous tick.
        """
        tick = self._tick + 1
        decoded = self._decoded(raw, tick, False)
        values = self._values if decoded is None else decoded[1]
        if draw is not None:
            self._tick_draw = draw
        try:
            # Read the provider at the next pull: a push may have changed what holds.
            return self._finish(tick, decoded, values, tick + 1)
        finally:
            self._tick_draw = self._rng_draw

    def _decoded(self, got: object, tick: int, trust_identity: bool) -> _Decoded | None:
        """``got`` decoded, or ``None`` when it is the answer decoded last time (S4)."""
        if got is self._last_got and trust_identity:
            return None
        last = self._last_copy
        if last is not None:
            try:
                # Equal, and every value the very same object: exactly the same answer (an
                # equal value of another type, 1 for True, would be caught by the decode).
                if got == last and all(map(is_, got.values(), last.values())):
                    return None
            except Exception:  # noqa: S110 - not a mapping, or a strange one: decode judges it
                pass
        raw, values = self._compiled.decode(self._raw, got, tick)
        return raw, values, got, dict(got.items())  # type: ignore[attr-defined]

    def _finish(self, tick: int, decoded: _Decoded | None, values: tuple[Value, ...],
                next_read: int) -> Transition | None:
        """Run the current state's rule at ``tick`` and commit; nothing changes if it raises."""
        self._pending = None
        rule = self._rules[self._state]
        position = (None if rule is None
                    else rule((tick - self._entry) * self._period, values, self._draw))
        if decoded is not None:
            self._raw, self._values, self._last_got, self._last_copy = decoded
        self._next_read = next_read
        self._tick = tick
        pending = self._pending
        self._draws = _EMPTY if pending is None else pending
        if position is None:
            self._fired = None
            return None
        self._state = self._targets[position]
        self._entry = tick
        fired = self._fired = self._transitions[position]
        return fired

    def _draw_source(self, j: int) -> RawValue:
        """Random source ``j`` for the tick being computed, drawn at most once (S10, S11)."""
        source = self._sources[j]
        pending = self._pending
        if pending is None:
            pending = self._pending = {}
        elif source.name in pending:
            return pending[source.name]
        tick = self._tick + 1
        try:
            value = self._tick_draw(source)
        except Exception as exc:
            raise ProviderError(f"drawing {source.name} raised {exc!r}", provider="random",
                                tick=tick) from exc
        try:
            known = (value.__class__, value) in self._domains[j]
        except TypeError:  # an unhashable value is in no domain
            known = False
        if not known:
            raise ProviderError(f"drew {value!r} for {source.name}, which is not one of "
                                f"{list(source.values)!r}", provider="random", tick=tick)
        pending[source.name] = value
        return value

    def run(self, ticks: int | None = None, *, until_ms: int | None = None) -> Iterator[Snapshot]:
        """Yield the current tick's snapshot, then step and yield, pacing by the clock.

        Runs ``ticks`` more ticks, or until the tick time passes ``until_ms``, or forever if both
        are ``None``.
        """
        yield self.snapshot
        done = 0
        while ticks is None or done < ticks:
            next_ms = (self._tick + 1) * self._period
            if until_ms is not None and next_ms > until_ms:
                return
            self.clock.sleep_until_ns(next_ms * 1_000_000)
            self.step()
            done += 1
            yield self.snapshot
