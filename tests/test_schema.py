"""The packaged JSON Schema: valid 2020-12, documented, strict, and in step with the loader."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from jsonschema import Draft202012Validator

from fsm_engine import loader
from fsm_engine.checks import _DURATION, check_document
from fsm_engine.schema import SCHEMA_FILE, load_schema, schema_validator, shipped_file
from fsm_engine.yamlread import DataPath, YamlDocument, read_yaml_file, read_yaml_text

# A machine that writes every key the format has, so the loader reads every one of them.
FULL_MACHINE = """\
format: 1
name: full
description: every key once
tick: 50ms
initial: Idle
inputs:
  Button: {type: bool, description: b, encoding: [{raw: 0, value: true}, {raw: 1, value: false}],
           default: 1}
  Mode: {type: enum, description: m, values: [Slow, Fast],
         encoding: [{raw: S, value: Slow}, {raw: F, value: Fast}], default: S}
  Distance: {type: number, description: d, unit: cm, range: [0, 400], default: 400}
random:
  Coin: {description: c, values: [0, 1], disabled: 0}
variables:
  Count: {description: n, range: [0, 9], initial: 0}
outputs:
  Lamp: {description: l, values: [Dark, Lit]}
safe_outputs: {Lamp: Dark}
exclusive_guards: true
states:
  Idle: {description: i, outputs: {Lamp: Dark}}
  Busy: {outputs: {Lamp: Lit}}
transitions:
  - {from: Idle, to: Busy, guard: Button and Mode == Fast and Coin == 1, description: go}
  - {from: Busy, to: Idle, guard: after 1s or Distance < 20 and Count < 9,
     actions: Count = Count + 1}
"""


def subschemas(schema: Any, where: str = "#") -> Iterator[tuple[str, dict[str, Any]]]:
    """Every declaring schema object inside ``schema``, with a JSON-pointer-ish name.

    ``if``/``then``/``else`` only narrow properties declared elsewhere, so they are skipped.
    """
    if isinstance(schema, dict):
        yield where, schema
        for key, value in schema.items():
            if isinstance(value, dict) and key in ("properties", "$defs"):
                for name, sub in value.items():
                    yield from subschemas(sub, f"{where}/{key}/{name}")
            elif isinstance(value, dict) and key not in ("if", "then", "else"):
                yield from subschemas(value, f"{where}/{key}")


def test_schema_is_a_valid_2020_12_schema() -> None:
    schema = load_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    Draft202012Validator.check_schema(schema)


def test_schema_loads_as_package_data_or_from_the_checkout() -> None:
    found = shipped_file(SCHEMA_FILE)
    assert found.is_file()
    assert load_schema() is load_schema()
    assert schema_validator() is schema_validator()
    assert shipped_file("machines/obstacle_avoider.yaml").is_file()


def test_shipped_file_refuses_what_is_not_shipped() -> None:
    with pytest.raises(FileNotFoundError):
        shipped_file("machines/no_such_machine.yaml")


def test_every_property_has_a_title_and_a_description() -> None:
    undocumented = [
        f"{where}/{name}"
        for where, schema in subschemas(load_schema())
        for name, prop in schema.get("properties", {}).items()
        if isinstance(prop, dict) and not (prop.get("title") and prop.get("description"))
    ]
    assert undocumented == []


def test_every_object_with_properties_refuses_unknown_ones() -> None:
    lax = [
        where
        for where, schema in subschemas(load_schema())
        if "properties" in schema and schema.get("additionalProperties") is not False
    ]
    assert lax == []


def test_top_level_required_keys() -> None:
    assert set(load_schema()["required"]) == {
        "format",
        "name",
        "tick",
        "initial",
        "states",
        "transitions",
    }


@pytest.mark.parametrize("text", ["100ms", "3s", "0.5s", "10.25ms", "0s"])
def test_duration_pattern_accepts(text: str) -> None:
    assert re.fullmatch(load_schema()["$defs"]["duration"]["pattern"], text)


@pytest.mark.parametrize("text", ["3 sec", "3", "s", ".5s", "5.s", "-1s", "3sec", "1min"])
def test_duration_pattern_refuses(text: str) -> None:
    assert not re.fullmatch(load_schema()["$defs"]["duration"]["pattern"], text)


def test_checks_use_the_schema_duration_pattern() -> None:
    assert f"^{_DURATION.pattern}$" == load_schema()["$defs"]["duration"]["pattern"]


def test_shipped_machines_validate(shipped_machine_path: Path) -> None:
    data = read_yaml_file(shipped_machine_path).data
    assert list(schema_validator().iter_errors(data)) == []


def test_full_machine_validates_and_loads() -> None:
    machine = loader.load_machine_text(FULL_MACHINE)
    assert machine.input("Mode").encoding == (("S", "Slow"), ("F", "Fast"))
    assert machine.exclusive_guards is True


class RecordingDict(dict[str, Any]):
    """A dict that notes every key looked up by name."""

    def __init__(self, items: dict[str, Any], seen: set[str]) -> None:
        super().__init__(items)
        self.seen = seen

    def __getitem__(self, key: str) -> Any:
        self.seen.add(key)
        return super().__getitem__(key)

    def get(self, key: str, default: Any = None) -> Any:
        self.seen.add(key)
        return super().get(key, default)

    def __contains__(self, key: object) -> bool:
        if isinstance(key, str):
            self.seen.add(key)
        return super().__contains__(key)


def _kind(path: DataPath) -> str | None:
    """Which schema object the mapping at ``path`` is, by its place in the document."""
    if not path:
        return "machine"
    if len(path) == 2 and isinstance(path[0], str):
        section = {
            "inputs": "input",
            "random": "random_source",
            "variables": "variable",
            "outputs": "output",
            "states": "state",
            "transitions": "transition",
        }
        return section.get(path[0])
    if len(path) == 4 and path[0] == "inputs" and path[2] == "encoding":
        return "encoding_entry"
    return None


def _record(value: Any, path: DataPath, seen: dict[str, set[str]]) -> Any:
    if isinstance(value, list):
        return [_record(v, (*path, i), seen) for i, v in enumerate(value)]
    if not isinstance(value, dict):
        return value
    items = {k: _record(v, (*path, k), seen) for k, v in value.items()}
    kind = _kind(path)
    return RecordingDict(items, seen.setdefault(kind, set())) if kind else items


def test_loader_reads_exactly_the_keys_the_schema_declares() -> None:
    """Schema and loader cannot drift: each object's keys read == its schema properties."""
    plain = read_yaml_text(FULL_MACHINE, "full.yaml")
    seen: dict[str, set[str]] = {}
    recorded = YamlDocument(
        _record(plain.data, (), seen), plain.source, plain.values, plain.keys, plain.scalars
    )
    checked = check_document(recorded)
    assert checked.diagnostics == []
    loader._build(recorded, checked)
    schema = load_schema()
    # `format` is checked by the schema's const alone; the model has no use for it.
    declared = {"machine": set(schema["properties"]) - {"format"}}
    for kind in ("input", "encoding_entry", "random_source", "variable", "output", "state",
                 "transition"):
        declared[kind] = set(schema["$defs"][kind]["properties"])
    assert seen == declared


def test_the_hints_for_other_tools_keys_name_only_keys_the_schema_refuses() -> None:
    """A hint for a key the schema allows could never be shown (issue #12: transitions'
    outputs were still listed as unsupported after Mealy machines came)."""
    from fsm_engine.documents.schema import _UNSUPPORTED

    schema = load_schema()
    allowed = {("", 0): schema["properties"], ("states", 2): schema["$defs"]["state"]["properties"],
               ("transitions", 2): schema["$defs"]["transition"]["properties"]}
    assert set(_UNSUPPORTED) == set(allowed)
    for where, hints in _UNSUPPORTED.items():
        assert not set(hints) & set(allowed[where]), where
