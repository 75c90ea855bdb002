"""A fast yes/no JSON Schema check, exact for the keywords the shipped schemas use.

jsonschema walks every value through its generic machinery: for a machine of 40,000
transitions that is about 1.6 s, for a file that is almost always valid. :func:`compile_check`
turns a schema into plain Python predicates once, read from the schema itself (so a key added
to the schema file is followed without touching this module), that answer only "valid or
not". Its answer equals ``validator.is_valid`` — ``tests/test_schema_check.py`` proves it on
generated documents against jsonschema — so :func:`fsm_engine.documents.schema_diagnostics`
runs jsonschema only on a document this check refuses, and its diagnostics are exactly
jsonschema's.

A keyword outside the supported set (or a form of one it does not model, such as an ``enum``
of numbers) is not guessed at: that subschema is handed to jsonschema itself (``fallback``), so
the answer stays exact and only that part is slow.

Imports nothing from fsm_engine and not jsonschema (the fallback is passed in).
"""

from __future__ import annotations

import numbers
import re
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["Check", "compile_check"]

Check = Callable[[object], bool]
"""Whether a value is valid against one (sub)schema."""

# Keywords that never make a value invalid (annotations; ``$defs`` only holds subschemas that
# a ``$ref`` reaches). ``$id``/``$schema`` change resolution and are allowed at the root only.
_ANNOTATIONS = frozenset({"title", "description", "$comment", "default", "examples",
                          "deprecated", "readOnly", "writeOnly", "$defs"})
_ROOT_ONLY = frozenset({"$id", "$schema"})
_LOCAL_REF = re.compile(r"#/\$defs/([A-Za-z0-9_.-]+)")


def _is_number(value: object) -> bool:
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def _is_integer(value: object) -> bool:
    # The shipped validators' "integer" (documents.schema._is_integer): 5.0 is not one.
    return isinstance(value, int) and not isinstance(value, bool)


# JSON Schema's types as the shipped validators see them (tests compare each with
# ``validator.is_type``).
_TYPES: dict[str, Check] = {
    "string": lambda v: isinstance(v, str),
    "integer": _is_integer,
    "number": _is_number,
    "boolean": lambda v: isinstance(v, bool),
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "null": lambda v: v is None,
}


def _always(value: object) -> bool:
    return True


def _never(value: object) -> bool:
    return False


def compile_check(schema: Mapping[str, Any] | bool,
                  fallback: Callable[[Mapping[str, Any]], Check]) -> Check:
    """A predicate equal to "``schema`` reports no error for the value".

    Args:
        schema: a draft 2020-12 schema whose ``$ref``\\ s point into its own ``$defs``.
        fallback: for a subschema this module does not model, the exact check of that
            subschema (e.g. ``lambda s: validator.evolve(schema=s).is_valid``); called once per
            such subschema, when it is compiled.
    """
    return _Compiler(schema, fallback).root()


class _Compiler:
    def __init__(self, schema: Mapping[str, Any] | bool,
                 fallback: Callable[[Mapping[str, Any]], Check]) -> None:
        self.schema = schema
        self.fallback = fallback
        self.defs: dict[str, Any] = {}
        if isinstance(schema, Mapping) and isinstance(schema.get("$defs"), Mapping):
            self.defs = dict(schema["$defs"])
        self.refs: dict[str, list[Check]] = {}  # compiled $defs, a cell each (refs can recurse)

    def root(self) -> Check:
        if isinstance(self.schema, Mapping):
            rest = {k: v for k, v in self.schema.items() if k not in _ROOT_ONLY}
            if self.schema.get("$schema", _DRAFT) != _DRAFT:
                return self.fallback(self.schema)
            return self.compile(rest)
        return self.compile(self.schema)

    def compile(self, node: object) -> Check:
        if node is True:
            return _always
        if node is False:
            return _never
        if not isinstance(node, Mapping):
            raise TypeError(f"not a schema: {node!r}")
        checks = self.keywords(node)
        if checks is None:
            return self.fallback(node)
        if not checks:
            return _always
        if len(checks) == 1:
            return checks[0]
        return _all(tuple(checks))

    def keywords(self, node: Mapping[str, Any]) -> list[Check] | None:
        """A check per constraining keyword of ``node``, or ``None`` if one is not modelled."""
        checks: list[Check] = []
        if _folds(node):  # one pass for an object's type, required keys and properties
            check = self.object_keys(node.get("properties", {}), node)
            if check is None:
                return None
            checks.append(check)
            node = {k: v for k, v in node.items()
                    if k not in ("type", "required", "properties", "additionalProperties")}
        if "type" in node:
            check = self.type(node["type"])
            if check is None:
                return None
            checks.append(check)
        for key, value in node.items():
            if key in _ANNOTATIONS or key in ("type", "then", "else"):
                continue  # then/else only count with an if (see below)
            build = _KEYWORDS.get(key)
            if build is None:
                return None
            check = build(self, value, node)
            if check is None:
                return None
            if check is not _always:
                checks.append(check)
        return checks

    def type(self, value: object) -> Check | None:
        names = [value] if isinstance(value, str) else value
        if not isinstance(names, list) or not all(n in _TYPES for n in names):
            return None
        tests = tuple(_TYPES[n] for n in names)
        if len(tests) == 1:
            return tests[0]
        return lambda v: any(test(v) for test in tests)

    def ref(self, value: object, node: Mapping[str, Any]) -> Check | None:
        match = _LOCAL_REF.fullmatch(value) if isinstance(value, str) else None
        if match is None or match.group(1) not in self.defs:
            return None
        name = match.group(1)
        if name not in self.refs:
            cell: list[Check] = []
            self.refs[name] = cell  # placed before compiling, for a $def that refers to itself
            cell.append(self.compile(self.defs[name]))
        cell = self.refs[name]
        if cell:
            return cell[0]
        return lambda v: cell[0](v)  # still being compiled: look it up when called

    def object_keys(self, value: object, node: Mapping[str, Any]) -> Check | None:
        """``properties`` and ``additionalProperties`` of ``node`` as one pass over the keys;
        with its ``type: object`` and ``required`` too, when :func:`_folds` says so."""
        if "patternProperties" in node:
            return None
        properties = node.get("properties", {})
        required = node.get("required", []) if _folds(node) else []
        if not isinstance(properties, Mapping) or not isinstance(required, list) \
                or not all(isinstance(name, str) for name in required):
            return None
        known = {key: self.compile(sub) for key, sub in properties.items()}
        extra = self.compile(node.get("additionalProperties", True))
        other = not _folds(node)  # what a value that is not a mapping gets
        need = frozenset(required)

        def check(v: object) -> bool:
            if not isinstance(v, dict):
                return other
            if need and not v.keys() >= need:
                return False
            for key, item in v.items():  # noqa: SIM110 - a loop: all(genexpr) is twice as slow
                if not known.get(key, extra)(item):
                    return False
            return True
        return check

    def properties(self, value: object, node: Mapping[str, Any]) -> Check | None:
        return self.object_keys(value, node)

    def additional(self, value: object, node: Mapping[str, Any]) -> Check | None:
        if "properties" in node:
            return _always  # checked together with properties
        return self.object_keys(value, node)

    def items(self, value: object, node: Mapping[str, Any]) -> Check | None:
        if "prefixItems" in node:
            return None
        item = self.compile(value)
        if item is _always:
            return _always

        def check(v: object) -> bool:
            if isinstance(v, list):
                for x in v:
                    if not item(x):
                        return False
            return True
        return check

    def all_of(self, value: object, node: Mapping[str, Any]) -> Check | None:
        if not isinstance(value, list) or not value:
            return None
        parts = tuple(self.compile(sub) for sub in value)
        return _all(parts)

    def if_(self, value: object, node: Mapping[str, Any]) -> Check | None:
        condition = self.compile(value)
        then = self.compile(node.get("then", True))
        otherwise = self.compile(node.get("else", True))
        return lambda v: then(v) if condition(v) else otherwise(v)


_DRAFT = "https://json-schema.org/draft/2020-12/schema"


def _folds(node: Mapping[str, Any]) -> bool:
    """Whether ``node`` is a plain object schema: ``type: object`` with properties or
    additionalProperties and no patternProperties."""
    return node.get("type") == "object" and "patternProperties" not in node and (
        "properties" in node or "additionalProperties" in node)


def _all(checks: tuple[Check, ...]) -> Check:
    if len(checks) == 2:
        first, second = checks
        return lambda v: first(v) and second(v)

    def check(v: object) -> bool:
        for each in checks:  # noqa: SIM110 - a loop: all(genexpr) is twice as slow
            if not each(v):
                return False
        return True
    return check


def _texts(value: object) -> frozenset[str] | None:
    """``value`` (a list) as a set of texts, if every element is text: only then is
    membership exactly jsonschema's equality (which keeps ``1``, ``1.0`` and ``true`` apart
    differently from Python's)."""
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return frozenset(value)
    return None


def _enum(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
    texts = _texts(value)
    if texts is None:
        return None
    return lambda v: isinstance(v, str) and v in texts


def _const(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
    if isinstance(value, str):
        return lambda v: isinstance(v, str) and v == value
    if isinstance(value, bool):
        return lambda v: v is value
    if isinstance(value, int):
        # jsonschema: equal numbers are equal (1 == 1.0); a boolean or text is never a number.
        return lambda v: _is_number(v) and v == value
    return None


def _required(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        return None
    names = frozenset(value)
    return lambda v: not isinstance(v, dict) or v.keys() >= names


def _count(kind: str, compare: Callable[[int, int], bool]) -> Callable[..., Check | None]:
    of = {"string": str, "array": list, "object": dict}[kind]

    def build(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
        if not _is_integer(value):
            return None
        bound: int = value  # type: ignore[assignment]  # _is_integer said so
        return lambda v: not isinstance(v, of) or compare(len(v), bound)
    return build


def _bound(compare: Callable[[Any, Any], bool]) -> Callable[..., Check | None]:
    def build(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
        if not _is_number(value):
            return None
        return lambda v: not _is_number(v) or compare(v, value)
    return build


def _unique(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
    if value is not True:
        return _always if value is False else None

    def check(v: object) -> bool:
        if not isinstance(v, list):
            return True
        if all(isinstance(x, str) for x in v):
            return len(set(v)) == len(v)
        return slow(v)
    slow = compiler.fallback({"uniqueItems": True})  # numbers, booleans: jsonschema's equality
    return check


def _pattern(compiler: _Compiler, value: object, node: Mapping[str, Any]) -> Check | None:
    if not isinstance(value, str):
        return None
    search = re.compile(value).search  # jsonschema: re.search, as here
    return lambda v: not isinstance(v, str) or search(v) is not None


_KEYWORDS: dict[str, Callable[[_Compiler, Any, Mapping[str, Any]], Check | None]] = {
    "$ref": _Compiler.ref,
    "properties": _Compiler.properties,
    "additionalProperties": _Compiler.additional,
    "items": _Compiler.items,
    "allOf": _Compiler.all_of,
    "if": _Compiler.if_,
    "enum": _enum,
    "const": _const,
    "required": _required,
    "minItems": _count("array", lambda n, b: n >= b),
    "maxItems": _count("array", lambda n, b: n <= b),
    "minLength": _count("string", lambda n, b: n >= b),
    "maxLength": _count("string", lambda n, b: n <= b),
    "minProperties": _count("object", lambda n, b: n >= b),
    "maxProperties": _count("object", lambda n, b: n <= b),
    "minimum": _bound(lambda v, b: v >= b),
    "maximum": _bound(lambda v, b: v <= b),
    "exclusiveMinimum": _bound(lambda v, b: v > b),
    "exclusiveMaximum": _bound(lambda v, b: v < b),
    "uniqueItems": _unique,
    "pattern": _pattern,
}
