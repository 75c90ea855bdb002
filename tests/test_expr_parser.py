"""The guard parser: grammar, precedence, spans, durations and every syntax error code."""

from __future__ import annotations

import pickle
import re
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from fsm_engine.errors import FsmError
from fsm_engine.expr import parser as parser_module
from fsm_engine.expr.ast import After, BoolOp, Compare, Const, Guard, Name, Not, Span, walk
from fsm_engine.expr.parser import (
    KEYWORDS,
    MAX_GUARD_DEPTH,
    MAX_GUARD_LENGTH,
    DurationError,
    GuardProblem,
    GuardSyntaxError,
    parse_duration_ms,
    parse_guard,
)
from fsm_engine.expr.render import to_text
from tests.expr_strategies import NO_SPAN, guards, orders, shape
from tests.paths import ROOT


def problem(text: str) -> GuardProblem:
    with pytest.raises(GuardSyntaxError) as info:
        parse_guard(text)
    return info.value.problem


# -- constructs ---------------------------------------------------------------------------


def test_bare_name_is_a_name_node_with_its_span() -> None:
    assert parse_guard("Obstacle_detector") == Name("Obstacle_detector", Span(0, 17))


def test_true_and_false_are_constants() -> None:
    assert parse_guard("true") == Const(True, Span(0, 4))
    assert parse_guard(" false ") == Const(False, Span(1, 6))


@pytest.mark.parametrize(
    ("text", "ms"),
    [
        ("after 100ms", 100),
        ("after 0.5s", 500),
        ("after 3s", 3000),
        ("after 1.25s", 1250),
        ("after 0s", 0),
        ("after 0ms", 0),
        ("after 1.0ms", 1),
        ("after 007s", 7000),
    ],
)
def test_after_reads_the_duration_in_milliseconds(text: str, ms: int) -> None:
    assert parse_guard(text) == After(ms, Span(0, len(text)))


def test_compare_keeps_name_op_value_and_their_spans() -> None:
    node = parse_guard("Rnd_num_generator == 1")
    assert node == Compare("Rnd_num_generator", "==", 1, Span(0, 22), Span(0, 17), Span(21, 22))


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("x == true", True),
        ("x == false", False),
        ("x == 0", 0),
        ("x == -12", -12),
        ("x == Stop", "Stop"),
        ("x == True", "True"),
        ("x==-0", 0),
    ],
)
def test_compare_values_keep_their_type(text: str, value: object) -> None:
    node = parse_guard(text)
    assert isinstance(node, Compare)
    assert type(node.value) is type(value)
    assert node.value == value


def test_not_equal_operator() -> None:
    node = parse_guard("Mode != Idle")
    assert isinstance(node, Compare)
    assert node.op == "!="


def test_operators_need_no_surrounding_spaces() -> None:
    assert shape(parse_guard("(a==1)and(not b)")) == shape(parse_guard("( a == 1 ) and ( not b )"))


def test_unicode_identifiers_are_names() -> None:
    assert parse_guard("état == prêt") == Compare(
        "état", "==", "prêt", Span(0, 12), Span(0, 4), Span(8, 12)
    )


def test_python_keywords_are_plain_names() -> None:
    """Only the guard language's own words are reserved; 'if' or 'import' are just names."""
    assert parse_guard("import") == Name("import", Span(0, 6))


def test_tabs_and_newlines_separate_tokens() -> None:
    assert shape(parse_guard("a\tand\nb")) == ("and", (("name", "a"), ("name", "b")))


# -- precedence and flattening --------------------------------------------------------------


def test_and_binds_tighter_than_or() -> None:
    assert shape(parse_guard("a or b and c")) == (
        "or",
        (("name", "a"), ("and", (("name", "b"), ("name", "c")))),
    )
    assert shape(parse_guard("a and b or c")) == (
        "or",
        (("and", (("name", "a"), ("name", "b"))), ("name", "c")),
    )


def test_not_binds_tighter_than_and() -> None:
    assert shape(parse_guard("not a and b")) == (
        "and",
        (("not", ("name", "a")), ("name", "b")),
    )


def test_not_applies_to_a_whole_comparison() -> None:
    assert shape(parse_guard("not x == 1")) == ("not", ("compare", "x", "==", "int", 1))


def test_not_not_nests() -> None:
    assert shape(parse_guard("not not a")) == ("not", ("not", ("name", "a")))


def test_chains_flatten_into_one_boolop() -> None:
    node = parse_guard("a and b and c")
    assert isinstance(node, BoolOp)
    assert node.op == "and"
    assert [n.name for n in node.operands if isinstance(n, Name)] == ["a", "b", "c"]
    assert shape(parse_guard("a or b or c or d")) == (
        "or",
        tuple(("name", x) for x in "abcd"),
    )


def test_parentheses_still_group() -> None:
    assert shape(parse_guard("(a and b) and c")) == (
        "and",
        (("and", (("name", "a"), ("name", "b"))), ("name", "c")),
    )
    assert shape(parse_guard("a and (b or c)")) == (
        "and",
        (("name", "a"), ("or", (("name", "b"), ("name", "c")))),
    )


def test_redundant_parentheses_make_no_node() -> None:
    assert parse_guard("((a))") == Name("a", Span(2, 3))


def test_example_guard_from_the_obstacle_avoider() -> None:
    assert shape(parse_guard("after 0.5s and Rnd_num_generator == 1")) == (
        "and",
        (("after", 500), ("compare", "Rnd_num_generator", "==", "int", 1)),
    )


MACHINES = sorted((ROOT / "machines").glob("*.yaml"))


@pytest.mark.parametrize("path", MACHINES, ids=lambda p: p.name)
def test_every_guard_in_the_example_machines_parses_and_renders_back(path: Path) -> None:
    document = yaml.safe_load(path.read_text(encoding="utf-8"))
    texts = [t["guard"] for t in document.get("transitions", []) if isinstance(t.get("guard"), str)]
    assert texts
    for text in texts:
        guard = parse_guard(text)
        assert shape(parse_guard(to_text(guard))) == shape(guard)


# -- spans ---------------------------------------------------------------------------------


def test_spans_of_composite_nodes_include_operands_and_parentheses() -> None:
    text = "(a or b) and not (c)"
    node = parse_guard(text)
    assert isinstance(node, BoolOp)
    assert node.span == Span(0, len(text))
    inner, negation = node.operands
    assert inner.span == Span(1, 7)  # 'a or b', without its own parentheses
    assert isinstance(negation, Not)
    assert text[negation.span.start : negation.span.end] == "not (c)"
    assert negation.operand.span == Span(18, 19)


def test_after_span_covers_keyword_and_duration() -> None:
    text = "x and after 250ms"
    node = parse_guard(text)
    assert isinstance(node, BoolOp)
    after = node.operands[1]
    assert text[after.span.start : after.span.end] == "after 250ms"


@given(guards())
def test_every_span_covers_the_canonical_text_of_its_node(guard: Guard) -> None:
    text = to_text(guard)
    for node in walk(parse_guard(text)):
        assert text[node.span.start : node.span.end] == to_text(node)
        if isinstance(node, Compare):
            assert text[node.name_span.start : node.name_span.end] == node.name
            assert node.value_span.end == node.span.end


# -- round trip --------------------------------------------------------------------------


@given(guards())
def test_rendered_guards_parse_back_to_the_same_structure(guard: Guard) -> None:
    assert shape(parse_guard(to_text(guard))) == shape(guard)


@given(guards())
def test_canonical_text_is_a_fixed_point(guard: Guard) -> None:
    text = to_text(guard)
    assert to_text(parse_guard(text)) == text


# -- syntax errors (E301) and their hints ----------------------------------------------------


def test_single_equals_in_the_spec_example_points_at_the_equals_sign() -> None:
    text = "after 0.5s and Rnd_num_generator = 1"
    got = problem(text)
    assert got.code == "E301"
    assert got.offset == text.index("=") == 33
    assert got.message == "unexpected '='"
    assert got.hint == "did you mean '=='?"


def test_error_str_has_one_based_column_message_and_hint() -> None:
    with pytest.raises(GuardSyntaxError) as info:
        parse_guard("a = 1")
    assert str(info.value) == "col 3: unexpected '='; did you mean '=='?"


def test_error_is_a_value_error_and_an_fsm_error_and_pickles() -> None:
    with pytest.raises(GuardSyntaxError) as info:
        parse_guard("a &&")
    err = info.value
    assert isinstance(err, ValueError)
    assert isinstance(err, FsmError)
    assert pickle.loads(pickle.dumps(err)).problem == err.problem  # noqa: S301 - our own object


@pytest.mark.parametrize(
    ("text", "offset", "hint"),
    [
        ("a && b", 2, "did you mean 'and'?"),
        ("a & b", 2, "did you mean 'and'?"),
        ("a || b", 2, "did you mean 'or'?"),
        ("a | b", 2, "did you mean 'or'?"),
        ("!a", 0, "did you mean 'not'?"),
        ("a <> 1", 2, "did you mean '!='?"),
        ("x is true", 2, "did you mean '==' or '!='?"),
        ("a AND b", 2, "keywords are lower-case: did you mean 'and'?"),
        ("a Or b", 2, "keywords are lower-case: did you mean 'or'?"),
        ("NOT a", 0, "keywords are lower-case: did you mean 'not'?"),
        ("AFTER 3s", 0, "keywords are lower-case: did you mean 'after'?"),
        ("3s", 0, "did you mean 'after 3s'?"),
        ("f(x)", 1, "guards cannot call anything"),
        ("1 < a", 0, "write the input first, e.g. 'Distance > 20' for '20 < Distance'"),
        ("a < b", 4, "expected a number after '<', e.g. '< 20'"),
        ("x == 'Stop'", 5, "values are written without quotes, e.g. Mode == Idle"),
        ("x == - 1", 5, "write a negative number without a space, e.g. -1"),
    ],
)
def test_common_slips_get_a_hint(text: str, offset: int, hint: str) -> None:
    got = problem(text)
    assert (got.code, got.offset, got.hint) == ("E301", offset, hint)


def test_bang_equals_is_an_operator_not_a_slip() -> None:
    assert isinstance(parse_guard("a != 1"), Compare)


@pytest.mark.parametrize("text", ["", "   ", "\t\n"])
def test_empty_guard(text: str) -> None:
    got = problem(text)
    assert (got.code, got.message, got.offset) == ("E301", "guard is empty", 0)


def test_missing_close_paren_points_at_the_end() -> None:
    got = problem("(a and (b or c)")
    assert (got.code, got.message, got.offset) == ("E301", "missing ')'", 15)
    assert got.hint == "the '(' at col 1 is never closed"


def test_unmatched_close_paren() -> None:
    got = problem("a and b)")
    assert (got.code, got.message, got.offset) == ("E301", "unmatched ')'", 7)


def test_empty_parentheses() -> None:
    got = problem("()")
    assert (got.code, got.offset, got.message) == ("E301", 1, "unexpected ')'")


@pytest.mark.parametrize(
    ("text", "offset", "message"),
    [
        ("a and", 5, "unexpected end of guard"),
        ("a or or b", 5, "unexpected 'or'"),
        ("and a", 0, "unexpected 'and'"),
        ("a b", 2, "unexpected 'b'"),
        ("x ==", 4, "unexpected end of guard"),
        ("x == and", 5, "unexpected 'and'"),
        ("x == not", 5, "unexpected 'not'"),
        ("x == 1.5.2", 5, "unexpected '1.5.2'"),
        ("x == 1 == 2", 7, "unexpected '=='"),
        ("== 1", 0, "unexpected '=='"),
        ("1", 0, "unexpected '1'"),
        ("not", 3, "unexpected end of guard"),
        ("after", 5, "unexpected end of guard"),
        ("after x", 6, "unexpected 'x'"),
        ("after (3s)", 6, "unexpected '('"),
        ("a.b", 1, "unexpected character '.'"),
        ("a\x00", 1, "unexpected character U+0000"),
        ("a\u200bb", 1, "unexpected character U+200B"),
    ],
)
def test_syntax_errors_point_at_the_first_bad_token(text: str, offset: int, message: str) -> None:
    got = problem(text)
    assert (got.code, got.offset, got.message) == ("E301", offset, message)


def test_the_first_problem_in_the_text_wins() -> None:
    """A bad character later on does not hide an earlier grammar error."""
    assert problem("and $").offset == 0
    assert problem("a $ and").offset == 2


@pytest.mark.parametrize("keyword", sorted(KEYWORDS - {"true", "false"}))
def test_keywords_are_not_values(keyword: str) -> None:
    assert problem(f"x == {keyword}").code == "E301"


@pytest.mark.parametrize("keyword", ["and", "or", "after"])
def test_keywords_are_not_names(keyword: str) -> None:
    assert problem(keyword).code == "E301"


def test_keywords_are_case_sensitive_so_capitalised_ones_are_names() -> None:
    assert parse_guard("TRUE") == Name("TRUE", Span(0, 4))


# -- durations (E307) ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "hint"),
    [
        ("after 3sec", "write 3s"),
        ("after 3 s", "write 3s"),
        ("after 100 ms", "write 100ms"),
        ("after 3S", "write 3s"),
        ("after 100MS", "write 100ms"),
        ("after 2min", "write 120s"),
        ("after 1.5h", "write 5400s"),
        ("after 0.5seconds", "write 0.5s"),
        ("after 3", "write 3s or 3ms"),
        ("after -3s", "write 3s"),
        ("after .5s", "write 0.5s"),
        ("after 3x", "the units are s and ms: write 3s or 3ms"),
        ("after 0.0005s", "durations count whole milliseconds; write e.g. 1ms"),
        ("after 2.5ms", "durations count whole milliseconds; write e.g. 2ms"),
    ],
)
def test_bad_durations_are_e307_at_the_number_with_a_hint(text: str, hint: str) -> None:
    got = problem(text)
    assert (got.code, got.offset, got.hint) == ("E307", 6, hint)


def test_not_whole_milliseconds_message() -> None:
    assert problem("after 0.0005s").message == (
        "bad duration '0.0005s': not a whole number of milliseconds"
    )


@pytest.mark.parametrize(
    ("text", "ms"),
    [
        ("100ms", 100),
        ("0.5s", 500),
        ("3s", 3000),
        ("1.25s", 1250),
        ("0s", 0),
        ("0.001s", 1),
        ("12345678901234567890ms", 12345678901234567890),
    ],
)
def test_parse_duration_ms(text: str, ms: int) -> None:
    assert parse_duration_ms(text) == ms


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("3sec", "write 3s"),
        ("3 s", "write 3s"),
        ("0.0005s", "whole number of milliseconds"),
        ("", "empty"),
        ("ms", "not a duration"),
        ("100", "needs a unit"),
        (" 100ms", "no space"),
        ("-1s", "negative"),
        ("1e3ms", "unknown unit"),
        ("\u0661\u0660\u0660ms", "not a duration"),
    ],
)
def test_parse_duration_ms_errors_say_what_to_write(text: str, fragment: str) -> None:
    with pytest.raises(ValueError, match=fragment):
        parse_duration_ms(text)


def test_duration_error_keeps_message_and_hint_apart_and_pickles() -> None:
    with pytest.raises(DurationError) as info:
        parse_duration_ms("0.0005s")
    err = info.value
    assert err.message == "bad duration '0.0005s': not a whole number of milliseconds"
    assert err.hint == "durations count whole milliseconds; write e.g. 1ms"
    assert str(err) == f"{err.message}; {err.hint}"
    assert isinstance(err, FsmError)
    copy = pickle.loads(pickle.dumps(err))  # noqa: S301 - our own object
    assert (copy.message, copy.hint) == (err.message, err.hint)


@pytest.mark.parametrize("text", ["9" * 5000 + "s", "0." + "5" * 5000 + "s", "9" * 601 + "ms"])
def test_parse_duration_ms_refuses_absurdly_long_numbers_as_a_duration_error(text: str) -> None:
    with pytest.raises(DurationError, match="the number is too long"):
        parse_duration_ms(text)


def test_parse_duration_ms_reads_long_numbers_up_to_the_limit() -> None:
    assert parse_duration_ms("9" * 600 + "ms") == int("9" * 600)


def test_parse_duration_ms_refuses_non_text() -> None:
    with pytest.raises(ValueError, match="text like 100ms"):
        parse_duration_ms(100)  # type: ignore[arg-type]


@given(st.integers(0, 10**12))
def test_parse_duration_ms_reads_every_whole_ms_and_second(n: int) -> None:
    assert parse_duration_ms(f"{n}ms") == n
    assert parse_duration_ms(f"{n}s") == n * 1000


# -- limits (E305, E306) ----------------------------------------------------------------------


def test_guard_at_the_length_limit_is_fine_one_over_is_e305() -> None:
    text = "a" * MAX_GUARD_LENGTH
    assert parse_guard(text) == Name(text, Span(0, MAX_GUARD_LENGTH))
    got = problem(text + "a")
    assert (got.code, got.offset) == ("E305", MAX_GUARD_LENGTH)
    assert "1001 characters" in got.message


def test_very_long_input_is_refused_before_tokenizing(monkeypatch: pytest.MonkeyPatch) -> None:
    def tokenize(text: str) -> object:
        raise AssertionError("a guard over the length limit must not be tokenized")

    monkeypatch.setattr(parser_module, "_tokenize", tokenize)
    assert problem("(" * 10_000_000).code == "E305"


def _nested(kind: str, levels: int) -> str:
    if kind == "parens":
        return "(" * levels + "a" + ")" * levels
    return "not " * levels + "a"


@pytest.mark.parametrize("kind", ["parens", "not"])
def test_nesting_up_to_the_limit_is_fine(kind: str) -> None:
    guard = parse_guard(_nested(kind, MAX_GUARD_DEPTH))
    nots = sum(isinstance(node, Not) for node in walk(guard))
    assert nots == (MAX_GUARD_DEPTH if kind == "not" else 0)
    assert [node.name for node in walk(guard) if isinstance(node, Name)] == ["a"]


@pytest.mark.parametrize("kind", ["parens", "not"])
def test_nesting_past_the_limit_is_e306(kind: str) -> None:
    got = problem(_nested(kind, MAX_GUARD_DEPTH + 1))
    assert got.code == "E306"


def test_and_or_chains_count_towards_depth() -> None:
    # 31 parentheses around 'a and b' is 32 levels; one more paren level is too deep.
    ok = "(" * 31 + "a and b" + ")" * 31
    parse_guard(ok)
    assert problem("(" + ok + ")").code == "E306"
    assert problem("(" * 31 + "a and (b or c)" + ")" * 31).code == "E306"


def test_too_deep_points_at_the_first_opening_past_the_limit() -> None:
    got = problem("(" * 40 + "a" + ")" * 40)
    assert got.offset == MAX_GUARD_DEPTH


@pytest.mark.parametrize(
    "text",
    ["(" * 999, "not " * 249 + "a", "(" * 500 + "a" + ")" * 499, "( not " * 166],
)
def test_deep_input_is_refused_at_the_limit_without_recursion_error(text: str) -> None:
    # The parser stops at the first level past the limit: the problem points there, not at
    # the end of the text, so the work done is bounded by the limit, not by the input.
    got = problem(text)
    assert got.code == "E306"
    assert got.offset < len("( not ") * (MAX_GUARD_DEPTH + 1)


# -- any text at all -----------------------------------------------------------------------


def _parse_or_problem(text: str) -> Guard | GuardProblem:
    """The guard, or the problem if it is a GuardSyntaxError; anything else propagates."""
    try:
        return parse_guard(text)
    except GuardSyntaxError as err:
        return err.problem


_TOKENS = [
    "(",
    ")",
    "not",
    "and",
    "or",
    "after",
    "true",
    "false",
    "==",
    "!=",
    "=",
    "a",
    "Rnd",
    "1",
    "-2",
    "3s",
    "0.5s",
    "100ms",
    "3sec",
    "&&",
    "!",
    " ",
    "AND",
    "x.y",
    "'",
]


@settings(max_examples=500)
@given(st.text())
def test_any_text_parses_or_raises_guard_syntax_error(text: str) -> None:
    got = _parse_or_problem(text)
    if isinstance(got, GuardProblem):
        assert 0 <= got.offset <= len(text)
        assert got.code in {"E301", "E305", "E306", "E307"}


@settings(max_examples=1000)
@given(st.lists(st.sampled_from(_TOKENS), max_size=40).map(" ".join))
def test_any_token_soup_parses_or_raises_guard_syntax_error(text: str) -> None:
    got = _parse_or_problem(text)
    if isinstance(got, GuardProblem):
        assert 0 <= got.offset <= len(text)
    else:
        assert shape(parse_guard(to_text(got))) == shape(got)


def test_non_text_is_a_type_error() -> None:
    with pytest.raises(TypeError, match="must be str"):
        parse_guard(True)  # type: ignore[arg-type]


@pytest.mark.parametrize(("guard", "written", "hint"), [
    ("after 0.5 s", "'0.5 s': no space is allowed inside a duration", "write 0.5s"),
    ("after 3 s", "'3 s': no space is allowed inside a duration", "write 3s"),
    ("after 0.5 ms", "'0.5 ms': not a whole number of milliseconds",
     "durations count whole milliseconds; write e.g. 1ms"),
    ("after 0.5 parsecs", "'0.5 parsecs': unknown unit 'parsecs'",
     "the units are s and ms: write 0.5s or 500ms"),
    ("after 0.5", "'0.5': the duration needs a unit", "write 0.5s or 500ms"),
])
def test_every_malformed_duration_names_what_was_written_and_a_valid_spelling(
        guard: str, written: str, hint: str) -> None:
    """Issue #9: each message quotes the duration as written; each hint parses."""
    with pytest.raises(GuardSyntaxError) as caught:
        parse_guard(guard)
    assert caught.value.problem.message == f"bad duration {written}"
    assert caught.value.problem.hint == hint
    for spelling in re.findall(r"[0-9.]+m?s\b", hint):
        parse_guard(f"after {spelling}")  # every suggestion is itself valid


@given(st.lists(orders(), min_size=1, max_size=4), st.sampled_from(["and", "or"]))
def test_orderings_and_decimals_render_and_parse_back(parts: list[Guard], op: str) -> None:
    """S17: 'Distance < 20', 'x >= -3.5' round-trip through the canonical text."""
    guard: Guard = parts[0] if len(parts) == 1 else BoolOp(
        op, tuple(parts), NO_SPAN)  # type: ignore[arg-type]
    assert shape(parse_guard(to_text(guard))) == shape(guard)
