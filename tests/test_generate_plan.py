"""fsm_engine.generate.plan: one walk of a guard asks the target for each construct (spelled
here by a recording target), values become positions type-safely, and every construct a target
cannot translate is refused at once as E530 at its guard."""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from fsm_engine import __version__, load_machine_text
from fsm_engine.codes import E530
from fsm_engine.errors import MachineError
from fsm_engine.expr.ast import Arith, Int, Name, Negate, Span
from fsm_engine.expr.parser import parse_guard
from fsm_engine.generate.plan import (
    UnsupportedError,
    expression_code,
    guard_code,
    position,
    provenance,
    random_reads,
    refuse,
    translate_guards,
)
from fsm_engine.model import Input, Machine, RandomSource, Transition, Variable
from tests.machine_texts import small_machine


class Spelling:
    """A GuardTarget that spells each construct as a readable term."""

    def after(self, ms: int) -> str:
        return f"after({ms})"

    def const(self, value: bool) -> str:
        return str(value).lower()

    def bool_input(self, item: Input, index: int, holds: bool) -> str:
        return f"{item.name}#{index}" if holds else f"!{item.name}#{index}"

    def enum_input(self, item: Input, index: int, value: int, equal: bool) -> str:
        return f"{item.name}#{index}{'==' if equal else '!='}{value}"

    def random(self, source: RandomSource, index: int, value: int, equal: bool) -> str:
        return f"draw({source.name}#{index}){'==' if equal else '!='}{value}"

    def edge(self, item: Input, index: int, rose: bool) -> str:
        return f"{'rose' if rose else 'fell'}({item.name}#{index})"

    def number_input(self, item: Input, index: int, op: str, value: int | float) -> str:
        return f"{item.name}#{index}{op}{value}"

    def variable(self, item: Variable, index: int, op: str, value: int) -> str:
        return f"{item.name}#{index}{op}{value}"

    def negate(self, code: str) -> str:
        return f"not({code})"

    def join(self, op: str, codes: Sequence[str]) -> str:
        return f"{op}({', '.join(codes)})"


@pytest.fixture(scope="module")
def machine() -> Machine:
    return small_machine([("A", "B", "Button")])


@pytest.mark.parametrize(("guard", "code"), [
    ("Button", "Button#0"),
    ("not Button", "!Button#0"),
    ("Button == false", "!Button#0"),  # one spelling per test: b == false is not b
    ("Button != false", "Button#0"),
    ("Mode == Fast", "Mode#1==1"),
    ("Mode != Slow", "Mode#1!=0"),
    ("not Mode == Fast", "Mode#1!=1"),  # a negated test flips, no extra not()
    ("Coin == 1 and after 2s", "and(draw(Coin#0)==1, after(2000))"),
    ("not (Button and Coin == 0)", "not(and(Button#0, draw(Coin#0)==0))"),
    ("true or false", "or(true, false)"),
])
def test_each_construct_is_asked_of_the_target(machine: Machine, guard: str, code: str) -> None:
    assert guard_code(parse_guard(guard), machine, Spelling()) == code


@pytest.mark.parametrize(("guard", "what"), [
    ("Coin", "random source Coin used as a condition on its own"),
    ("Mode", "enum input Mode used as a condition on its own"),
    ("Ghost == 1", "the name Ghost, which is no input or random source"),
    ("Mode == Medium", "comparison with 'Medium', which is not one of ['Slow', 'Fast']"),
    ("Button == 3", "bool input Button compared with 3"),
    ("Mode < 3", "the order comparison of Mode, which is no number input"),
])
def test_what_the_target_cannot_be_asked_is_unsupported(machine: Machine, guard: str,
                                                        what: str) -> None:
    with pytest.raises(UnsupportedError) as caught:
        guard_code(parse_guard(guard), machine, Spelling())
    assert caught.value.what == what


def test_an_expression_node_no_generator_knows_is_unsupported() -> None:
    stray = Arith("+", Int(1, Span(0, 1)), Name("x", Span(0, 1)), Span(0, 1))  # type: ignore[arg-type]
    with pytest.raises(UnsupportedError) as caught:
        expression_code(stray, str, str)
    assert caught.value.what == "the expression construct Name"
    assert expression_code(Negate(Int(2, Span(0, 1)), Span(0, 1)), str, str) == "(-2)"


def test_positions_are_compared_type_safely() -> None:
    assert position((False, True), True) == 1
    assert position(("Slow", "Fast"), "Fast") == 1
    assert position((0, 1), 1) == 1
    with pytest.raises(UnsupportedError):
        position((0, 1), True)  # True == 1 in Python, not in a guard
    with pytest.raises(UnsupportedError):
        position((False, True), 1)


def test_random_reads_are_the_sources_a_guard_may_draw_in_first_read_order() -> None:
    text = ("format: 1\nname: two\ntick: 100ms\ninitial: A\ninputs: {}\n"
            "random:\n  P: {values: [0, 1], disabled: 0}\n  Q: {values: [0, 1], disabled: 0}\n"
            "outputs:\n  Lamp: {values: [Off, On]}\n"
            "states:\n  A: {outputs: {Lamp: Off}}\n"
            "transitions:\n  - {from: A, to: A, guard: 'Q == 1 or P == 0 or Q == 0'}\n")
    two = load_machine_text(text)
    assert random_reads(two.transitions[0].guard, two) == (1, 0)
    assert random_reads(parse_guard("after 1s"), two) == ()


def test_refusals_are_e530_at_the_guard_all_at_once(machine: Machine) -> None:
    refuse(machine, "c", [])  # nothing to refuse: no error
    first = machine.transitions[0]
    with pytest.raises(MachineError) as caught:
        refuse(machine, "c", [(first, "the construct X"), (None, "the construct Y")])
    one, two = caught.value.diagnostics
    assert (one.code, one.message) == (E530, "the c generator does not support the construct X")
    assert one.location == first.guard_location
    assert two.location.file == machine.source
    assert two.hint == "run the machine with `fsm-engine run`, or leave that construct out"


def test_translate_guards_codes_every_transition_or_refuses_every_failure() -> None:
    machine = small_machine([("A", "B", "Button"), ("B", "C", "Mode == Fast"),
                             ("C", "A", "Coin == 1")])
    codes = translate_guards(machine, "x", lambda t: guard_code(t.guard, machine, Spelling()))
    assert codes == {0: "Button#0", 1: "Mode#1==1", 2: "draw(Coin#0)==1"}

    def no_enums(transition: Transition) -> str:
        if "Mode" in transition.guard_text or "Coin" in transition.guard_text:
            raise UnsupportedError(f"guard {transition.guard_text}")
        return "ok"

    with pytest.raises(MachineError) as caught:
        translate_guards(machine, "x", no_enums)
    assert [d.message for d in caught.value.diagnostics] == [
        "the x generator does not support guard Mode == Fast",
        "the x generator does not support guard Coin == 1"]


def test_the_provenance_names_the_generator_version_and_language() -> None:
    made = provenance("python", "robot.yaml", None)
    assert made.machine_file == "robot.yaml"
    assert made.sha256 == "unknown"  # a machine from text has no file bytes
    assert made.generator == f"fsm-engine {__version__} generate --lang python"
    assert provenance("c", "r.yaml", "ab" * 32).sha256 == "ab" * 32
