"""What one tick is and what the world hands it: :class:`Snapshot` and :class:`TickInputs`.

Plain frozen data shared by the compiled tick (:mod:`fsm_engine.interpreter`) and the reference
tick (:mod:`fsm_engine.reference`). Imports only the model.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from types import MappingProxyType

from .model import RandomSource, RawValue, Transition

__all__ = ["NO_VARIABLES", "Snapshot", "TickInputs"]

NO_VARIABLES: Mapping[str, int] = MappingProxyType({})
"""The ``variables`` of a snapshot of a machine that declares none."""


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
        final: ``state`` is a final state: this is the run's last tick (S16).
        variables: every variable's value after this tick's actions, in declared order
            (S19, S24); empty for a machine without variables.
    """

    tick: int
    time_ms: int
    state: str
    time_in_state_ms: int
    outputs: Mapping[str, str]
    raw_inputs: Mapping[str, RawValue]
    draws: Mapping[str, RawValue]
    fired: Transition | None = None
    final: bool = False
    variables: Mapping[str, int] = field(default_factory=lambda: NO_VARIABLES)


# The slot setters of Snapshot's fields, in field order: a frozen dataclass's __init__ sets each
# field through object.__setattr__, found by name, which costs about twice these.
(_set_tick, _set_time_ms, _set_state, _set_time_in_state_ms, _set_outputs, _set_raw_inputs,
 _set_draws, _set_fired, _set_final, _set_variables) = (getattr(Snapshot, item.name).__set__
                                                        for item in fields(Snapshot))
_new = object.__new__


def make_snapshot(tick: int, time_ms: int, state: str, time_in_state_ms: int,
                  outputs: Mapping[str, str], raw_inputs: Mapping[str, RawValue],
                  draws: Mapping[str, RawValue], fired: Transition | None,
                  final: bool, variables: Mapping[str, int] = NO_VARIABLES) -> Snapshot:
    """``Snapshot(...)`` with every field given, in about half its time (the tick's hot path).

    The very object ``Snapshot(...)`` would build: same fields, equality, hash and repr.
    """
    snapshot: Snapshot = _new(Snapshot)
    _set_tick(snapshot, tick)
    _set_time_ms(snapshot, time_ms)
    _set_state(snapshot, state)
    _set_time_in_state_ms(snapshot, time_in_state_ms)
    _set_outputs(snapshot, outputs)
    _set_raw_inputs(snapshot, raw_inputs)
    _set_draws(snapshot, draws)
    _set_fired(snapshot, fired)
    _set_final(snapshot, final)
    _set_variables(snapshot, variables)
    return snapshot


@dataclass(frozen=True, slots=True)
class TickInputs:
    """What the world supplies to one tick: the raw input values and a way to draw randoms.

    ``raw`` may leave inputs out; they keep their value from the snapshot before.
    """

    raw: Mapping[str, RawValue]
    draw: Callable[[RandomSource], RawValue]
