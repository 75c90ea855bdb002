"""Load a machine file: strict YAML → JSON Schema → semantic checks → the frozen :class:`Machine`.

Every stage collects all its problems; :func:`load_machine` raises one :class:`MachineError`
carrying every :class:`Diagnostic`, sorted by line and column, and no other exception for any
file content. Reads files (the only I/O); never imports the interpreter, the cli or exporters.
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

from .checks import CheckResult, action_texts, check_document, number_range, variable_range
from .documents import (
    YamlDocument,
    paused_gc,
    read_yaml_file,
    read_yaml_text,
    schema_diagnostics,
)
from .errors import MachineError, file_order
from .expr.parser import parse_duration_ms
from .model import (
    EMPTY_OUTPUTS,
    Input,
    Machine,
    Output,
    RandomSource,
    State,
    Transition,
    Value,
    Variable,
    frozen_mapping,
)

__all__ = ["load_document", "load_machine", "load_machine_text", "schema_diagnostics"]


def load_machine(path: str | os.PathLike[str], *, max_bytes: int | None = None) -> Machine:
    """Load and check the machine file at ``path``.

    Args:
        path: the file; diagnostics name it exactly as given.
        max_bytes: refuse a larger file (E002); default
            :data:`fsm_engine.documents.MAX_BYTES` ``["machine"]`` (8 MiB).

    Raises:
        MachineError: the file cannot be read or is not a valid machine; ``diagnostics`` has
            every problem found.
    """
    with paused_gc():  # one pause for reading and checking: each resume costs a collection
        return _checked(read_yaml_file(path, "machine", max_bytes=max_bytes))


def load_machine_text(text: str, source: str = "<string>", *,
                      max_bytes: int | None = None) -> Machine:
    """Load and check a machine from YAML text; ``source`` names it in diagnostics.

    Raises:
        MachineError: the text is not a valid machine; ``diagnostics`` has every problem.
    """
    with paused_gc():
        return _checked(read_yaml_text(text, source, "machine", max_bytes=max_bytes))


def load_document(doc: YamlDocument) -> Machine:
    """Check an already-read document and build its :class:`Machine`.

    Raises:
        MachineError: with every schema and semantic problem of ``doc``.
    """
    return _load(doc)


def _load(doc: YamlDocument) -> Machine:
    with paused_gc():  # see paused_gc: the checks and the model are many small objects too
        return _checked(doc)


def _checked(doc: YamlDocument) -> Machine:
    doc = _boolean_guards_as_text(doc)
    diagnostics = schema_diagnostics(doc)
    checked = check_document(doc)
    diagnostics.extend(checked.diagnostics)
    if diagnostics:
        unique = dict.fromkeys(diagnostics)
        raise MachineError(sorted(unique, key=file_order))
    return _build(doc, checked)


def _boolean_guards_as_text(doc: YamlDocument) -> YamlDocument:
    """``guard: true`` (a YAML boolean) is the guard ``true``, and ``false`` the guard ``false``:
    writing a guard that always holds should not need quotes."""
    transitions = doc.data.get("transitions")
    if not isinstance(transitions, list) or not any(
            isinstance(t, dict) and isinstance(t.get("guard"), bool) for t in transitions):
        return doc
    changed = [{**t, "guard": "true" if t["guard"] else "false"}
               if isinstance(t, dict) and isinstance(t.get("guard"), bool) else t
               for t in transitions]
    return dataclasses.replace(doc, data={**doc.data, "transitions": changed})


def _raw(value: Any) -> int | str:
    # jsonschema accepts 1.0 as an "integer"; sensors report ints, so store one.
    return int(value) if isinstance(value, float) else value


def _build(doc: YamlDocument, checked: CheckResult) -> Machine:
    """The Machine of a document that passed every check."""
    data = doc.data
    guards = checked.guards
    inputs = []
    for name, entry in data.get("inputs", {}).items():
        values: tuple[Value, ...]
        if entry["type"] == "number":
            inputs.append(Input(name, "number", (), (), entry["default"],
                                entry.get("description", ""), doc.key_location(("inputs", name)),
                                range=number_range(entry), unit=entry.get("unit", "")))
            continue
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
                latched=entry.get("latched", False) is True,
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
    mealy = data.get("kind") == "mealy"

    def sets(given: dict[str, str] | None) -> Any:
        # In declared output order, whatever order the file wrote them in.
        if not given:
            return EMPTY_OUTPUTS
        return frozen_mapping({o: given[o] for o in order if o in given})

    states = tuple(
        State(
            name,
            EMPTY_OUTPUTS if mealy else
            frozen_mapping({o: entry.get("outputs", {})[o] for o in order}),
            entry.get("description", ""),
            doc.key_location(("states", name)),
            final=entry.get("final", False) is True,
        )
        for name, entry in data["states"].items()
    )
    rows = range(len(data["transitions"]))
    where = doc.value_locations([("transitions", i) for i in rows])
    guard_where = doc.value_locations([("transitions", i, "guard") for i in rows])
    transitions = tuple(
        Transition(
            i,
            item["from"],
            item["to"],
            item["guard"],
            guards[i],
            item.get("description", ""),
            where[i],
            guard_where[i],
            checked.actions.get(i, ()),
            tuple(text for _, text in action_texts(item)),
            sets(item.get("outputs")),
        )
        for i, item in enumerate(data["transitions"])
    )
    variables = []
    for name, entry in data.get("variables", {}).items():
        bounds = variable_range(entry)
        assert bounds is not None  # checked
        variables.append(Variable(name, bounds, entry["initial"], entry.get("description", ""),
                                  doc.key_location(("variables", name))))
    safe = data.get("safe_outputs")
    first = data.get("initial_outputs") or {}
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
        variables=tuple(variables),
        kind="mealy" if mealy else "moore",
        initial_outputs=frozen_mapping({o: first[o] for o in order}) if mealy else None,
        exclusive_guards=data.get("exclusive_guards", False) is True,
    )
