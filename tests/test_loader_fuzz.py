"""No file content whatsoever makes the loader raise anything but MachineError.

The shipped machine is garbled at the byte, line and data level, and replaced by random YAML,
text and bytes; each result either loads or is refused with diagnostics. Alias bombs and deep
nesting are refused by code, without expanding or recursing. Every text of the corpus is also
read by both YAML parsers — LibYAML's and the pure-Python one — which must agree exactly: the
same data, positions and scalar styles, or the same diagnostics.
"""

from __future__ import annotations

import contextlib
import re
import tempfile
import time
from pathlib import Path
from typing import Any

import yaml
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine.documents import HAVE_LIBYAML, read_yaml_source, read_yaml_text, text_source
from fsm_engine.errors import DocumentError, MachineError
from fsm_engine.loader import load_machine, load_machine_text
from fsm_engine.model import Machine
from tests.paths import ROOT

SHIPPED = ROOT / "machines" / "obstacle_avoider.yaml"
SHIPPED_BYTES = SHIPPED.read_bytes()
SHIPPED_TEXT = SHIPPED_BYTES.decode("utf-8")
SHIPPED_DATA: dict[str, Any] = read_yaml_text(SHIPPED_TEXT, "shipped").data
CODE = re.compile(r"E[0-9]{3}")


def strict_read(text: str, *, fast: bool) -> object:
    """What the strict reader makes of ``text`` with one parser: the document or the refusal."""
    try:
        doc = read_yaml_source(text_source(text, "fuzz.yaml", "machine"), fast=fast)
    except DocumentError as exc:
        return exc.diagnostics
    # repr: NaN is not equal to itself, but prints the same
    return repr(doc.data), doc.values, doc.keys, doc.scalars


def assert_parsers_agree(text: str) -> None:
    """LibYAML's parser and the pure-Python one give the same document or diagnostics."""
    assert strict_read(text, fast=True) == strict_read(text, fast=False)


def test_the_fast_parser_is_used_when_libyaml_is_installed() -> None:
    assert bool(yaml.__with_libyaml__) == HAVE_LIBYAML


def outcome_of_text(text: str) -> Machine | MachineError:
    """Load ``text``; a MachineError is returned, any other exception fails the test."""
    assert_parsers_agree(text)
    try:
        return load_machine_text(text, "fuzz.yaml")
    except MachineError as exc:
        check_refusal(exc, "fuzz.yaml")
        return exc


def outcome_of_bytes(data: bytes) -> Machine | MachineError:
    """Write ``data`` to a file and load it by path."""
    with contextlib.suppress(UnicodeDecodeError):  # else refused before any parser sees it
        assert_parsers_agree(data.decode("utf-8-sig"))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzz.yaml"
        path.write_bytes(data)
        try:
            return load_machine(path)
        except MachineError as exc:
            check_refusal(exc, str(path))
            return exc


def check_refusal(exc: MachineError, source: str) -> None:
    assert exc.diagnostics, "a refusal must say why"
    for diagnostic in exc.diagnostics:
        assert CODE.fullmatch(diagnostic.code), diagnostic
        assert diagnostic.location.file == source
        assert str(diagnostic).startswith(source)


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.sampled_from(["Start", "Stop", "Forward", "after 1s", "100ms", "bool", "enum", "0", ""]),
)
yaml_values = st.recursive(
    scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=4),
        st.dictionaries(st.text(max_size=12), children, max_size=4),
    ),
    max_leaves=20,
)


@given(st.lists(st.tuples(st.integers(0, len(SHIPPED_BYTES) - 1), st.integers(1, 255)), max_size=8))
def test_byte_flips(flips: list[tuple[int, int]]) -> None:
    data = bytearray(SHIPPED_BYTES)
    for index, mask in flips:
        data[index] ^= mask
    outcome_of_bytes(bytes(data))


@given(st.integers(0, len(SHIPPED_TEXT)), st.integers(0, 200))
def test_deletions(start: int, length: int) -> None:
    outcome_of_text(SHIPPED_TEXT[:start] + SHIPPED_TEXT[start + length :])


@given(st.integers(0, len(SHIPPED_TEXT)), st.text(max_size=40))
def test_insertions(at: int, insert: str) -> None:
    outcome_of_text(SHIPPED_TEXT[:at] + insert + SHIPPED_TEXT[at:])


@given(
    st.integers(0, len(SHIPPED_TEXT)),
    st.sampled_from(["&a ", "*a", "!!str ", "---\n", "- ", ": ", "{", "]", "'", '"', "\t", "#"]),
)
def test_yaml_punctuation_insertions(at: int, insert: str) -> None:
    outcome_of_text(SHIPPED_TEXT[:at] + insert + SHIPPED_TEXT[at:])


@given(st.permutations(SHIPPED_TEXT.splitlines()), st.integers(0, 80))
def test_shuffled_lines(lines: list[str], keep: int) -> None:
    outcome_of_text("\n".join(lines[:keep]))


def paths_of(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    found = [prefix]
    if isinstance(value, dict):
        for key, sub in value.items():
            found.extend(paths_of(sub, (*prefix, key)))
    elif isinstance(value, list):
        for index, sub in enumerate(value):
            found.extend(paths_of(sub, (*prefix, index)))
    return found


SHIPPED_PATHS = paths_of(SHIPPED_DATA)[1:]


def replaced(data: Any, path: tuple[Any, ...], new: Any) -> Any:
    if not path:
        return new
    head, rest = path[0], path[1:]
    if isinstance(data, dict):
        copy = dict(data)
        copy[head] = replaced(data[head], rest, new)
        return copy
    copy_list = list(data)
    copy_list[head] = replaced(data[head], rest, new)
    return copy_list


def deleted(data: Any, path: tuple[Any, ...]) -> Any:
    head, rest = path[0], path[1:]
    if rest:
        copy: Any = dict(data) if isinstance(data, dict) else list(data)
        copy[head] = deleted(data[head], rest)
        return copy
    if isinstance(data, dict):
        return {k: v for k, v in data.items() if k != head}
    return [v for i, v in enumerate(data) if i != head]


@given(st.lists(st.tuples(st.sampled_from(SHIPPED_PATHS), yaml_values), min_size=1, max_size=4))
def test_values_replaced_by_random_structures(changes: list[tuple[tuple[Any, ...], Any]]) -> None:
    data: Any = SHIPPED_DATA
    for path, new in changes:
        try:
            data = replaced(data, path, new)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier change removed this path
    outcome_of_text(yaml.safe_dump(data, allow_unicode=True))


@given(st.lists(st.sampled_from(SHIPPED_PATHS), min_size=1, max_size=4))
def test_parts_deleted(paths: list[tuple[Any, ...]]) -> None:
    data: Any = SHIPPED_DATA
    for path in paths:
        try:
            data = deleted(data, path)
        except (KeyError, IndexError, TypeError):
            continue
    outcome_of_text(yaml.safe_dump(data))


@given(yaml_values)
def test_random_yaml_documents(value: Any) -> None:
    outcome_of_text(yaml.safe_dump(value, allow_unicode=True))


@given(st.text(max_size=300))
def test_random_text(text: str) -> None:
    outcome_of_text(text)


@given(st.binary(max_size=300))
def test_random_bytes(data: bytes) -> None:
    outcome_of_bytes(data)


def billion_laughs() -> str:
    lines = ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for previous, name in zip("abcdefgh", "bcdefghi", strict=True):
        lines.append(f"{name}: &{name} [" + ",".join([f"*{previous}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def test_alias_bomb_is_refused_without_expansion() -> None:
    bomb = billion_laughs()
    assert len(bomb.encode()) < 900
    started = time.perf_counter()
    outcome = outcome_of_text(bomb)
    elapsed = time.perf_counter() - started
    assert isinstance(outcome, MachineError)
    assert {d.code for d in outcome.diagnostics} == {"E006"}
    assert elapsed < 30  # a hang guard, not a speed claim: expanding it takes minutes and gigabytes


def test_ten_thousand_deep_sequences_are_refused() -> None:
    started = time.perf_counter()
    outcome = outcome_of_text("a: " + "[" * 10_000 + "]" * 10_000 + "\n")
    assert isinstance(outcome, MachineError)
    assert [d.code for d in outcome.diagnostics] == ["E007"]
    assert time.perf_counter() - started < 30  # a hang guard, not a speed claim


def test_ten_thousand_deep_mappings_are_refused() -> None:
    outcome = outcome_of_text("{a: " * 10_000 + "}" * 10_000 + "\n")
    assert isinstance(outcome, MachineError)
    assert [d.code for d in outcome.diagnostics] == ["E007"]


def test_unclosed_deep_nesting_is_refused() -> None:
    outcome = outcome_of_text("a: " + "[" * 10_000)
    assert isinstance(outcome, MachineError)
    assert [d.code for d in outcome.diagnostics] == ["E007"]


def test_huge_integer_does_not_escape() -> None:
    outcome_of_text(SHIPPED_TEXT.replace("default: 1", "default: " + "9" * 5000))
    outcome_of_text(SHIPPED_TEXT.replace("tick: 100ms", "tick: " + "9" * 5000 + "s"))


def test_shipped_machine_still_loads() -> None:
    assert isinstance(outcome_of_bytes(SHIPPED_BYTES), Machine)
