"""The shipped JSON Schemas and the one translation of their errors into Diagnostics (E1xx).

Machine, wiring, arena and robot files are all checked here, against
``schemas/<kind>.schema.json``, with the same words: "is missing the required property",
"unknown property 'x' (did you mean 'y'?)", "must be a number, not text" ... at the line and
column of the value (or key) concerned. Each validator is built once (the schema checked once)
and cached; jsonschema is imported only when a file is first validated.

Imports errors, codes, the strict YAML document and the duration hint of :mod:`fsm_engine.expr`.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from ..codes import E101, E102, E103, E104, E105, E106
from ..errors import Diagnostic, Location, clip, did_you_mean
from ..expr.parser import duration_hint
from .schema_check import Check, compile_check
from .shipped import shipped_file
from .strict_yaml import DataPath, YamlDocument

if TYPE_CHECKING:
    from jsonschema import Draft202012Validator, ValidationError

__all__ = ["SCHEMA_KINDS", "load_schema", "schema_diagnostics", "schema_validator"]

SCHEMA_KINDS = ("machine", "wiring", "arena", "robot")
"""The file kinds that have a shipped JSON Schema."""


@functools.cache
def load_schema(name: str = "machine") -> dict[str, Any]:
    """The shipped JSON Schema ``schemas/<name>.schema.json`` (draft 2020-12), parsed once:
    ``machine``, ``wiring``, ``arena`` or ``robot``. Do not mutate the result."""
    text = shipped_file(f"schemas/{name}.schema.json").read_text(encoding="utf-8")
    loaded: dict[str, Any] = json.loads(text)
    return loaded


def _is_integer(checker: object, instance: object) -> bool:
    # JSON Schema counts 5.0 as an integer; a YAML file that writes 5.0 means a float, and
    # `rays: 5.0` or `raw: 0.0` must not pass as 5 or 0. Booleans are not integers either.
    return isinstance(instance, int) and not isinstance(instance, bool)


@functools.cache
def schema_validator(name: str = "machine") -> Draft202012Validator:
    """A validator for the shipped schema ``name`` (see :func:`load_schema`), built and its
    schema checked once.

    Its ``integer`` is a whole number written without a decimal point: ``5.0`` is refused."""
    from jsonschema import Draft202012Validator, validators  # here: importing costs ~50 ms

    strict = validators.extend(  # type: ignore[no-untyped-call]  # jsonschema's stubs
        Draft202012Validator,
        type_checker=Draft202012Validator.TYPE_CHECKER.redefine("integer", _is_integer),
    )
    schema = load_schema(name)
    strict.check_schema(schema)
    validator: Draft202012Validator = strict(schema)
    return validator


@functools.cache
def _quick_check(name: str) -> Check:
    """The fast exact validity check of the shipped schema ``name`` (see
    :mod:`~fsm_engine.documents.schema_check`); jsonschema is imported only if the schema
    uses a keyword that check hands back to it."""
    def exact(subschema: Any) -> Check:
        built: list[Check] = []

        def check(value: object) -> bool:
            if not built:
                built.append(schema_validator(name).evolve(schema=subschema).is_valid)
            return built[0](value)
        return check
    return compile_check(load_schema(name), exact)


# What to write for a missing required property, as a hint.
_REQUIRED_HINTS = {
    "format": "add format: 1",
    "tick": "add e.g. tick: 100ms",
    "guard": "add guard: 'true' for a transition that always fires",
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


def schema_diagnostics(doc: YamlDocument, kind: str = "machine") -> list[Diagnostic]:
    """One diagnostic per JSON Schema error in ``doc`` (E101-E106), at the instance's location.

    ``kind`` names the schema: ``machine``, ``wiring``, ``arena`` or ``robot``. Each diagnostic
    appears once: jsonschema reports one ``required`` error per missing property, and each is
    translated into all of them.
    """
    if _quick_check(kind)(doc.data):
        return []  # valid: jsonschema would find nothing (and is slow on large files)
    found: dict[Diagnostic, None] = {}
    for error in schema_validator(kind).iter_errors(doc.data):
        found.update(dict.fromkeys(_translate(error, doc, kind)))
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


# Why a key of one input type is refused on another (a `false` subschema of the input).
_INPUT_KEY_HINTS = {
    "values": "only an enum input lists values; a bool input is true or false, a number "
              "input has a range",
    "encoding": "a number input has no encoding: its raw value is the number itself, compared "
                "in guards (e.g. Distance < 20)",
    "unit": "only a number input has a unit",
    "range": "only a number input has a range",
    "latched": "only a bool input can be latched (a true reading between two ticks counts)",
}


_ENTRY_ACTIONS = ("entry and exit actions are not supported: a state's outputs are driven "
                  "for as long as it is active (Moore); put the values in its outputs, or add "
                  "a short state (left on 'after 100ms') for a one-tick action; to count or "
                  "remember, give the transitions into the state actions: on variables")
_MEALY_ENTRY_ACTIONS = ("entry and exit actions are not supported: in a Mealy machine the "
                        "transitions set the outputs (S27); put the values in the outputs of "
                        "the transitions into the state (or out of it, for an exit action); to "
                        "count or remember, give those transitions actions: on variables")
_NESTED = ("nested (hierarchical or parallel) states are not supported: flatten them into one "
           "state per combination, with a transition for each way out")
_EVENTS = ("events by name are not supported: an event is an input; declare a bool input and "
           "write its name as the guard (guard: Button, while it is true) or its edge "
           "(guard: rose(Button), at the tick it becomes true)")
# Keys people bring from other state-machine tools (or misspell), by where they write them: each
# says it is not supported and how to model it with what exists, or what to write instead.
# A key the schema allows never reaches these hints, so none is listed.
_UNSUPPORTED: dict[tuple[str, int], dict[str, str]] = {
    ("states", 2): {
        **dict.fromkeys(("entry", "exit", "on_entry", "on_exit", "onEntry", "onExit", "enter",
                         "do", "actions", "action"), _ENTRY_ACTIONS),
        **dict.fromkeys(("states", "substates", "children", "initial", "parallel", "type",
                         "regions"), _NESTED),
        **dict.fromkeys(("on", "events", "transitions"),
                        "transitions are listed under the top-level transitions, with from and "
                        "to; " + _EVENTS),
    },
    ("transitions", 2): {
        **dict.fromkeys(("event", "events", "on", "trigger", "when"), _EVENTS),
        **dict.fromkeys(("action", "do", "effect"),
                        "write actions: with assignments to variables, e.g. "
                        "actions: [attempts = attempts + 1]"),
        "output": "write outputs: (plural), e.g. outputs: {<output>: <value>}",
        "priority": "the order of the transitions in the file is their priority: move it up",
        "target": "write to: <state>",
        "source": "write from: <state>",
    },
    ("", 0): {
        **dict.fromkeys(("events", "on"), _EVENTS),
        **dict.fromkeys(("context", "data", "vars"),
                        "declare memory under variables:, e.g. "
                        "variables: {attempts: {range: [0, 3], initial: 0}}"),
    },
}


# A Moore machine's transitions have no outputs (E221), so there the plural alone would lead
# to the next error.
_MOORE_OUTPUT = ("; outputs on a transition need a Mealy machine: add kind: mealy and "
                 "initial_outputs (or set them in the target state's outputs)")


def unsupported_hint(path: DataPath, key: str, mealy: bool = False) -> str | None:
    """What to write instead of ``key``, a key of another tool's machines or a slip, at
    ``path``; ``mealy`` says whether the machine declares ``kind: mealy``."""
    where = (str(path[0]) if path else "", len(path))
    hint = _UNSUPPORTED.get(where, {}).get(key)
    if hint is not None and where == ("transitions", 2) and key == "output" and not mealy:
        return hint + _MOORE_OUTPUT
    if hint is _ENTRY_ACTIONS and mealy:
        return _MEALY_ENTRY_ACTIONS
    return hint


def _is_mealy(data: object) -> bool:
    return isinstance(data, dict) and data.get("kind") == "mealy"


def _translate(error: ValidationError, doc: YamlDocument,
               kind: str = "machine") -> Iterator[Diagnostic]:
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
                    hint=(unsupported_hint(path, key, _is_mealy(doc.data))
                          if kind == "machine" else None)
                    or did_you_mean(key, allowed) or f"allowed: {', '.join(allowed)}",
                )
    elif rule is None:  # a `false` subschema; jsonschema reports it on the parent object
        parent = _value_at(doc.data, path)
        keys = [k for k, v in parent.items() if v is instance] if isinstance(parent, dict) else []
        for key in keys or [None]:
            where = doc.key_location((*path, key)) if key is not None else value_at
            hint = None
            if path[:1] == ("inputs",):
                hint = _INPUT_KEY_HINTS.get(str(key))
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
    if error.validator == "minItems" and isinstance(error.validator_value, int) \
            and error.validator_value > 1:
        return f"{where} needs at least {error.validator_value} items"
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


