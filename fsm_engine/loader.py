"""Load a machine file: strict YAML → JSON Schema → semantic checks → the frozen :class:`Machine`.

Every stage collects all its problems; :func:`load_machine` raises one :class:`MachineError`
carrying every :class:`Diagnostic`, sorted by line and column, and no other exception for any
file content. Reads files (the only I/O); never imports the interpreter, the cli or exporters.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any

from jsonschema import Draft202012Validator, ValidationError

from .checks import check_document, duration_hint
from .codes import E101, E102, E103, E104, E105, E106
from .errors import Diagnostic, Location, MachineError, clip, did_you_mean, file_order
from .expr.ast import Guard
from .expr.parser import parse_duration_ms
from .model import Input, Machine, Output, RandomSource, State, Transition, Value, frozen_mapping
from .schema import schema_validator
from .yamlread import DataPath, YamlDocument, read_yaml_file, read_yaml_text

__all__ = ["load_document", "load_machine", "load_machine_text", "schema_diagnostics"]

# What to write for a missing required property, as a hint.
_REQUIRED_HINTS = {
    "format": "add format: 1",
    "tick": "add e.g. tick: 100ms",
    "guard": "add guard: true for a transition that always fires",
    "default": "add the raw value the input holds before its first reading, e.g. default: 0",
    "disabled": "add the value used when the random generator is disabled",
}

_TYPE_NAMES = {
    "string": "text",
    "integer": "an integer",
    "number": "a number",
    "boolean": "true or false",
    "object": "a mapping (key: value)",
    "array": "a list",
    "null": "empty",
}


def load_machine(path: str | os.PathLike[str]) -> Machine:
    """Load and check the machine file at ``path``.

    Args:
        path: the file; diagnostics name it exactly as given.

    Raises:
        MachineError: the file cannot be read or is not a valid machine; ``diagnostics`` has
            every problem found.
    """
    return _load(read_yaml_file(path))


def load_machine_text(text: str, source: str = "<string>") -> Machine:
    """Load and check a machine from YAML text; ``source`` names it in diagnostics.

    Raises:
        MachineError: the text is not a valid machine; ``diagnostics`` has every problem.
    """
    return _load(read_yaml_text(text, source))


def load_document(doc: YamlDocument) -> Machine:
    """Check an already-read document and build its :class:`Machine`.

    Raises:
        MachineError: with every schema and semantic problem of ``doc``.
    """
    return _load(doc)


def _load(doc: YamlDocument) -> Machine:
    diagnostics = schema_diagnostics(doc)
    checked = check_document(doc)
    diagnostics.extend(checked.diagnostics)
    if diagnostics:
        unique = dict.fromkeys(diagnostics)
        raise MachineError(sorted(unique, key=file_order))
    return _build(doc, checked.guards)


def schema_diagnostics(
    doc: YamlDocument, validator: Draft202012Validator | None = None
) -> list[Diagnostic]:
    """One diagnostic per JSON Schema error in ``doc`` (E101-E106), at the instance's location.

    ``validator`` defaults to the machine schema's; the simulator passes its arena schema's.
    Each diagnostic appears once: jsonschema reports one ``required`` error per missing
    property, and each is translated into all of them.
    """
    found: dict[Diagnostic, None] = {}
    for error in (validator or schema_validator()).iter_errors(doc.data):
        found.update(dict.fromkeys(_translate(error, doc)))
    return list(found)


def _describe(path: DataPath) -> str:
    if not path:
        return "the file"  # the same words for machine, arena and robot files
    return Location("", path=path).json_path.removeprefix("$.")


def _got(value: object) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, int | float):
        return f"the number {value}"
    if isinstance(value, str):
        return "text"
    return "a mapping" if isinstance(value, dict) else "a list"


def _translate(error: ValidationError, doc: YamlDocument) -> Iterator[Diagnostic]:
    path: DataPath = tuple(error.absolute_path)
    instance = error.instance
    value_at = doc.value_location(path)
    rule = error.validator
    if rule == "required" and isinstance(instance, dict):
        for name in _as_list(error.validator_value):
            if name not in instance:
                yield Diagnostic(
                    E101,
                    f"{_describe(path)} is missing the required property '{name}'",
                    value_at,
                    hint=_REQUIRED_HINTS.get(name),
                )
    elif rule == "additionalProperties" and isinstance(instance, dict):
        allowed = list(_as_dict(error.schema).get("properties", {}))
        for key in instance:
            if key not in allowed:
                yield Diagnostic(
                    E102,
                    f"unknown property '{key}' in {_describe(path)}",
                    doc.key_location((*path, key)),
                    hint=did_you_mean(key, allowed) or f"allowed: {', '.join(allowed)}",
                )
    elif rule is None:  # a `false` subschema; jsonschema reports it on the parent object
        parent = _value_at(doc.data, path)
        keys = [k for k, v in parent.items() if v is instance] if isinstance(parent, dict) else []
        for key in keys or [None]:
            where = doc.key_location((*path, key)) if key is not None else value_at
            hint = None
            if key == "values" and path[:1] == ("inputs",):
                hint = "only an enum input lists values; a bool input is true or false"
            yield Diagnostic(E102, f"property '{key}' is not allowed here", where, hint=hint)
    elif rule == "type":
        expected = error.validator_value
        names = [expected] if isinstance(expected, str) else _as_list(expected)
        wanted = " or ".join(_TYPE_NAMES.get(n, n) for n in names)
        hint = None
        if path == ("tick",):
            hint = duration_hint(instance)
        elif isinstance(instance, bool) and "string" in names:
            hint = f"quote it if you mean the text: '{str(instance).lower()}'"
        yield Diagnostic(
            E103, f"{_describe(path)} must be {wanted}, not {_got(instance)}", value_at, hint=hint
        )
    elif rule in ("enum", "const"):
        allowed_values = (
            _as_list(error.validator_value) if rule == "enum" else [error.validator_value]
        )
        shown = ", ".join(repr(v) for v in allowed_values)
        yield Diagnostic(
            E104,
            f"{_describe(path)} is {_short(instance)}; expected {shown}",
            value_at,
            hint=did_you_mean(instance, allowed_values),
        )
    elif rule == "pattern":
        yield Diagnostic(
            E105,
            f"{_describe(path)} {_short(instance)} is not a duration like 100ms or 0.5s",
            value_at,
            hint=duration_hint(instance),
        )
    else:
        yield Diagnostic(E106, _other_message(error, path), value_at)


def _other_message(error: ValidationError, path: DataPath) -> str:
    where = _describe(path)
    if error.validator in ("minItems", "minProperties", "minLength"):
        return f"{where} must not be empty"
    if error.validator == "maxLength":
        return f"{where} is longer than {error.validator_value} characters"
    if error.validator == "uniqueItems" and isinstance(error.instance, list):
        seen: list[object] = []
        for item in error.instance:
            if item in seen:
                return f"{where} lists {_short(item)} more than once"
            seen.append(item)
    return f"{where}: {clip(error.message, 120)}"


def _short(value: object) -> str:
    """``repr`` of a value, cut short: the data can be as large as the file."""
    return clip(repr(value), 40)


def _as_dict(value: object) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _as_list(value: object) -> list[Any]:
    return list(value) if isinstance(value, list | tuple) else []


def _value_at(data: object, path: DataPath) -> object:
    for part in path:
        if isinstance(data, dict) and isinstance(part, str):
            data = data.get(part)
        elif isinstance(data, list) and isinstance(part, int) and 0 <= part < len(data):
            data = data[part]
        else:
            return None
    return data


def _raw(value: Any) -> int | str:
    # jsonschema accepts 1.0 as an "integer"; sensors report ints, so store one.
    return int(value) if isinstance(value, float) else value


def _build(doc: YamlDocument, guards: dict[int, Guard]) -> Machine:
    """The Machine of a document that passed every check."""
    data = doc.data
    inputs = []
    for name, entry in data.get("inputs", {}).items():
        values: tuple[Value, ...]
        if entry["type"] == "bool":
            values = (False, True)
            default_encoding: list[tuple[int | str, Value]] = [(0, False), (1, True)]
        else:
            values = tuple(entry["values"])
            default_encoding = [(v, v) for v in values if isinstance(v, str)]
        encoding = (
            [(_raw(row["raw"]), row["value"]) for row in entry["encoding"]]
            if "encoding" in entry
            else default_encoding
        )
        inputs.append(
            Input(
                name,
                entry["type"],
                values,
                tuple(encoding),
                _raw(entry["default"]),
                entry.get("description", ""),
                doc.key_location(("inputs", name)),
            )
        )
    randoms = tuple(
        RandomSource(
            name,
            tuple(_raw(v) for v in entry["values"]),
            _raw(entry["disabled"]),
            entry.get("description", ""),
            doc.key_location(("random", name)),
        )
        for name, entry in data.get("random", {}).items()
    )
    outputs = tuple(
        Output(
            name,
            tuple(entry["values"]),
            entry.get("description", ""),
            doc.key_location(("outputs", name)),
        )
        for name, entry in data.get("outputs", {}).items()
    )
    order = [o.name for o in outputs]
    states = tuple(
        State(
            name,
            frozen_mapping({o: entry.get("outputs", {})[o] for o in order}),
            entry.get("description", ""),
            doc.key_location(("states", name)),
        )
        for name, entry in data["states"].items()
    )
    transitions = tuple(
        Transition(
            i,
            item["from"],
            item["to"],
            item["guard"],
            guards[i],
            item.get("description", ""),
            doc.value_location(("transitions", i)),
            doc.value_location(("transitions", i, "guard")),
        )
        for i, item in enumerate(data["transitions"])
    )
    safe = data.get("safe_outputs")
    return Machine(
        name=data["name"],
        description=data.get("description", ""),
        tick_ms=parse_duration_ms(data["tick"]),
        initial=data["initial"],
        inputs=tuple(inputs),
        random_sources=randoms,
        outputs=outputs,
        states=states,
        transitions=transitions,
        safe_outputs=None if safe is None else frozen_mapping({o: safe[o] for o in order}),
        source=doc.source,
    )
