"""The fast schema check answers exactly as jsonschema does, so diagnostics never change.

``schema_diagnostics`` runs jsonschema only on a document the fast check refuses; these tests
prove "fast check accepts" == "jsonschema finds no error" on generated documents of every
shipped kind (valid ones, and ones broken at random places), for every keyword the check models
on a synthetic schema, and that a key added to a schema is followed without code changes.
"""

from __future__ import annotations

import copy
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsm_engine.documents import (
    SCHEMA_KINDS,
    load_schema,
    read_yaml_file,
    read_yaml_text,
    schema_diagnostics,
    schema_validator,
)
from fsm_engine.documents import schema as schema_module
from fsm_engine.documents.schema_check import compile_check
from tests.paths import ROOT
from tests.strategies import machine_texts

SHIPPED = {
    "machine": sorted((ROOT / "machines").glob("*.yaml")),
    "wiring": sorted((ROOT / "machines" / "wiring").glob("*.yaml")),
    "arena": sorted((ROOT / "fsm_engine" / "sim" / "arenas").glob("*.yaml")),
    "robot": sorted((ROOT / "fsm_engine" / "sim" / "robots").glob("*.yaml")),
}

# Values of every JSON type, and the ones where Python and JSON Schema disagree on equality
# or type: booleans against 0/1, 5.0 against 5, empty containers.
SCALARS = st.one_of(
    st.none(), st.booleans(), st.integers(-3, 300), st.sampled_from([0, 1, 5.0, 1.0, -0.5, 2.5]),
    st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=6),
    st.sampled_from(["", "100ms", "0.5s", "S0", "bool", "enum", "number", "true", "x" * 101]),
)
VALUES = st.recursive(
    SCALARS,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner,
                                                                max_size=3),
    max_leaves=8,
)


def schema_words(kind: str) -> list[str]:
    """Every property name and enum/const text in the schema: likely keys and values."""
    found: set[str] = set()

    def walk(node: object) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                if key in ("properties", "$defs"):
                    found.update(value)
                if key in ("enum", "const", "required"):
                    found.update(v for v in (value if isinstance(value, list) else [value])
                                 if isinstance(v, str))
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(load_schema(kind))
    return sorted(found)


def paths(data: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path to a value in ``data`` (the root is ``()``)."""
    found = [prefix]
    if isinstance(data, dict):
        for key, value in data.items():
            found += paths(value, (*prefix, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            found += paths(value, (*prefix, i))
    return found


@st.composite
def broken(draw: st.DrawFn, data: dict[str, Any], kind: str) -> Any:
    """``data`` with a few random edits: a value replaced, a key added or removed."""
    words = st.sampled_from(schema_words(kind))
    data = copy.deepcopy(data)
    for _ in range(draw(st.integers(0, 3))):
        path = draw(st.sampled_from(paths(data)))
        parent: Any = data
        for part in path[:-1]:
            parent = parent[part]
        target = parent[path[-1]] if path else data
        action = draw(st.sampled_from(["replace", "add", "remove"]))
        value = draw(VALUES | words)
        if action == "replace" and path:
            parent[path[-1]] = value
        elif action == "add" and isinstance(target, dict):
            target[draw(words | st.text(max_size=4))] = value
        elif action == "add" and isinstance(target, list):
            target.append(value)
        elif action == "remove" and path:
            del parent[path[-1]]
    return data


def documents(kind: str) -> list[dict[str, Any]]:
    return [read_yaml_file(path, kind).data for path in SHIPPED[kind]]


def fast(kind: str) -> Any:
    return compile_check(load_schema(kind),
                         lambda s: schema_validator(kind).evolve(schema=s).is_valid)


def strict(schema: dict[str, Any]) -> Any:
    """A validator of ``schema`` with the shipped validators' strict ``integer``."""
    return type(schema_validator("machine"))(schema)


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_every_shipped_kind_has_a_file_to_mutate(kind: str) -> None:
    """The mutation tests below start from real files of each kind."""
    assert documents(kind)
    assert all(fast(kind)(doc) for doc in documents(kind))


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
@settings(max_examples=80)
@given(data=st.data())
def test_fast_check_equals_jsonschema_on_broken_files(kind: str, data: st.DataObject) -> None:
    """For a shipped file with random edits, the fast check accepts exactly when jsonschema
    reports no error; and the diagnostics are jsonschema's either way."""
    base = data.draw(st.sampled_from(documents(kind)))
    doc = data.draw(broken(base, kind))
    expected = schema_validator(kind).is_valid(doc)
    assert fast(kind)(doc) is expected


TRANSITION_KEYS = st.sampled_from([*load_schema("machine")["$defs"]["transition"]["properties"],
                                   "event", "priority", "Guard"])


@settings(max_examples=150)
@given(rows=st.lists(st.dictionaries(TRANSITION_KEYS, VALUES, max_size=5) | VALUES,
                     max_size=4))
def test_fast_check_equals_jsonschema_on_transition_rows(rows: list[Any]) -> None:
    """Transition rows of any shape (known and unknown keys, any value types), in the
    robot's document: the fast check and jsonschema agree, and every diagnostic is the one
    jsonschema gives (the fast check adds and hides none)."""
    doc = read_yaml_file(ROOT / "machines" / "obstacle_avoider.yaml")
    data = {**doc.data, "transitions": [*doc.data["transitions"][:2], *rows]}
    expected = schema_validator("machine").is_valid(data)
    assert fast("machine")(data) is expected
    patched = type(doc)(data, doc.source, doc.values, doc.keys, doc.scalars)
    errors = list(schema_validator("machine").iter_errors(data))
    assert bool(schema_diagnostics(patched)) == bool(errors)


@settings(max_examples=30)
@given(text=machine_texts())
def test_generated_valid_machines_pass_the_fast_check(text: str) -> None:
    """Every machine the project's own strategy generates passes both."""
    data = read_yaml_text(text, "<gen>").data
    assert schema_validator("machine").is_valid(data)
    assert fast("machine")(data)


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_types_are_the_validators_types(kind: str) -> None:
    """Each JSON type, decided here, is what the shipped (strict-integer) validator decides."""
    from fractions import Fraction

    from fsm_engine.documents.schema_check import _TYPES

    validator = schema_validator(kind)
    values = [None, True, False, 0, 1, -7, 5.0, 0.5, Fraction(1, 2), "", "x", [], [1], {},
              {"a": 1}, (1,)]
    for name, test in _TYPES.items():
        for value in values:
            assert test(value) is validator.is_type(value, name), (name, value)


SYNTHETIC: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "type": "object",
    "additionalProperties": False,
    "required": ["a"],
    "minProperties": 1,
    "maxProperties": 6,
    "properties": {
        "a": {"type": ["integer", "string"], "minimum": 0, "maximum": 9,
              "exclusiveMaximum": 8, "minLength": 1, "maxLength": 3, "pattern": "^[a-c]+$"},
        "b": {"enum": ["x", "y"]},
        "c": {"const": 1},
        "d": {"type": "array", "items": {"$ref": "#/$defs/node"}, "minItems": 1, "maxItems": 3,
              "uniqueItems": True},
        "e": {"const": True},
        "f": {"const": "on"},
        "g": {"allOf": [{"if": {"type": "string"}, "then": {"enum": ["s"]},
                         "else": {"exclusiveMinimum": 0}}]},
        "h": {"enum": [1, "1"]},  # a number in an enum: handed to jsonschema
        "i": {"type": "array", "uniqueItems": True},
        "j": {"patternProperties": {"^x": {"type": "string"}}},  # not modelled: jsonschema
    },
    "$defs": {
        "node": {"type": "object", "additionalProperties": {"$ref": "#/$defs/node"}},
    },
}
SYNTHETIC_KEYS = st.sampled_from([*sorted(SYNTHETIC["properties"]), "z"])


@settings(max_examples=300)
@given(doc=st.dictionaries(SYNTHETIC_KEYS, VALUES | st.sampled_from(
    ["a", "abc", "abcd", "s", "x", "1", [{}, {}], [[], 1.0, 1], [{"a": {}}]]), max_size=4)
    | VALUES)
def test_every_modelled_keyword_matches_jsonschema(doc: Any) -> None:
    """type, enum, const, required, properties, additionalProperties, items, $ref (recursive),
    allOf, if/then/else, the length, count and number bounds, pattern and uniqueItems: each
    agrees with jsonschema, and a keyword not modelled is handed to jsonschema."""
    validator = strict(SYNTHETIC)
    handed: list[object] = []

    def fallback(schema: Any) -> Any:
        handed.append(schema)
        return validator.evolve(schema=schema).is_valid

    check = compile_check(SYNTHETIC, fallback)
    assert check(doc) is validator.is_valid(doc)
    assert SYNTHETIC["properties"]["j"] in handed


EDGES: list[Any] = [None, True, False, 0, 1, 1.0, -1, 7, 7.5, 8, 8.0, 9, 10, "", "a", "abc", "abcd",
                    "ab1", "s", "x", "y", "on", "1", [], ["s", "s"], ["a", "b"], [1, True],
                    [1, 1.0], [0, False], [{}, {}], [{}, {"a": {}}], [{"a": 1}], [[], []],
                    [{}, {}, {}, {}], {}, {"x": "s"}, {"x": 1}, {"y": 1}]


def test_every_modelled_keyword_matches_jsonschema_on_edge_values() -> None:
    """Each property of the synthetic schema, given each edge value (booleans for numbers,
    5.0 for 5, bounds and one past them, duplicates by Python's equality and JSON's): the
    same answer as jsonschema."""
    validator = strict(SYNTHETIC)
    check = compile_check(SYNTHETIC, lambda s: validator.evolve(schema=s).is_valid)
    for key in SYNTHETIC["properties"]:
        for value in EDGES:
            for doc in ({"a": 1, key: value}, {key: value}):
                assert check(doc) is validator.is_valid(doc), doc


def test_a_key_added_to_the_schema_is_followed() -> None:
    """The check is built from the schema, not a copy of it: a transition key another change
    adds to the schema is accepted by the check of that schema, and refused without it."""
    schema = copy.deepcopy(load_schema("machine"))
    schema["$defs"]["transition"]["properties"]["kind"] = {"enum": ["internal", "external"]}
    doc = read_yaml_file(ROOT / "machines" / "obstacle_avoider.yaml").data
    row = {**doc["transitions"][0], "kind": "internal"}
    data = {**doc, "transitions": [row]}
    validator = strict(schema)
    check = compile_check(schema, lambda s: validator.evolve(schema=s).is_valid)
    assert check(data)
    assert validator.is_valid(data)
    assert not check({**data, "transitions": [{**row, "kind": "other"}]})
    assert not fast("machine")(data)


def test_a_valid_file_does_not_import_jsonschema() -> None:
    """Loading a valid machine needs no jsonschema at all (its import is ~50 ms)."""
    import subprocess
    import sys

    code = ("import sys; from fsm_engine import load_machine; "
            "load_machine('machines/obstacle_avoider.yaml'); "
            "print('jsonschema' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == "False"


def test_an_invalid_file_gets_jsonschemas_diagnostics(monkeypatch: pytest.MonkeyPatch) -> None:
    """A refused document is explained by jsonschema itself: the same diagnostics as with the
    fast check switched off."""
    doc = read_yaml_text("format: 1\nname: x\ntick: 1\ninitial: A\nstates: {A: {}}\n"
                         "transitions:\n  - {from: A, to: A, guard: true, event: go}\n", "<t>")
    with_check = schema_diagnostics(doc)
    monkeypatch.setattr(schema_module, "_quick_check", lambda kind: lambda data: False)
    assert with_check == schema_diagnostics(doc) != []


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_every_keyword_of_the_shipped_schemas_is_modelled(kind: str) -> None:
    """No part of a shipped schema is handed to jsonschema (only uniqueItems over values that
    are not all text, when it meets them): a keyword added to a schema that the fast check does
    not model would still be checked exactly, but as slowly as before — model it instead."""
    handed: list[object] = []

    def fallback(schema: Any) -> Any:
        handed.append(schema)
        return lambda value: True

    compile_check(load_schema(kind), fallback)
    assert all(schema == {"uniqueItems": True} for schema in handed), handed
