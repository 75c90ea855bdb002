"""fsm_engine.errors: locations and diagnostics render as ``file:line:col CODE message (hint)``;
the helpers that shape messages; the exception tree and the error each file kind raises."""

from __future__ import annotations

import ast
import importlib
import re
import sys
from pathlib import Path

import pytest

from fsm_engine import errors
from fsm_engine.errors import (
    Diagnostic,
    DocumentError,
    FsmError,
    Location,
    MachineError,
    ProviderError,
    RunError,
    ScriptError,
    Severity,
    clip,
    did_you_mean,
    document_error,
    file_order,
    listed,
    lone_surrogate,
)
from tests.paths import ROOT


@pytest.mark.parametrize(("location", "text"), [
    (Location("m.yaml"), "m.yaml"),
    (Location("m.yaml", 3), "m.yaml:3"),
    (Location("m.yaml", 3, 7), "m.yaml:3:7"),
    (Location("m.yaml", None, 7), "m.yaml"),  # a column without a line says nothing
])
def test_a_location_prints_only_what_it_knows(location: Location, text: str) -> None:
    assert str(location) == text


def test_the_json_path_uses_dots_for_keys_and_brackets_for_indexes() -> None:
    assert Location("m.yaml", path=("transitions", 2, "guard")).json_path == \
        "$.transitions[2].guard"
    assert Location("m.yaml").json_path == "$"


def test_a_diagnostic_prints_location_code_message_and_hint() -> None:
    where = Location("m.yaml", 4, 11)
    assert str(Diagnostic("E201", "unknown state 'Go'", where, hint="did you mean 'Goal'?")) == \
        "m.yaml:4:11: E201 unknown state 'Go' (did you mean 'Goal'?)"
    assert str(Diagnostic("W401", "unreachable", where, Severity.WARNING)) == \
        "m.yaml:4:11: W401 unreachable"


def test_locations_and_diagnostics_are_frozen_values() -> None:
    where = Location("m.yaml", 1, 1)
    assert where == Location("m.yaml", 1, 1)
    assert len({where, Location("m.yaml", 1, 1)}) == 1
    with pytest.raises(AttributeError):
        where.line = 2  # type: ignore[misc]


def test_file_order_sorts_by_line_then_column_then_code() -> None:
    found = [Diagnostic("E2", "", Location("f", 2, 1)), Diagnostic("E9", "", Location("f", 1, 5)),
             Diagnostic("E1", "", Location("f", 1, 5)), Diagnostic("E0", "", Location("f"))]
    assert [(d.location.line, d.code) for d in sorted(found, key=file_order)] == [
        (None, "E0"), (1, "E1"), (1, "E9"), (2, "E2")]


def test_listed_keeps_a_short_list_and_cuts_the_middle_of_a_long_one() -> None:
    assert listed(["a", "b", "c"]) == "a, b, c"
    assert listed(range(401)) == "0, 1, 2, 3, 4, 5, 6, ..., 400 (401 values)"
    assert listed(range(8)) == "0, 1, 2, 3, 4, 5, 6, 7"


def test_clip_cuts_long_text_to_the_limit_with_an_ellipsis() -> None:
    assert clip("short") == "short"
    cut = clip("x" * 100)
    assert len(cut) == 40
    assert cut.endswith("...")
    assert clip("abcdef", limit=5) == "ab..."


def test_lone_surrogate_finds_what_utf8_cannot_encode() -> None:
    assert lone_surrogate("fine é ✓") is None
    assert lone_surrogate("bad \ud800 here") == "\ud800"


@pytest.mark.parametrize(("word", "options", "hint"), [
    ("Turn_Left", ["Turn_left", "Start"], "did you mean 'Turn_left'?"),
    ("of", ["Off", "On"], "did you mean 'Off'?"),  # case-only slips count as closest
    ("Strat", ["Start", "Stop"], "did you mean 'Start'?"),
    ("Start", ["Start", "Stop"], None),  # already an option
    ("zzzzzz", ["Start", "Stop"], None),
    (3, ["3"], None),  # not text
    ("x" * 101, ["x" * 101 + "y"], None),  # too long to compare cheaply
])
def test_did_you_mean_suggests_the_closest_option(word: object, options: list[str],
                                                  hint: str | None) -> None:
    assert did_you_mean(word, options) == hint


def test_a_document_error_carries_every_diagnostic_and_its_kind() -> None:
    first = Diagnostic("E101", "one", Location("w.yaml", 1, 1))
    second = Diagnostic("E102", "two", Location("w.yaml", 2, 1))
    error = document_error("wiring", [first, second])
    assert type(error) is ScriptError
    assert error.kind == "wiring"
    assert error.diagnostics == (first, second)
    assert str(error) == f"{first}\n{second}"
    machine = document_error("machine", [first])
    assert type(machine) is MachineError
    assert machine.kind == "machine"
    assert ScriptError([]).kind == "option"
    assert str(ScriptError([])) == "no diagnostics"


def test_the_error_classes_extend_the_builtins_callers_catch() -> None:
    assert issubclass(DocumentError, ValueError)
    assert issubclass(MachineError, DocumentError)
    assert issubclass(RunError, RuntimeError)
    assert issubclass(ProviderError, RunError)
    error = ProviderError("no answer", provider="inputs", tick=7)
    assert (error.provider, error.tick) == ("inputs", 7)
    assert str(error) == "tick 7: inputs provider: no answer"


def _public_error_classes() -> dict[str, str]:
    """Every public exception class defined in fsm_engine that extends FsmError: name → module."""
    found: dict[str, str] = {}
    for path in sorted((ROOT / "fsm_engine").rglob("*.py")):
        module_name = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(
            ".__init__")
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                value = getattr(importlib.import_module(module_name), node.name)
                if isinstance(value, type) and issubclass(value, FsmError):
                    found[node.name] = module_name
    return found


def test_the_exception_tree_in_the_docstring_names_every_error_class() -> None:
    assert errors.__doc__ is not None
    tree = errors.__doc__.split("::", 1)[1]
    # The first name on each line of the tree is a class; builtins follow in parentheses.
    drawn = set(re.findall(r"^[\s│├└─]*([A-Z][A-Za-z]+Error)\b", tree, re.MULTILINE))
    classes = _public_error_classes()
    assert {"FsmError", "ProviderError", "DotMissingError", "ScriptError"} <= set(classes)
    assert set(classes) - drawn == set(), "draw these in the tree of fsm_engine/errors.py"
    assert drawn - set(classes) == set(), "the tree names classes that do not exist"


def _option_names_as_places() -> list[str]:
    """Places in library code (outside fsm_engine/cli) where a command-line option is used as
    the file of a Location or as the default ``source`` a diagnostic would name."""
    found = []
    for path in sorted((ROOT / "fsm_engine").rglob("*.py")):
        if "cli" in path.relative_to(ROOT / "fsm_engine").parts:
            continue
        where = path.relative_to(ROOT)
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id == "Location" and node.args
                    and isinstance(node.args[0], ast.Constant)
                    and str(node.args[0].value).startswith("-")):
                found.append(f"{where}:{node.lineno}: Location({node.args[0].value!r})")
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                arguments = node.args
                named = [*arguments.posonlyargs, *arguments.args][-len(arguments.defaults):] \
                    if arguments.defaults else []
                pairs = [*zip(named, arguments.defaults, strict=True),
                         *zip(arguments.kwonlyargs, arguments.kw_defaults, strict=True)]
                for argument, default in pairs:
                    if (isinstance(default, ast.Constant) and isinstance(default.value, str)
                            and default.value.startswith("--")):
                        found.append(f"{where}:{node.lineno}: {node.name}("
                                     f"{argument.arg}={default.value!r})")
    return found


def test_library_code_never_locates_a_problem_at_a_command_line_option() -> None:
    """The CLI knows its option names; the library names the file or the text it was given
    (E612 names the arena name, E610 the wiring file, random_from_spec its ``source``)."""
    assert _option_names_as_places() == []


def test_the_option_scan_finds_what_it_forbids(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    package = tmp_path / "fsm_engine"
    package.mkdir()
    (package / "bad.py").write_text(
        "def load(name, *, source='--arena'):\n    return Location('--arena')\n",
        encoding="utf-8")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert _option_names_as_places() == [
        "fsm_engine/bad.py:1: load(source='--arena')", "fsm_engine/bad.py:2: Location('--arena')"]
