"""Semantic checks of a machine document: references, domains, encodings and guards (E2xx, E3xx).

Runs on the plain data from :mod:`fsm_engine.documents` *whether or not* the schema passed: every
check looks only at the parts that have the right shape and skips the rest (the schema reports
those), so one run reports every problem it can. Imports :mod:`fsm_engine.errors`,
:mod:`fsm_engine.documents` and :mod:`fsm_engine.expr`; never the interpreter, cli or exporters.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from .codes import (
    E201,
    E202,
    E203,
    E204,
    E205,
    E206,
    E207,
    E208,
    E209,
    E210,
    E211,
    E212,
    E213,
    E214,
    E217,
    E218,
    E220,
    E221,
    E222,
    E223,
)
from .documents.strict_yaml import DataPath, YamlDocument
from .errors import Diagnostic, Location, clip, did_you_mean
from .expr.action import ActionSyntaxError, check_action, parse_action
from .expr.ast import Assign, Guard, expression_names, referenced_names
from .expr.check import Symbol, check_guard
from .expr.parser import (
    KEYWORDS,
    DurationError,
    GuardProblem,
    GuardSyntaxError,
    duration_hint,
    parse_duration_ms,
    parse_guard,
)

# The schema's duration pattern; a tick that does not match it is the schema's to report.
MAX_NAME_LENGTH = 64
"""Longest name of a state, input, random source, output or value (E209)."""

_DURATION = re.compile(r"[0-9]+(\.[0-9]+)?(ms|s)")

__all__ = ["MAX_NAME_LENGTH", "RESERVED_NAMES", "VARIABLE_LIMIT", "CheckResult",
           "action_texts", "check_document", "duration_hint", "is_name", "number_range",
           "variable_range"]

VARIABLE_LIMIT = 2**31 - 1
"""A variable's range lies within ``[-VARIABLE_LIMIT - 1, VARIABLE_LIMIT]`` (32-bit signed
integers, so generated C holds it in ``int32_t``)."""


RESERVED_NAMES = ("tick", "t", "state", "fired")
"""Names no input, output or random source may have: the columns of ``run --format csv``
(``tick,t,state,...,fired``) and of input scripts (``t,...``)."""


def is_name(value: object) -> bool:
    """Whether a guard could refer to ``value``: an identifier that is not a guard keyword."""
    return isinstance(value, str) and value.isidentifier() and value not in KEYWORDS


def _mapping(value: object) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _items(value: object) -> list[Any]:
    return value if isinstance(value, list) else []


def _is_raw(value: object) -> bool:
    return isinstance(value, int | str) and not isinstance(value, bool)


def _raw_key(value: object) -> tuple[type, object]:
    """A set key that keeps ``1``, ``"1"`` and ``True`` apart, as sensor readings must.

    Membership goes through a set, not a scan: a list of 100,000 values is checked in
    linear time (a scan per value made ``validate`` quadratic)."""
    return type(value), value


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def number_range(entry: dict[str, Any]) -> tuple[int | float, int | float] | None:
    """A number input's ``range`` as ``(low, high)``, or ``None`` if it is not two numbers."""
    bounds = entry.get("range")
    if isinstance(bounds, list) and len(bounds) == 2 and all(_is_number(b) for b in bounds):
        return bounds[0], bounds[1]
    return None


def variable_range(entry: dict[str, Any]) -> tuple[int, int] | None:
    """A variable's ``range`` as ``(low, high)``, or ``None`` if it is not two integers."""
    bounds = entry.get("range")
    if (isinstance(bounds, list) and len(bounds) == 2
            and all(isinstance(b, int) and not isinstance(b, bool) for b in bounds)):
        return bounds[0], bounds[1]
    return None


def action_texts(item: dict[str, Any]) -> list[tuple[DataPath, str]]:
    """A transition's actions as ``(data path, text)``: one text, or each text of a list.

    The path is relative to the transition (``("actions",)`` or ``("actions", j)``)."""
    actions = item.get("actions")
    if isinstance(actions, str):
        return [(("actions",), actions)]
    return [(("actions", j), text) for j, text in enumerate(_items(actions))
            if isinstance(text, str)]


def _show(value: object) -> str:
    return repr(value) if isinstance(value, str) else str(value).lower()


def _type_hint(value: object, options: Iterable[object]) -> str | None:
    """A hint for ``"1"`` written where ``1`` is meant, and the other way round."""
    for option in options:
        if isinstance(value, str) and isinstance(option, int) and value == str(option):
            return f"write {option} without quotes"
        if isinstance(value, int) and isinstance(option, str) and option == str(value):
            return f"quote it: '{value}'"
    return did_you_mean(value, options)


@dataclass
class CheckResult:
    """What the checks found: diagnostics, and each well-formed guard by transition index."""

    diagnostics: list[Diagnostic] = field(default_factory=list)
    guards: dict[int, Guard] = field(default_factory=dict)
    actions: dict[int, tuple[Assign, ...]] = field(default_factory=dict)
    """Each transition's parsed actions, by transition index, when all of them are fine."""


class _Checker:
    def __init__(self, doc: YamlDocument) -> None:
        self.doc = doc
        self.data = doc.data
        self.result = CheckResult()

    def at_key(self, code: str, path: DataPath, message: str, hint: str | None = None) -> None:
        location = self.doc.key_location(path)
        self.result.diagnostics.append(Diagnostic(code, message, location, hint=hint))

    def at_value(self, code: str, path: DataPath, message: str, hint: str | None = None) -> None:
        location = self.doc.value_location(path)
        self.result.diagnostics.append(Diagnostic(code, message, location, hint=hint))

    def run(self) -> CheckResult:
        self.names()
        self.tick()
        self.state_references()
        self.final_states()
        self.kind()
        self.outputs("states")
        self.outputs("safe_outputs")
        self.outputs("initial_outputs")
        self.outputs("transitions")
        self.duplicate_transitions()
        for name, entry in _mapping(self.data.get("inputs")).items():
            self.encoding(name, _mapping(entry))
            self.number_input(name, _mapping(entry))
        for name, entry in _mapping(self.data.get("random")).items():
            self.random_source(name, _mapping(entry))
        for name, entry in _mapping(self.data.get("variables")).items():
            self.variable(name, _mapping(entry))
        self.guards()
        self.actions()
        return self.result

    def names(self) -> None:
        kinds = {
            "states": "state",
            "inputs": "input",
            "outputs": "output",
            "random": "random source",
            "variables": "variable",
        }
        for section, kind in kinds.items():
            for name in _mapping(self.data.get(section)):
                self.name((section, name), name, kind, key=True)
        for section, kind in (
            ("outputs", "output value"),
            ("inputs", "input value"),
            ("random", "random value"),
        ):
            for owner, entry in _mapping(self.data.get(section)).items():
                for i, value in enumerate(_items(_mapping(entry).get("values"))):
                    if isinstance(value, str):
                        self.name((section, owner, "values", i), value, kind, key=False)
        self.same_after_normalising()
        inputs = _mapping(self.data.get("inputs"))
        for name in _mapping(self.data.get("random")):
            if name in inputs:
                self.at_key(
                    E208,
                    ("random", name),
                    f"'{name}' is both an input and a random source",
                    "rename one of them: a guard could not tell them apart",
                )
        for name in _mapping(self.data.get("variables")):
            clash = "an input" if name in inputs else "a random source" if name in _mapping(
                self.data.get("random")) else None
            if clash is not None:
                self.at_key(E218, ("variables", name),
                            f"'{name}' is both a variable and {clash}",
                            "rename one of them: a guard could not tell them apart")

        for section, kind in (("inputs", "input"), ("outputs", "output"),
                              ("random", "random source"), ("variables", "variable")):
            for name in _mapping(self.data.get(section)):
                if name in RESERVED_NAMES:
                    self.at_key(
                        E211, (section, name),
                        f"'{name}' cannot be the name of an {kind}" if kind != "random source"
                        else f"'{name}' cannot be the name of a {kind}",
                        f"rename it (e.g. {name}_{kind.split()[0]}): "
                        f"{', '.join(RESERVED_NAMES)} are the columns fsm-engine adds to input "
                        "scripts and run/witness CSV files, which could not tell them apart")

    def same_after_normalising(self) -> None:
        """Refuse two names that differ only in Unicode normalisation ('Café' composed and
        decomposed, or 'ﬁ' and 'fi'): they look alike, and other tools may fold them."""
        spaces: list[list[tuple[DataPath, str, bool]]] = [
            [(("states", n), n, True) for n in _mapping(self.data.get("states"))],
            [((section, n), n, True) for section in ("inputs", "random", "variables")
             for n in _mapping(self.data.get(section))],
            [(("outputs", n), n, True) for n in _mapping(self.data.get("outputs"))],
        ]
        for section in ("outputs", "inputs"):
            for owner, entry in _mapping(self.data.get(section)).items():
                values = _items(_mapping(entry).get("values"))
                spaces.append([((section, owner, "values", i), v, False)
                               for i, v in enumerate(values) if isinstance(v, str)])
        for names in spaces:
            first: dict[str, tuple[DataPath, str, bool]] = {}
            for path, name, key in names:
                folded = unicodedata.normalize("NFKC", name)
                if folded not in first:
                    first[folded] = (path, name, key)
                    continue
                first_path, first_name, first_key = first[folded]
                if first_name == name:
                    continue  # the same spelling twice is the schema's or YAML's to report
                where = self.doc.key_location(first_path) if first_key else \
                    self.doc.value_location(first_path)
                report = self.at_key if key else self.at_value
                report(E212, path, f"{name!a} and {first_name!a} (line {where.line}) "
                       "are the same name after Unicode normalisation (NFKC)",
                       "spell them the same way, or choose different names")

    def name(self, path: DataPath, name: str, kind: str, *, key: bool) -> None:
        report = self.at_key if key else self.at_value
        if len(name) > MAX_NAME_LENGTH:
            report(E209, path, f"{kind} name {clip(name)!r} is longer than {MAX_NAME_LENGTH} "
                   "characters", "a name is shown in every table, diagram and trace; shorten it")
            return
        if is_name(name):
            return
        if name in KEYWORDS:
            hint = f"'{name}' is a word of the guard language; choose another name"
        else:
            hint = "use letters, digits and _, not starting with a digit"
        report(E209, path, f"'{name}' is not a valid {kind} name", hint)

    def tick(self) -> None:
        tick = self.data.get("tick")
        if not isinstance(tick, str) or not _DURATION.fullmatch(tick):
            return  # the schema reports its type or shape (E103, E105)
        try:
            ms = parse_duration_ms(tick)
        except DurationError as exc:
            self.at_value(E210, ("tick",), f"tick: {exc.message}", exc.hint)
            return
        if ms <= 0:
            self.at_value(E210, ("tick",), "tick must be longer than 0ms", "write e.g. 100ms")

    def state_references(self) -> None:
        states = _mapping(self.data.get("states"))
        refs: list[tuple[DataPath, object]] = [(("initial",), self.data.get("initial"))]
        for i, item in enumerate(_items(self.data.get("transitions"))):
            entry = _mapping(item)
            source, target = entry.get("from"), entry.get("to")
            if isinstance(source, str) and source in states \
                    and isinstance(target, str) and target in states:
                continue  # the common case, without building a path (40,000 at scale)
            refs += [(("transitions", i, "from"), source), (("transitions", i, "to"), target)]
        for path, name in refs:
            if isinstance(name, str) and name not in states:
                self.at_value(E201, path, f"unknown state '{name}'", did_you_mean(name, states))

    def final_states(self) -> None:
        finals = {name for name, entry in _mapping(self.data.get("states")).items()
                  if _mapping(entry).get("final") is True}
        for i, item in enumerate(_items(self.data.get("transitions"))):
            source = _mapping(item).get("from")
            if isinstance(source, str) and source in finals:
                self.at_value(
                    E213,
                    ("transitions", i, "from"),
                    f"state '{source}' is final, so this transition could never fire",
                    "entering a final state ends the run; remove the transition, or drop "
                    "'final: true' to keep the machine running",
                )

    def is_mealy(self) -> bool:
        return self.data.get("kind") == "mealy"

    def kind(self) -> None:
        """A Mealy machine's outputs belong to its transitions, a Moore machine's to its
        states (S25): each key in the place of the other kind is refused, with the way out."""
        mealy = self.is_mealy()
        if mealy and "initial_outputs" not in self.data:
            self.at_key(E222, ("kind",), "a Mealy machine must declare initial_outputs",
                        "add initial_outputs: with a value for every output; they are the "
                        "outputs at tick 0, held until a transition sets them")
        if not mealy and "initial_outputs" in self.data:
            self.at_key(E223, ("initial_outputs",),
                        "initial_outputs is only for a Mealy machine",
                        "add kind: mealy, or remove initial_outputs: a Moore machine starts "
                        "with the initial state's outputs")
        for name, state in _mapping(self.data.get("states")).items():
            if mealy and isinstance(state, dict) and "outputs" in state:
                self.at_key(E220, ("states", name, "outputs"),
                            f"state '{name}' has outputs, but a Mealy machine's outputs "
                            "belong to its transitions",
                            "move them to the outputs: of the transitions that enter "
                            f"'{name}', or remove kind: mealy")
        for i, item in enumerate(_items(self.data.get("transitions"))):
            if not mealy and isinstance(item, dict) and "outputs" in item:
                source, target = item.get("from"), item.get("to")
                label = (f"transition {source} -> {target}"
                         if isinstance(source, str) and isinstance(target, str)
                         else f"transitions[{i}]")
                self.at_key(E221, ("transitions", i, "outputs"),
                            f"{label} has outputs, but in a Moore machine outputs belong "
                            "to states",
                            "add kind: mealy and initial_outputs to make outputs products "
                            "of transitions, or set them in the target state's outputs")

    def outputs(self, section: str) -> None:
        declared = _mapping(self.data.get("outputs"))
        owners: list[tuple[DataPath, str, object]]
        complete = True  # every output must be given a value
        if section == "states":
            if self.is_mealy():
                return  # E220 reports any outputs a Mealy state has
            owners = [
                (("states", name, "outputs"), f"state '{name}'", state.get("outputs", {}))
                for name, state in _mapping(self.data.get("states")).items()
                if isinstance(state, dict)
            ]
        elif section == "transitions":
            if not self.is_mealy():
                return  # E221 reports any outputs a Moore transition has
            complete = False  # a Mealy transition sets some outputs; the others hold (S27)
            owners = [
                (("transitions", i, "outputs"), f"transitions[{i}]", item["outputs"])
                for i, item in enumerate(_items(self.data.get("transitions")))
                if isinstance(item, dict) and "outputs" in item
            ]
        elif section in self.data:
            if section == "initial_outputs" and not self.is_mealy():
                return  # E223
            owners = [((section,), section, self.data[section])]
        else:
            return
        for path, owner, given in owners:
            if not isinstance(given, dict):
                continue
            for signal, value in given.items():
                if signal not in declared:
                    hint = did_you_mean(signal, declared)
                    self.at_key(E202, (*path, signal), f"unknown output '{signal}'", hint)
                    continue
                values = _items(_mapping(declared[signal]).get("values"))
                if isinstance(value, str) and values and value not in values:
                    self.at_value(
                        E203,
                        (*path, signal),
                        f"output '{signal}' has no value '{value}'",
                        did_you_mean(value, values),
                    )
            missing = [signal for signal in declared if signal not in given] if complete else []
            where = path if path in self.doc.values else path[:-1]
            for signal in missing:
                values = _items(_mapping(declared[signal]).get("values"))
                choices = ", ".join(str(v) for v in values)
                hint = f"add {signal}: one of {choices}" if choices else None
                self.at_key(E204, where, f"{owner} sets no value for output '{signal}'", hint)

    def duplicate_transitions(self) -> None:
        exact: dict[tuple[str, str, str], int] = {}
        by_guard: dict[tuple[str, str], int] = {}
        spaced: dict[str, str] = {}  # guard text -> with its blanks normalised (texts repeat)
        for i, item in enumerate(_items(self.data.get("transitions"))):
            entry = _mapping(item)
            source, target, guard = entry.get("from"), entry.get("to"), entry.get("guard")
            if not (isinstance(source, str) and isinstance(target, str) and isinstance(guard, str)):
                continue
            text = spaced.get(guard)
            if text is None:
                text = spaced[guard] = " ".join(guard.split())
            key, pair = (source, target, text), (source, text)
            first = exact.get(key)
            if first is not None:
                self.at_value(
                    E205,
                    ("transitions", i),
                    f"transition {source} -> {target} is written twice",
                    f"same as transitions[{first}] at line {self.line(('transitions', first))}",
                )
                continue  # the same pair is in by_guard already
            exact[key] = i
            first = by_guard.get(pair)
            if first is not None:
                self.at_value(
                    E205,
                    ("transitions", i),
                    f"transition {source} -> {target} can never fire: transitions[{first}] "
                    f"leaves {source} on the same guard first",
                    f"see line {self.line(('transitions', first))}; change or remove one guard",
                )
            else:
                by_guard[pair] = i

    def line(self, path: DataPath) -> int:
        return self.doc.value_location(path).line or 0

    def encoding(self, name: str, entry: dict[str, Any]) -> None:
        kind = entry.get("type")
        if kind not in ("bool", "enum"):
            return
        base: DataPath = ("inputs", name)
        values = [v for v in _items(entry.get("values")) if isinstance(v, str)]
        table = [e for e in _items(entry.get("encoding")) if isinstance(e, dict)]
        well_formed = "encoding" not in entry or (
            isinstance(entry["encoding"], list)
            and len(table) == len(entry["encoding"])
            and all(_is_raw(e.get("raw")) for e in table)
        )
        raws: list[object] = []
        seen: set[tuple[type, object]] = set()
        known_values = set(values)
        for i, row in enumerate(table):
            raw = row.get("raw")
            if _is_raw(raw) and _raw_key(raw) in seen:
                self.at_value(
                    E206,
                    (*base, "encoding", i, "raw"),
                    f"raw value {_show(raw)} appears twice in the encoding of '{name}'",
                    "each raw value may mean only one thing",
                )
            raws.append(raw)
            if _is_raw(raw):
                seen.add(_raw_key(raw))
            value = row.get("value")
            if kind == "enum" and isinstance(value, str) and values and value not in known_values:
                self.at_value(
                    E206,
                    (*base, "encoding", i, "value"),
                    f"'{value}' is not one of the values of input '{name}'",
                    did_you_mean(value, values),
                )
        if not well_formed:
            return
        if "encoding" in entry and kind == "bool":
            logical = {row.get("value") for row in table if isinstance(row.get("value"), bool)}
            for missing in (True, False):
                if missing not in logical:
                    self.at_value(
                        E206,
                        (*base, "encoding"),
                        f"the encoding of '{name}' never gives {_show(missing)}",
                        f"add an entry {{raw: ..., value: {_show(missing)}}}",
                    )
        if "encoding" in entry:
            domain: list[object] = raws
        else:
            domain = [0, 1] if kind == "bool" else list(values)
        default = entry.get("default")
        if _is_raw(default) and domain and _raw_key(default) not in {_raw_key(v) for v in domain}:
            shown = ", ".join(_show(v) for v in domain)
            self.at_value(
                E206,
                (*base, "default"),
                f"default {_show(default)} of input '{name}' is not one of its raw values {shown}",
                _type_hint(default, domain),
            )

    def number_input(self, name: str, entry: dict[str, Any]) -> None:
        if entry.get("type") != "number":
            return
        bounds = number_range(entry)
        if bounds is None:
            return  # missing or malformed: the schema reports it
        low, high = bounds
        base: DataPath = ("inputs", name)
        if not low < high:
            self.at_value(
                E214,
                (*base, "range"),
                f"the range of '{name}' is [{_show(low)}, {_show(high)}]; the low end must be "
                "below the high end",
                f"write range: [{_show(high)}, {_show(low)}]" if low != high
                else "give the readings the sensor can report, e.g. [0, 400]",
            )
            return
        default = entry.get("default")
        if isinstance(default, int | float) and _is_number(default) and not low <= default <= high:
            self.at_value(
                E214,
                (*base, "default"),
                f"default {_show(default)} of input '{name}' is outside its range "
                f"[{_show(low)}, {_show(high)}]",
                "the default is a reading the sensor could give, e.g. its far end",
            )

    def random_source(self, name: str, entry: dict[str, Any]) -> None:
        base: DataPath = ("random", name)
        values: list[object] = []
        seen: set[tuple[type, object]] = set()
        for i, value in enumerate(_items(entry.get("values"))):
            if _is_raw(value) and _raw_key(value) in seen:
                self.at_value(
                    E207,
                    (*base, "values", i),
                    f"random source '{name}' lists {_show(value)} twice",
                    "each value once; list weights are not supported",
                )
            values.append(value)
            if _is_raw(value):
                seen.add(_raw_key(value))
        disabled = entry.get("disabled")
        if values and _is_raw(disabled) and _raw_key(disabled) not in seen:
            self.at_value(
                E207,
                (*base, "disabled"),
                f"disabled value {_show(disabled)} is not one of the values of '{name}'",
                _type_hint(disabled, values),
            )

    def variable(self, name: str, entry: dict[str, Any]) -> None:
        bounds = variable_range(entry)
        if bounds is None:
            return  # missing or malformed: the schema reports it
        low, high = bounds
        base: DataPath = ("variables", name)
        if not low <= high:
            self.at_value(E217, (*base, "range"),
                          f"the range of variable '{name}' is [{low}, {high}]; the low end must "
                          "not be above the high end", f"write range: [{high}, {low}]")
            return
        if low < -VARIABLE_LIMIT - 1 or high > VARIABLE_LIMIT:
            self.at_value(E217, (*base, "range"),
                          f"the range of variable '{name}' is [{low}, {high}]; variables are "
                          f"32-bit integers ({-VARIABLE_LIMIT - 1} to {VARIABLE_LIMIT})",
                          "narrow the range")
            return
        initial = entry.get("initial")
        if isinstance(initial, int) and not isinstance(initial, bool) and \
                not low <= initial <= high:
            self.at_value(E217, (*base, "initial"),
                          f"initial value {initial} of variable '{name}' is outside its range "
                          f"[{low}, {high}]", "start it inside the range")

    def variable_ranges(self) -> dict[str, tuple[int, int]]:
        """Every well-formed variable's range, by name (malformed ones are reported)."""
        found: dict[str, tuple[int, int]] = {}
        inputs, randoms = _mapping(self.data.get("inputs")), _mapping(self.data.get("random"))
        for name, entry in _mapping(self.data.get("variables")).items():
            bounds = variable_range(_mapping(entry))
            if (bounds is not None and bounds[0] <= bounds[1] and bounds[0] >= -VARIABLE_LIMIT - 1
                    and bounds[1] <= VARIABLE_LIMIT and name not in inputs and name not in randoms):
                found[name] = bounds
        return found

    def actions(self) -> None:
        variables = self.variable_ranges()
        declared = set(_mapping(self.data.get("variables")))
        others = dict.fromkeys(_mapping(self.data.get("inputs")), "an input")
        others.update(dict.fromkeys(_mapping(self.data.get("random")), "a random source"))
        for i, item in enumerate(_items(self.data.get("transitions"))):
            texts = action_texts(_mapping(item))
            parsed: list[Assign] = []
            for relative, text in texts:
                path: DataPath = ("transitions", i, *relative)
                try:
                    action = parse_action(text)
                except ActionSyntaxError as exc:
                    self.guard_problem(path, exc.problem, "action")
                    continue
                if (declared - set(variables)).intersection(
                        (action.target, *expression_names(action.value))):
                    continue  # its declaration is malformed and already reported
                problems = check_action(action, variables, others)
                for problem in problems:
                    self.guard_problem(path, problem, "action")
                if not problems:
                    parsed.append(action)
            if len(parsed) == len(texts):
                self.result.actions[i] = tuple(parsed)

    def symbols(self) -> dict[str, Symbol]:
        table: dict[str, Symbol] = {}
        for name, bounds in self.variable_ranges().items():
            table[name] = Symbol("variable", "number", (), bounds)
        for name, entry in _mapping(self.data.get("random")).items():
            values = _items(_mapping(entry).get("values"))
            if values and all(_is_raw(v) for v in values):
                table[name] = Symbol("random", "enum", tuple(values))
        for name, entry in _mapping(self.data.get("inputs")).items():
            kind = _mapping(entry).get("type")
            values = _items(_mapping(entry).get("values"))
            if kind == "bool":
                table[name] = Symbol("input", "bool", (False, True))
            elif kind == "number":
                limits, unit = number_range(_mapping(entry)), _mapping(entry).get("unit")
                if limits is not None and limits[0] < limits[1]:  # else reported as E214
                    table[name] = Symbol("input", "number", (), limits,
                                         unit if isinstance(unit, str) else "")
            elif kind == "enum" and values and all(isinstance(v, str) for v in values):
                table[name] = Symbol("input", "enum", tuple(values))
        return table

    def guards(self) -> None:
        symbols = self.symbols()
        declared = (set(_mapping(self.data.get("inputs"))) | set(_mapping(self.data.get("random")))
                    | set(_mapping(self.data.get("variables"))))
        unusable = declared - set(symbols)
        # A guard's verdict depends only on its text (the symbols are the same for every
        # transition), and large machines repeat a few texts thousands of times: parse and
        # check each text once. The Guard is frozen, so transitions can share it.
        verdicts: dict[str, tuple[Guard | None, tuple[GuardProblem, ...]]] = {}
        for i, item in enumerate(_items(self.data.get("transitions"))):
            text = _mapping(item).get("guard")
            if not isinstance(text, str):
                continue
            verdict = verdicts.get(text)
            if verdict is None:
                verdict = verdicts[text] = _guard_verdict(text, symbols, unusable)
            guard, problems = verdict
            for problem in problems:
                self.guard_problem(("transitions", i, "guard"), problem)
            if guard is not None:
                self.result.guards[i] = guard

    def guard_problem(self, path: DataPath, problem: GuardProblem, what: str = "guard") -> None:
        location = self.doc.value_location(path)
        info = self.doc.scalars.get(path)
        offset = info.value_offset if info is not None else None
        message = problem.message
        if offset is not None and location.col is not None:
            location = Location(
                location.file, location.line, location.col + offset + problem.offset, path
            )
        else:
            message += f" ({what} col {problem.offset + 1})"
        self.result.diagnostics.append(
            Diagnostic(problem.code, message, location, hint=problem.hint)
        )


def _guard_verdict(text: str, symbols: dict[str, Symbol],
                   unusable: set[str]) -> tuple[Guard | None, tuple[GuardProblem, ...]]:
    """The guard of ``text`` if it is well formed, else ``None``; and its problems."""
    try:
        guard = parse_guard(text)
    except GuardSyntaxError as exc:
        return None, (exc.problem,)
    if unusable.intersection(referenced_names(guard)):
        return None, ()  # its declaration is malformed and already reported; don't guess a type
    problems = tuple(check_guard(guard, symbols))
    return (None if problems else guard), problems


def check_document(doc: YamlDocument) -> CheckResult:
    """Run every semantic check on ``doc``; see the module docstring for what is skipped."""
    return _Checker(doc).run()
