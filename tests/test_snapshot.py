"""fsm_engine.snapshot: make_snapshot builds the very Snapshot the constructor builds; snapshots
and tick inputs are frozen values."""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine.model import RandomSource
from fsm_engine.snapshot import Snapshot, TickInputs, make_snapshot
from tests.machine_texts import small_machine

FIRED = small_machine([("A", "B", "Button")]).transitions[0]

names = st.text("ABCxyz_", min_size=1, max_size=5)


@given(
    tick=st.integers(0, 10**6),
    time_ms=st.integers(0, 10**9),
    state=names,
    time_in_state_ms=st.integers(0, 10**9),
    outputs=st.dictionaries(names, names, max_size=3),
    raw_inputs=st.dictionaries(names, st.integers(-5, 5) | names, max_size=3),
    draws=st.dictionaries(names, st.integers(0, 3), max_size=2),
    fired=st.sampled_from([None, FIRED]),
    final=st.booleans(),
    variables=st.dictionaries(names, st.integers(-5, 5), max_size=2),
)
def test_make_snapshot_equals_the_constructor_field_for_field(**values: object) -> None:
    made = make_snapshot(**values)  # type: ignore[arg-type]
    built = Snapshot(**values)  # type: ignore[arg-type]
    assert type(made) is Snapshot
    assert made == built
    assert repr(made) == repr(built)
    for field in dataclasses.fields(Snapshot):
        assert getattr(made, field.name) == values[field.name], field.name


def test_make_snapshot_takes_every_field_of_snapshot_in_order() -> None:
    """A field added to Snapshot must be added to the fast constructor too."""
    import inspect

    assert list(inspect.signature(make_snapshot).parameters) == [
        field.name for field in dataclasses.fields(Snapshot)]


def test_a_snapshot_defaults_to_nothing_fired_and_not_final() -> None:
    snapshot = Snapshot(0, 0, "A", 0, MappingProxyType({}), {}, {})
    assert snapshot.fired is None
    assert snapshot.final is False
    assert snapshot.variables == {}  # S24: a machine without variables
    with pytest.raises(dataclasses.FrozenInstanceError):
        snapshot.state = "B"  # type: ignore[misc]


def test_tick_inputs_carry_the_readings_and_the_draw_callable() -> None:
    coin = RandomSource("Coin", (0, 1), 0)
    inputs = TickInputs({"Button": 1}, lambda source: source.values[-1])
    assert inputs.raw == {"Button": 1}
    assert inputs.draw(coin) == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        inputs.raw = {}  # type: ignore[misc]
