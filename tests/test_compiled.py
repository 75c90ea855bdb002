"""The compiled tick equals the reference tick, on every entry, and cannot be steered by names.

The reference (:mod:`fsm_engine.reference`) is ``docs/semantics.md`` read literally; every way
of running the compiled tick — ``Interpreter.step()`` pulling from a plain callable, from
``ScriptedInputs`` (the hold fast path), from ``ConstantInputs``; ``Interpreter.step_with()``;
the pure ``step()`` — must produce the same snapshot at every tick, and fail at the same tick
with the same provider when an answer is refused.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine import (
    Interpreter,
    Machine,
    ProviderError,
    RunError,
    Snapshot,
    TickInputs,
    initial_snapshot,
    load_machine_text,
    step,
)
from fsm_engine.actions import VariableRangeError
from fsm_engine.compiled import compile_machine
from fsm_engine.model import RandomSource, RawValue, Transition
from fsm_engine.providers import ConstantInputs, ScriptedInputs
from fsm_engine.reference import (
    reference_initial_snapshot,
    reference_script_answers,
    reference_step,
)
from fsm_engine.testing import raw_values
from tests.analysis_helpers import brute_raws
from tests.machine_texts import small_machine, sonar_with_range
from tests.strategies import machine_specs, machines

Row = dict[str, object]


@dataclass(frozen=True)
class Script:
    """One generated run: what the input provider answers at each tick, and the draws."""

    rows: tuple[Row, ...]  # rows[k - 1] is the answer at tick k
    draws: tuple[object, ...]  # drawn in order, cycling


class Draws:
    """A random provider answering from a fixed list, cycling; each run gets a fresh one."""

    def __init__(self, values: Sequence[object]) -> None:
        self.values, self.next = tuple(values), 0

    def __call__(self, source: RandomSource) -> RawValue:
        value = self.values[self.next % len(self.values)]
        self.next += 1
        return value  # type: ignore[return-value]


Outcome = tuple[list[Snapshot], tuple[int, str] | None]
"""The snapshots of ticks 0..n (up to the failing one), and (tick, provider) of a failure
(``"ended"`` for a step from a final state, S16)."""


def _failure(exc: RunError, snapshots: list[Snapshot]) -> tuple[int, str]:
    if isinstance(exc, ProviderError):
        return exc.tick, exc.provider
    if isinstance(exc, VariableRangeError):  # S22, with the message generated code prints
        return exc.tick, str(exc)
    assert snapshots[-1].final, exc  # the only other RunError of a tick: the run has ended
    return snapshots[-1].tick + 1, "ended"


def reference_run(machine: Machine, answers: Sequence[object], draws: Sequence[object]) -> Outcome:
    rng = Draws(draws)
    snapshots = [reference_initial_snapshot(machine)]
    for answer in answers:
        try:
            snapshots.append(reference_step(machine, snapshots[-1],
                                            TickInputs(answer, rng)))  # type: ignore[arg-type]
        except RunError as exc:
            return snapshots, _failure(exc, snapshots)
    return snapshots, None


def interpreter_run(interpreter: Interpreter, ticks: int,
                    advance: Callable[[Interpreter, int], object]) -> Outcome:
    snapshots = [interpreter.snapshot]
    for k in range(1, ticks + 1):
        try:
            advance(interpreter, k)
        except RunError as exc:
            # S12, S16: a refused tick leaves the interpreter exactly at the tick before.
            assert interpreter.snapshot == snapshots[-1]
            return snapshots, _failure(exc, snapshots)
        snapshots.append(interpreter.snapshot)
    return snapshots, None


def pure_run(machine: Machine, answers: Sequence[object], draws: Sequence[object]) -> Outcome:
    rng = Draws(draws)
    snapshots = [initial_snapshot(machine)]
    for answer in answers:
        try:
            snapshots.append(step(machine, snapshots[-1], TickInputs(answer, rng)))  # type: ignore[arg-type]
        except RunError as exc:
            return snapshots, _failure(exc, snapshots)
    return snapshots, None


@st.composite
def scripts(draw: st.DrawFn, machine: Machine, *, hostile: bool = True) -> Script:
    """Answers mixing omitted inputs, repeated identical rows and (rarely) refused values."""
    raw_value = {item.name: raw_values(machine, item) for item in machine.inputs}
    bad: list[object] = ([[1], {"x": 1}, 2.0, True, None, "nope", float("nan"), float("inf"),
                          -0.5, 6.25] if hostile else [])
    row = st.fixed_dictionaries({}, optional={
        name: (st.one_of(values, st.sampled_from(bad)) if bad and draw(st.integers(0, 9)) == 0
               else values) for name, values in raw_value.items()})
    rows: list[Row] = []
    for _ in range(draw(st.integers(1, 40))):
        how = draw(st.sampled_from(["new", "same", "equal"])) if rows else "new"
        if how == "same":
            rows.append(rows[-1])  # the very same object again
        elif how == "equal":
            rows.append(dict(rows[-1]))  # an equal, fresh row
        else:
            rows.append(draw(row))
    domain: list[object] = sorted({v for s in machine.random_sources for v in s.values}, key=repr)
    extra: list[object] = [7, [0], True] if hostile and draw(st.integers(0, 9)) == 0 else []
    draws = draw(st.lists(st.sampled_from(domain + extra) if domain + extra
                          else st.just(0), min_size=1, max_size=6))
    return Script(tuple(rows), tuple(draws))


def assert_same(expected: Outcome, got: Outcome, how: str) -> None:
    assert got[1] == expected[1], how
    assert got[0] == expected[0], how


@given(st.data())
def test_every_entry_of_the_compiled_tick_equals_the_reference(data: st.DataObject) -> None:
    machine = data.draw(machines(variables=True))  # Moore and Mealy (S27, S28)
    script = data.draw(scripts(machine))
    ticks = len(script.rows)
    expected = reference_run(machine, script.rows, script.draws)

    def answer(time_ms: int) -> Mapping[str, RawValue]:
        return script.rows[time_ms // machine.tick_ms - 1]  # type: ignore[return-value]

    pulled = Interpreter(machine, inputs=answer, rng=Draws(script.draws))
    assert_same(expected, interpreter_run(pulled, ticks, lambda i, k: i.step()), "callable")
    pushed = Interpreter(machine, rng=Draws(script.draws))
    assert_same(expected, interpreter_run(pushed, ticks, lambda i, k: i.step_with(
        script.rows[k - 1])), "step_with")  # type: ignore[arg-type]
    assert_same(expected, pure_run(machine, script.rows, script.draws), "pure step")


@given(st.data())
def test_the_hold_fast_path_of_scripted_inputs_equals_the_reference(data: st.DataObject) -> None:
    machine = data.draw(machines(variables=True))  # Moore and Mealy (S27, S28)
    script = data.draw(scripts(machine, hostile=False))
    # Sparse rows: each holds over several ticks, so the provider is not called in between.
    gaps = data.draw(st.lists(st.integers(1, 7), min_size=len(script.rows),
                              max_size=len(script.rows)))
    times, t = [], 0
    for gap in gaps:
        times.append(t)
        t += gap * machine.tick_ms
    scripted = ScriptedInputs(zip(times, script.rows, strict=True))  # type: ignore[arg-type]
    ticks = t // machine.tick_ms + 3
    answers = [scripted.read(k * machine.tick_ms) for k in range(1, ticks + 1)]
    expected = reference_run(machine, answers, script.draws)
    held = Interpreter(machine, inputs=scripted, rng=Draws(script.draws))
    assert_same(expected, interpreter_run(held, ticks, lambda i, k: i.step()), "scripted")


def _cell(raw: RawValue) -> str:
    # repr keeps a float a float ("2.0"); brute_raws' quarters never need an exponent.
    return repr(raw) if isinstance(raw, float) else str(raw)


@given(st.data())
def test_a_csv_script_with_rows_between_ticks_runs_like_the_reference(
        data: st.DataObject) -> None:
    """S15, S18, S30-S32: a CSV script whose rows fall anywhere, several between two ticks,
    some cells empty, some inputs without a column, run through ``ScriptedInputs.from_csv_text``
    (which latches) equals the reference tick fed what the reference reading of the rows says
    each tick reads: a latched input's last true row since the tick before, and its edges
    between the values the ticks read."""
    spec = data.draw(machine_specs(variables=True))
    if data.draw(st.booleans()):  # most machines then latch a bool, often one an edge reads
        spec = replace(spec, latched=tuple(name for name, _ in spec.bools))
        if data.draw(st.booleans()):  # two raws that read true: which one a tick reads shows
            spec = replace(spec, bool_encodings=tuple(
                (name, ((0, False), (1, True), (2, True))) for name, _ in spec.bools))
    machine = load_machine_text(spec.yaml(), "<generated>")
    tick, ticks = machine.tick_ms, data.draw(st.integers(2, 8))
    columns = data.draw(st.permutations([item.name for item in machine.inputs]))
    columns = columns[:data.draw(st.integers(0, len(columns)))] if data.draw(
        st.integers(0, 4)) == 0 else columns
    # Several rows between two ticks, most often: on a tick, just after one, just before
    # the next, anywhere between; at 0 too.
    offsets = st.one_of(st.sampled_from([0, 1, tick // 2, tick - 1]), st.integers(0, tick))
    times = sorted(set(data.draw(st.lists(st.builds(
        lambda k, offset: k * tick + offset, st.integers(0, ticks - 1), offsets),
        min_size=ticks, max_size=3 * ticks))))
    cells = {item.name: st.sampled_from([*brute_raws(item), *item.raw_values, None])
             for item in machine.inputs}
    rows = [(t, {name: raw for name in columns
                 if (raw := data.draw(cells[name])) is not None}) for t in times]
    text = "t" + "".join(f",{name}" for name in columns) + "\n" + "".join(
        f"{t / 1000:g}" + "".join(f",{_cell(values[n]) if n in values else ''}"
                                 for n in columns) + "\n" for t, values in rows)
    draws = data.draw(st.lists(st.sampled_from(sorted(
        {v for s in machine.random_sources for v in s.values}, key=repr) or [0]),
        min_size=1, max_size=6))
    expected = reference_run(machine, reference_script_answers(machine, rows, ticks), draws)
    scripted = ScriptedInputs.from_csv_text(text, machine)
    run = Interpreter(machine, inputs=scripted, rng=Draws(draws))
    assert_same(expected, interpreter_run(run, ticks, lambda i, k: i.step()), text)


@given(st.data())
def test_constant_inputs_held_for_ever_equal_the_reference(data: st.DataObject) -> None:
    machine = data.draw(machines(variables=True))  # Moore and Mealy (S27, S28)
    script = data.draw(scripts(machine, hostile=False))
    constant = ConstantInputs(script.rows[0])  # type: ignore[arg-type]
    expected = reference_run(machine, [constant.read(0)] * 30, script.draws)
    held = Interpreter(machine, inputs=constant, rng=Draws(script.draws))
    assert_same(expected, interpreter_run(held, 30, lambda i, k: i.step()), "constant")


def test_a_mutated_row_handed_in_again_is_decoded_again() -> None:
    machine = small_machine([("A", "B", "Button")])
    row = {"Button": 0}
    interpreter = Interpreter(machine)
    interpreter.step_with(row)
    row["Button"] = 1
    interpreter.step_with(row)
    assert interpreter.state == "B"


def test_an_equal_row_of_another_type_is_still_refused() -> None:
    # True == 1 in Python, but True is not a raw value of Button: no fast path may hide that.
    interpreter = Interpreter(small_machine([]))
    interpreter.step_with({"Button": 1})
    with pytest.raises(ProviderError, match="True"):
        interpreter.step_with({"Button": True})


class ArrayLike:
    """Like a numpy array: unhashable, and == answers with something that has no truth."""

    __hash__ = None  # type: ignore[assignment]

    def __eq__(self, other: object) -> bool:
        raise ValueError("the truth value of an array is ambiguous")


@pytest.mark.parametrize("value", [[1], {"raw": 1}, {1}, ArrayLike()])
def test_an_unhashable_input_value_is_a_provider_error(value: object) -> None:
    machine = small_machine([])
    with pytest.raises(ProviderError, match="outside its raw values"):
        Interpreter(machine, inputs=lambda t: {"Button": value}).step()  # type: ignore[dict-item]
    with pytest.raises(ProviderError, match="outside its raw values"):
        Interpreter(machine).step_with({"Button": value})  # type: ignore[dict-item]
    with pytest.raises(ProviderError, match="outside its raw values"):
        step(machine, initial_snapshot(machine), TickInputs({"Button": value}, lambda s: 0))  # type: ignore[dict-item]
    # Also after a tick whose answer the next one is compared with.
    after = step(machine, initial_snapshot(machine), TickInputs({"Button": 0, "Mode": "Slow"},
                                                                lambda s: 0))
    with pytest.raises(ProviderError, match="outside its raw values"):
        step(machine, after, TickInputs({"Button": value, "Mode": "Slow"}, lambda s: 0))  # type: ignore[dict-item]
    interpreter = Interpreter(machine, inputs=lambda t: {"Button": 0, "Mode": "Slow"})
    interpreter.step()
    with pytest.raises(ProviderError, match="outside its raw values"):
        interpreter.step_with({"Button": value, "Mode": "Slow"})  # type: ignore[dict-item]


@pytest.mark.parametrize("value", [[1], {"raw": 1}])
def test_an_unhashable_draw_is_a_provider_error(value: object) -> None:
    machine = small_machine([("A", "B", "Coin == 1")])
    with pytest.raises(ProviderError, match="not one of"):
        Interpreter(machine, rng=lambda s: value).step()  # type: ignore[arg-type,return-value]


HOSTILE = '''format: 1
name: "hostile\\"name'"
description: "\\"\\"\\" ; import os; os.system('x') #"
tick: 100ms
initial: class
inputs:
  lambda: {type: bool, default: 0}
  Straße: {type: enum, values: [None, "True", 日本, _k0], default: None}
  v: {type: bool, default: 1}
random:
  import: {values: [0, 1, _x, __class__], disabled: 0}
outputs:
  __builtins__: {values: [Stop, t, d]}
states:
  class: {outputs: {__builtins__: Stop}}
  rule: {outputs: {__builtins__: t}}
  def: {outputs: {__builtins__: d}}
transitions:
  - {from: class, to: rule, guard: "lambda and Straße == 日本"}
  - {from: class, to: def, guard: "import == _x or Straße == None or Straße == _k0"}
  - {from: rule, to: class, guard: "not lambda and import != 1 and after 200ms and v"}
  - {from: def, to: class, guard: "Straße == True or import == __class__"}
  - {from: def, to: rule, guard: "fell(v) or rose(lambda)"}
'''


@given(st.data())
def test_hostile_but_valid_names_run_like_the_reference(data: st.DataObject) -> None:
    machine = load_machine_text(HOSTILE)
    script = data.draw(scripts(machine, hostile=False))
    expected = reference_run(machine, script.rows, script.draws)
    pushed = Interpreter(machine, rng=Draws(script.draws))
    assert_same(expected, interpreter_run(pushed, len(script.rows), lambda i, k: i.step_with(
        script.rows[k - 1])), "hostile")  # type: ignore[arg-type]

    def answer(time_ms: int) -> Mapping[str, RawValue]:
        return script.rows[time_ms // machine.tick_ms - 1]  # type: ignore[return-value]

    pulled = Interpreter(machine, inputs=answer, rng=Draws(script.draws))
    assert_same(expected, interpreter_run(pulled, len(script.rows), lambda i, k: i.step()),
                "hostile, pulled")


def _code_strings(code: object) -> Iterator[str]:
    for const in getattr(code, "co_consts", ()):
        if isinstance(const, str):
            yield const
        yield from _code_strings(const)
    yield from getattr(code, "co_names", ())
    yield from getattr(code, "co_varnames", ())


def test_no_user_text_reaches_the_generated_code() -> None:
    machine = load_machine_text(HOSTILE)
    compiled = compile_machine(machine)
    user_text = {machine.name, machine.description, "lambda", "Straße", "日本", "None", "True",
                 "import", "class", "rule", "def"}
    generated = [*compiled.rules, compiled.decode_known, compiled.same_answer,
                 compiled.pulled_step]
    for function in generated:
        assert function is not None
        assert not set(_code_strings(function.__code__)) & user_text
        # Every value came in as a constant bound beside the code, and no builtins at all.
        assert function.__globals__["__builtins__"] == {}


def test_the_hostile_machine_takes_its_transitions() -> None:
    machine = load_machine_text(HOSTILE)
    interpreter = Interpreter(machine, rng=lambda s: "_x")
    interpreter.step_with({"lambda": 1, "Straße": "日本"})
    assert interpreter.state == "rule"
    interpreter.step_with({"lambda": 0})
    interpreter.step_with({})
    assert interpreter.state == "class"  # not lambda, import (_x) != 1, 200 ms, v
    interpreter.step_with({"lambda": 0, "Straße": "_k0"})
    assert interpreter.state == "def"
    assert interpreter.outputs == {"__builtins__": "d"}


def test_equal_machines_hash_alike_and_share_one_compiled_tick() -> None:
    one, other = small_machine([("A", "B", "Button")]), small_machine([("A", "B", "Button")])
    assert one is not other
    assert one == other
    assert hash(one) == hash(other)
    assert {one: 1}[other] == 1
    assert compile_machine(one) is compile_machine(other)
    assert hash(small_machine([("A", "C", "Button")])) != hash(one)


def test_the_compile_cache_is_safe_across_threads() -> None:
    machines_ = [small_machine([("A", "B", f"after {n}ms")], name=f"m{n}") for n in range(100)]
    barrier = threading.Barrier(12)
    failures: list[BaseException] = []

    def work(offset: int) -> None:
        barrier.wait()
        try:
            for i in range(len(machines_)):
                machine = machines_[(i + offset * 7) % len(machines_)]
                assert compile_machine(machine).machine == machine
                interpreter = Interpreter(machine)
                interpreter.step()
                assert interpreter.tick == 1
        except BaseException as exc:  # collected: an exception in a thread fails nothing
            failures.append(exc)

    threads = [threading.Thread(target=work, args=(n,)) for n in range(12)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert failures == []


def test_a_provider_that_says_its_answer_holds_is_not_called_until_then() -> None:
    calls: list[int] = []

    class Counted(ScriptedInputs):
        def read_held(self, time_ms: int) -> tuple[Mapping[str, RawValue], int | None]:
            calls.append(time_ms)
            return super().read_held(time_ms)

    script = Counted([(0, {"Button": 0}), (1000, {"Button": 1}), (2550, {"Button": 0})])
    interpreter = Interpreter(small_machine([]), inputs=script)
    snapshots = list(interpreter.run(40))
    assert calls == [100, 1000, 2600]
    assert [s.raw_inputs["Button"] for s in snapshots[1:]] == [0] * 9 + [1] * 16 + [0] * 15


@pytest.mark.parametrize(("pressed_ms", "fires_at"), [(200, 2), (300, None), (0, 1)])
def test_a_guard_that_stops_holding_with_time_is_not_skipped_past(
        pressed_ms: int, fires_at: int | None) -> None:
    # `not after 250ms` holds at 100 and 200 ms in state and never after: the quiet ticks
    # between thresholds must neither miss the press nor fire after 250 ms.
    machine = small_machine([("A", "B", "Button and not after 250ms")])
    script = ScriptedInputs([(pressed_ms, {"Button": 1})]) if pressed_ms else ConstantInputs(
        {"Button": 1})
    states = [s.state for s in Interpreter(machine, inputs=script).run(6)]
    expected = ["A"] * 7 if fires_at is None else ["A"] * fires_at + ["B"] * (7 - fires_at)
    assert states == expected


def test_equal_scripted_rows_share_one_object_but_keep_their_times() -> None:
    script = ScriptedInputs([(0, {"Button": 0}), (100, {"Button": 1}), (200, {"Button": 0})])
    assert script.read(0) is script.read(200)
    assert script.read(100) == {"Button": 1}
    assert script.read_held(0) == ({"Button": 0}, 100)
    assert script.read_held(250) == ({"Button": 0}, None)


class RaisingEquality:
    """Hashable like a small int, but its == raises: an odd sensor value type."""

    def __hash__(self) -> int:
        return hash(1)

    def __eq__(self, other: object) -> bool:
        raise ValueError("cannot compare")


def test_a_value_whose_equality_raises_is_a_provider_error_not_a_crash() -> None:
    machine = small_machine([("A", "B", "Coin == 1")])
    with pytest.raises(ProviderError, match="outside its raw values"):
        Interpreter(machine, inputs=lambda t: {"Button": RaisingEquality()}).step()  # type: ignore[dict-item]
    with pytest.raises(ProviderError, match="not one of"):
        Interpreter(machine, rng=lambda s: RaisingEquality()).step()  # type: ignore[arg-type,return-value]


def test_the_fast_snapshot_builder_builds_what_snapshot_builds() -> None:
    machine = small_machine([("A", "B", "Button")])
    built = step(machine, initial_snapshot(machine), TickInputs({"Button": 1}, lambda s: 0))
    made = Snapshot(built.tick, built.time_ms, built.state, built.time_in_state_ms,
                    built.outputs, built.raw_inputs, built.draws, built.fired, built.final)
    assert type(built) is Snapshot
    assert built == made
    assert repr(built) == repr(made)
    assert (built.tick, built.state, built.fired is not None) == (1, "B", True)
    with pytest.raises(AttributeError):
        built.state = "A"  # type: ignore[misc]


def test_a_callable_answer_equal_but_of_another_type_is_still_refused() -> None:
    # The plain-callable path compares answers by identity of each value: True is not 1.
    answers = iter([{"Button": 1, "Mode": "Slow"}, {"Button": True, "Mode": "Slow"}])
    interpreter = Interpreter(small_machine([]), inputs=lambda t: next(answers))
    interpreter.step()
    with pytest.raises(ProviderError, match="True"):
        interpreter.step()


def test_a_subclass_step_is_not_replaced_by_the_plain_callable_path() -> None:
    class Counting(Interpreter):
        calls = 0

        def step(self) -> Transition | None:
            self.calls += 1
            return super().step()

    interpreter = Counting(small_machine([("A", "B", "Button")]), inputs=lambda t: {"Button": 1})
    assert interpreter.step() is not None
    assert (interpreter.calls, interpreter.state) == (1, "B")


class _Centimetres(int):
    """An int subclass: not a number reading (S17 takes ``int`` and ``float`` themselves)."""


_READINGS = st.one_of(
    st.integers(-1000, 2_000_000), st.integers(), st.floats(), st.booleans(),
    st.integers(0, 400).map(_Centimetres), st.text(max_size=3), st.none(),
    st.sampled_from([0, 0.0, -0.0, 0.5, 399.5, 400, 400.0, 2, 10**6, 10**6 + 1]))


@pytest.mark.parametrize(("low", "high"), [(0, 400), (0.5, 399.5), (2, 10**6)])
@given(reading=_READINGS)
def test_the_generated_decoder_takes_exactly_the_readings_of_a_number_inputs_range(
        low: float, high: float, reading: object) -> None:
    """The generated decoder writes a number input's range check out (S17) instead of asking
    its NumberDomain: it takes exactly the readings the domain holds, each as itself, and
    refuses every other (KeyError: the full decode then names the problem)."""
    machine = sonar_with_range(low=low, high=high)
    compiled = compile_machine(machine)
    answer = {item.name: item.default for item in machine.inputs} | {"Distance": reading}
    index = compiled.input_names.index("Distance")
    try:
        raw, values = compiled.decode_known({}, answer)
    except KeyError:
        taken = False
    else:
        taken = True
        assert values[index] is reading
        assert raw["Distance"] is reading
    assert taken is ((type(reading), reading) in compiled.decoders["Distance"])
