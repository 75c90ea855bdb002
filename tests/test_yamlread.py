"""Strict YAML reading: what is refused (with where), how scalars resolve, where things are."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fsm_engine.errors import Diagnostic, MachineError
from fsm_engine.yamlread import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    ScalarInfo,
    read_yaml_bytes,
    read_yaml_file,
    read_yaml_text,
    resolve_scalar,
)


def refusal(text: str | bytes) -> list[Diagnostic]:
    read = read_yaml_bytes if isinstance(text, bytes) else read_yaml_text
    with pytest.raises(MachineError) as caught:
        read(text, "m.yaml")  # type: ignore[arg-type]
    return list(caught.value.diagnostics)


def where(diagnostic: Diagnostic) -> tuple[str, int | None, int | None]:
    return (diagnostic.code, diagnostic.location.line, diagnostic.location.col)


def test_duplicate_key_is_refused_at_the_second_key() -> None:
    (found,) = refusal("a: 1\nb:\n  c: 1\n  c: 2\n")
    assert where(found) == ("E005", 4, 3)
    assert "line 3" in (found.hint or "")


def test_anchor_and_alias_are_refused() -> None:
    found = refusal("a: &x 1\nb: *x\n")
    assert [where(d) for d in found] == [("E006", 1, 4), ("E006", 2, 4)]


def test_anchor_and_alias_messages_name_them() -> None:
    found = refusal("a: &x 1\nb: *x\n")
    assert [d.message for d in found] == [
        "anchors (&x) are not supported",
        "aliases (*x) are not supported",
    ]


@pytest.mark.parametrize("key", ["0", "true", "null", "1.5", "[1, 2]", "{a: 1}", "? [x]"])
def test_keys_that_are_not_text_are_refused(key: str) -> None:
    text = f"{key}: x\nok: 1\n" if not key.startswith("?") else f"{key}\n: x\nok: 1\n"
    (found,) = refusal(text)
    assert where(found) == ("E008", 1, 1 if not key.startswith("?") else 3)


def test_quoted_number_key_is_text() -> None:
    assert read_yaml_text("'0': x\n", "m.yaml").data == {"0": "x"}


@pytest.mark.parametrize("text", ["a: !!str 1\n", "a: !custom x\n", "a: !!map {b: 1}\n"])
def test_explicit_tags_are_refused(text: str) -> None:
    assert [where(d) for d in refusal(text)] == [("E009", 1, 4)]


def test_second_document_is_refused() -> None:
    assert [where(d) for d in refusal("a: 1\n---\nb: 2\n")] == [("E010", 2, 1)]


@pytest.mark.parametrize("text", ["", "# only a comment\n", "- 1\n", "just text\n", "42\n"])
def test_top_level_must_be_a_mapping(text: str) -> None:
    assert [d.code for d in refusal(text)] == ["E010"]


def test_nesting_deeper_than_the_limit_is_refused() -> None:
    ok = "a: " + "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1) + "\n"
    read_yaml_text(ok, "m.yaml")
    deep = "a: " + "[" * MAX_DEPTH + "]" * MAX_DEPTH + "\n"
    assert [where(d) for d in refusal(deep)] == [("E007", 1, 4 + MAX_DEPTH - 1)]


def test_syntax_error_has_the_problem_position() -> None:
    (found,) = refusal("a: 1\nb: [1, 2\nc: 3\n")
    assert found.code == "E004"
    assert found.location.line == 3


def test_unprintable_character_is_a_syntax_error_with_position() -> None:
    (found,) = refusal("a: 1\nb: x\x07y\n")
    assert where(found) == ("E004", 2, 5)
    assert "U+0007" in found.message


def test_non_utf8_byte_is_refused_at_its_line_and_column() -> None:
    (found,) = refusal("a: 1\nb: é\xff\n".encode("latin-1").replace(b"\xe9", "é".encode()))
    assert where(found) == ("E003", 2, 5)


def test_utf8_bom_is_accepted_and_columns_ignore_it() -> None:
    doc = read_yaml_bytes(b"\xef\xbb\xbfa: x\n", "m.yaml")
    assert doc.data == {"a": "x"}
    assert doc.values[("a",)].col == 4
    assert read_yaml_text("\ufeffa: x\n", "m.yaml").values[("a",)].col == 4


def test_too_large_is_refused_before_parsing() -> None:
    assert [d.code for d in refusal(b"a: 1\n" + b"#" * MAX_FILE_BYTES)] == ["E002"]
    assert [d.code for d in refusal("a: " + "x" * MAX_FILE_BYTES)] == ["E002"]


def test_missing_file_is_e001_named_as_given(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(MachineError) as caught:
        read_yaml_file(missing)
    (found,) = caught.value.diagnostics
    assert found.code == "E001"
    assert found.location.file == str(missing)


def test_directory_is_e001(tmp_path: Path) -> None:
    with pytest.raises(MachineError) as caught:
        read_yaml_file(tmp_path)
    assert [d.code for d in caught.value.diagnostics] == ["E001"]


def test_several_problems_are_reported_together_in_file_order() -> None:
    found = refusal("a: 1\na: 2\nb: &x 3\n0: y\n")
    assert [d.code for d in found] == ["E005", "E006", "E008"]


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("true", True),
        ("True", True),
        ("TRUE", True),
        ("false", False),
        ("FALSE", False),
        ("null", None),
        ("~", None),
        ("", None),
        ("12", 12),
        ("-3", -3),
        ("0x1F", 31),
        ("0o17", 15),
        ("1.5", 1.5),
        ("1e3", 1000.0),
        (".inf", math.inf),
        ("-.Inf", -math.inf),
    ],
)
def test_yaml_12_core_schema_resolution(text: str, value: object) -> None:
    resolved = resolve_scalar(text)
    assert resolved == value
    assert type(resolved) is type(value)


@pytest.mark.parametrize(
    "text", ["on", "off", "On", "Off", "yes", "no", "Yes", "NO", "y", "n", "1_000", "3s", "0b1"]
)
def test_yaml_11_booleans_and_other_forms_stay_text(text: str) -> None:
    assert resolve_scalar(text) == text


def test_a_yaml_11_directive_does_not_bring_back_yaml_11_booleans() -> None:
    doc = read_yaml_text("%YAML 1.1\n---\na: on\nb: yes\nc: Off\n", "m.yaml")
    assert doc.data == {"a": "on", "b": "yes", "c": "Off"}


def test_nan_resolves_to_nan() -> None:
    value = resolve_scalar(".nan")
    assert isinstance(value, float)
    assert math.isnan(value)


def test_quoted_scalars_are_always_text() -> None:
    doc = read_yaml_text("a: '1'\nb: \"true\"\nc: 'null'\nd: |\n  1\n", "m.yaml")
    assert doc.data == {"a": "1", "b": "true", "c": "null", "d": "1\n"}


def test_values_keys_and_scalar_styles_are_recorded() -> None:
    text = "top:\n  list:\n    - {g: plain text}\n    - g: 'quoted'\n    - g: |\n        block\n"
    doc = read_yaml_text(text, "m.yaml")
    assert doc.keys[("top", "list")].line == 2
    assert doc.keys[("top", "list")].col == 3
    assert (doc.values[("top", "list", 0)].line, doc.values[("top", "list", 0)].col) == (3, 7)
    assert (doc.values[("top", "list", 0, "g")].line, doc.values[("top", "list", 0, "g")].col) == (
        3,
        11,
    )
    assert doc.scalars[("top", "list", 0, "g")] == ScalarInfo(None, verbatim=True)
    assert doc.scalars[("top", "list", 1, "g")] == ScalarInfo("'", verbatim=True)
    assert doc.scalars[("top", "list", 1, "g")].value_offset == 1
    assert doc.scalars[("top", "list", 2, "g")].value_offset is None
    assert doc.values[("top", "list", 1, "g")].path == ("top", "list", 1, "g")


def test_escapes_and_folding_are_not_verbatim() -> None:
    doc = read_yaml_text('a: "x\\ty"\nb: one\n  two\n', "m.yaml")
    assert doc.data == {"a": "x\ty", "b": "one two"}
    assert not doc.scalars[("a",)].verbatim
    assert not doc.scalars[("b",)].verbatim


def test_missing_value_location_falls_back_to_nearest_ancestor() -> None:
    doc = read_yaml_text("a:\n  b: 1\n", "m.yaml")
    found = doc.value_location(("a", "c", "d"))
    assert (found.line, found.col, found.path) == (2, 3, ("a", "c", "d"))
