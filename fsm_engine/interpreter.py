"""The tick: a pure :func:`step` and the :class:`Interpreter` that drives it with providers.

The semantics are those of ``docs/semantics.md``, clause by clause. Imports the model, the
guard evaluator and the provider Protocols; never the loader, the CLI or an exporter.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType

from .errors import ProviderError
from .expr.evaluate import compile_guard
from .model import Machine, RandomSource, RawValue, Transition, Value
from .providers.base import (
    Clock,
    InputsLike,
    RandomLike,
    as_clock,
    as_input_provider,
    as_random_provider,
)

__all__ = ["Interpreter", "Snapshot", "TickInputs", "initial_snapshot", "step"]

_EMPTY: Mapping[str, RawValue] = MappingProxyType({})
_NOTHING_READ = object()


@dataclass(frozen=True, slots=True)
class Snapshot:
    """The machine at one tick: what a trace records.

    Attributes:
        tick: tick number k; its time is ``k * machine.tick_ms``.
        time_ms: the tick's time in milliseconds.
        state: current state after this tick's transition (if any).
        time_in_state_ms: time in ``state``, 0 on entry.
        outputs: the Moore outputs of ``state``.
        raw_inputs: the raw input values read at this tick (the defaults at tick 0).
        draws: random values drawn during this tick, in draw order.
        fired: the transition that fired at this tick, or ``None``.
    """

    tick: int
    time_ms: int
    state: str
    time_in_state_ms: int
    outputs: Mapping[str, str]
    raw_inputs: Mapping[str, RawValue]
    draws: Mapping[str, RawValue]
    fired: Transition | None = None


@dataclass(frozen=True, slots=True)
class TickInputs:
    """What the world supplies to one tick: the raw input values and a way to draw randoms.

    ``raw`` may leave inputs out; they keep their value from the snapshot before.
    """

    raw: Mapping[str, RawValue]
    draw: Callable[[RandomSource], RawValue]


_Rules = tuple[tuple[Callable[["_TickView"], bool], Transition], ...]
"""A state's transitions in priority order, each with its compiled guard."""


class _CompiledMachine:
    """Per-state guard closures and lookups, built once per machine."""

    def __init__(self, machine: Machine) -> None:
        self.machine = machine
        random_names = frozenset(source.name for source in machine.random_sources)
        self.sources = {source.name: source for source in machine.random_sources}
        self.decoders: dict[str, dict[tuple[type, RawValue], Value]] = {
            item.name: {(type(raw), raw): value for raw, value in item.encoding}
            for item in machine.inputs
        }
        self.outputs = {state.name: state.outputs for state in machine.states}
        self.rules: dict[str, _Rules] = {
            state.name: tuple(
                (compile_guard(t.guard, random_names), t)
                for t in machine.transitions_from(state.name)
            )
            for state in machine.states
        }
        self.default_raw = MappingProxyType({item.name: item.default for item in machine.inputs})


class _TickView:
    """What a guard sees during one tick; draws each random source at most once."""

    __slots__ = ("_draw", "_sources", "_tick", "draws", "inputs", "time_in_state_ms")

    def __init__(self, sources: Mapping[str, RandomSource]) -> None:
        self._sources = sources
        self._draw: Callable[[RandomSource], RawValue] = _no_draw
        self._tick = 0
        self.time_in_state_ms = 0
        self.inputs: Mapping[str, Value] = {}
        self.draws: dict[str, RawValue] = {}

    def reset(
        self,
        tick: int,
        time_in_state_ms: int,
        inputs: Mapping[str, Value],
        draw: Callable[[RandomSource], RawValue],
    ) -> None:
        self._tick = tick
        self.time_in_state_ms = time_in_state_ms
        self.inputs = inputs
        self._draw = draw
        self.draws = {}

    def draw(self, name: str) -> RawValue:
        draws = self.draws
        if name in draws:
            return draws[name]
        source = self._sources[name]
        try:
            value = self._draw(source)
        except Exception as exc:
            raise ProviderError(
                f"drawing {name} raised {exc!r}", provider="random", tick=self._tick
            ) from exc
        if not _in_domain(value, source.values):
            raise ProviderError(
                f"drew {value!r} for {name}, which is not one of {list(source.values)!r}",
                provider="random",
                tick=self._tick,
            )
        draws[name] = value
        return value


def _no_draw(source: RandomSource) -> RawValue:
    raise AssertionError("unreachable: a draw outside a tick")


def _in_domain(value: object, domain: tuple[RawValue, ...]) -> bool:
    return any(value == item and type(value) is type(item) for item in domain)


_CACHE: dict[int, _CompiledMachine] = {}
_CACHE_LIMIT = 64


def _compiled(machine: Machine) -> _CompiledMachine:
    # Keyed by identity (Machine is unhashable: it holds mappings); the entry keeps the machine
    # alive, so the id cannot be reused while cached.
    entry = _CACHE.get(id(machine))
    if entry is None or entry.machine is not machine:
        if len(_CACHE) >= _CACHE_LIMIT:
            _CACHE.pop(next(iter(_CACHE)))
        entry = _CACHE[id(machine)] = _CompiledMachine(machine)
    return entry


def _decode(
    compiled: _CompiledMachine,
    previous_raw: Mapping[str, RawValue],
    got: Mapping[str, RawValue],
    tick: int,
) -> tuple[dict[str, RawValue], dict[str, Value]]:
    try:
        items = list(got.items())
    except Exception as exc:
        raise ProviderError(
            f"returned {got!r}, not a mapping of input names to raw values",
            provider="inputs",
            tick=tick,
        ) from exc
    raw = dict(previous_raw)
    for name, value in items:
        decoder = compiled.decoders.get(name)
        if decoder is None:
            raise ProviderError(
                f"returned unknown input {name!r}; inputs: "
                f"{', '.join(compiled.decoders) or 'none'}",
                provider="inputs",
                tick=tick,
            )
        if (type(value), value) not in decoder:
            domain = ", ".join(repr(r[1]) for r in decoder)
            raise ProviderError(
                f"returned {value!r} for {name}, outside its raw values ({domain})",
                provider="inputs",
                tick=tick,
            )
        raw[name] = value
    values = {name: compiled.decoders[name][(type(v), v)] for name, v in raw.items()}
    return raw, values


def _first_enabled(rules: _Rules, view: _TickView) -> Transition | None:
    """The first transition whose guard holds, in priority order (S5, S6)."""
    for guard, transition in rules:
        if guard(view):
            return transition
    return None


def initial_snapshot(machine: Machine) -> Snapshot:
    """Tick 0: the initial state, time in state 0, its outputs, inputs at their defaults."""
    compiled = _compiled(machine)
    return Snapshot(
        0,
        0,
        machine.initial,
        0,
        compiled.outputs[machine.initial],
        compiled.default_raw,
        _EMPTY,
        None,
    )


def step(machine: Machine, snapshot: Snapshot, tick_inputs: TickInputs) -> Snapshot:
    """The snapshot one tick after ``snapshot``; does nothing else.

    Raises:
        ProviderError: ``tick_inputs`` holds an unknown input or a raw value outside its domain,
            or drawing a random value failed.
    """
    compiled = _compiled(machine)
    tick = snapshot.tick + 1
    time_in_state = snapshot.time_in_state_ms + machine.tick_ms
    raw, values = _decode(compiled, snapshot.raw_inputs, tick_inputs.raw, tick)
    view = _TickView(compiled.sources)
    view.reset(tick, time_in_state, values, tick_inputs.draw)
    state, fired = snapshot.state, _first_enabled(compiled.rules[snapshot.state], view)
    if fired is not None:
        state, time_in_state = fired.target, 0
    return Snapshot(
        tick,
        tick * machine.tick_ms,
        state,
        time_in_state,
        compiled.outputs[state],
        MappingProxyType(raw),
        MappingProxyType(view.draws),
        fired,
    )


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
        self._rng = as_random_provider(rng)
        self.clock: Clock = as_clock(clock)
        self._compiled = _compiled(machine)
        self._view = _TickView(self._compiled.sources)
        self._draw = self._rng.draw
        self._period = machine.tick_ms
        self._rules = self._compiled.rules
        self._state_outputs = self._compiled.outputs
        self._tick = 0
        self._state = machine.initial
        self._time_in_state = 0
        self._fired: Transition | None = None
        # A sentinel, not None: a provider that returns None must be decoded, and refused.
        self._last_got: object = _NOTHING_READ
        self._rows_are_immutable = getattr(self._inputs, "returns_immutable_rows", False) is True
        self._raw: Mapping[str, RawValue] = self._compiled.default_raw
        _, values = _decode(self._compiled, self._raw, _EMPTY, 0)
        self._values: Mapping[str, Value] = values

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
        return self._state

    @property
    def outputs(self) -> Mapping[str, str]:
        """The current state's Moore outputs."""
        return self._state_outputs[self._state]

    @property
    def time_in_state_ms(self) -> int:
        """Milliseconds spent in the current state (0 on the tick it was entered)."""
        return self._time_in_state

    @property
    def time_in_state(self) -> float:
        """Seconds spent in the current state."""
        return self._time_in_state / 1000

    @property
    def raw_inputs(self) -> Mapping[str, RawValue]:
        """The raw input values read at the current tick."""
        return self._raw

    @property
    def inputs(self) -> Mapping[str, Value]:
        """The logical input values at the current tick."""
        return self._values

    @property
    def draws(self) -> Mapping[str, RawValue]:
        """Random values drawn during the current tick."""
        return MappingProxyType(self._view.draws)

    @property
    def fired(self) -> Transition | None:
        """The transition that fired at the current tick, if any."""
        return self._fired

    @property
    def snapshot(self) -> Snapshot:
        """The current tick as a :class:`Snapshot`."""
        return Snapshot(
            self._tick,
            self.time_ms,
            self._state,
            self._time_in_state,
            self.outputs,
            # _raw is replaced on every change, never mutated, so a read-only view is a copy.
            MappingProxyType(self._raw),
            self.draws,
            self._fired,
        )

    def step(self) -> Transition | None:
        """Compute the next tick; return the transition that fired, or ``None``.

        Raises:
            ProviderError: a provider raised or returned a value outside its domain. The
                interpreter is left at the previous tick.
        """
        tick = self._tick + 1
        time_in_state = self._time_in_state + self._period
        try:
            got = self._inputs.read(tick * self._period)
        except Exception as exc:
            raise ProviderError(
                f"reading inputs raised {exc!r}", provider="inputs", tick=tick
            ) from exc
        raw, values = self._raw, self._values
        if got is not self._last_got:
            raw, values = _decode(self._compiled, raw, got, tick)
        view = self._view
        view.reset(tick, time_in_state, values, self._draw)
        state, fired = self._state, _first_enabled(self._rules[self._state], view)
        if fired is not None:
            state, time_in_state = fired.target, 0
        if self._rows_are_immutable:
            # Our providers hand back the same read-only row while nothing changes: decode once.
            self._last_got = got
        self._raw, self._values = raw, values
        self._state = state
        self._tick = tick
        self._time_in_state = time_in_state
        self._fired = fired
        return fired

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
            self.clock.sleep_until(next_ms)
            self.step()
            done += 1
            yield self.snapshot
