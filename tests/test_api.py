"""The public API: every exported name exists and is documented; providers satisfy the Protocols.

The assignments at the bottom are checked by ``mypy --strict`` (run by .ci/run on this file):
each concrete provider is assignable to its Protocol.
"""

from __future__ import annotations

import ast
import builtins
import importlib
import importlib.resources
import inspect
import re
from pathlib import Path

import pytest

import fsm_engine
from fsm_engine.providers import (
    Clock,
    ConstantInputs,
    DisabledRandom,
    FixedRandom,
    HeldInputProvider,
    InputProvider,
    MonotonicClock,
    RandomProvider,
    ScriptedInputs,
    SeededRandom,
    SequenceRandom,
    VirtualClock,
)
from tests.paths import ROOT

PUBLIC_MODULES = ["fsm_engine", "fsm_engine.providers", "fsm_engine.errors", "fsm_engine.model",
                  "fsm_engine.interpreter", "fsm_engine.testing"]


@pytest.mark.parametrize("module_name", PUBLIC_MODULES)
def test_every_exported_name_exists_and_has_a_docstring(module_name: str) -> None:
    module = importlib.import_module(module_name)
    assert module.__doc__
    for name in module.__all__:
        value = getattr(module, name)
        if inspect.isclass(value) or inspect.isfunction(value):
            assert inspect.getdoc(value), f"{module_name}.{name} has no docstring"


def test_the_package_is_typed() -> None:
    assert importlib.resources.files("fsm_engine").joinpath("py.typed").is_file()


@pytest.mark.parametrize(
    ("provider", "protocol"),
    [(ConstantInputs({}), InputProvider), (ScriptedInputs([]), InputProvider),
     (ConstantInputs({}), HeldInputProvider), (ScriptedInputs([]), HeldInputProvider),
     (DisabledRandom(), RandomProvider), (FixedRandom(0), RandomProvider),
     (SequenceRandom([0]), RandomProvider), (SeededRandom(0), RandomProvider),
     (VirtualClock(), Clock), (MonotonicClock(), Clock)],
)
def test_each_provider_satisfies_its_protocol_at_run_time(provider: object, protocol: type) -> None:
    assert isinstance(provider, protocol)


def test_the_error_tree_extends_builtins() -> None:
    assert issubclass(fsm_engine.MachineError, fsm_engine.FsmError)
    assert issubclass(fsm_engine.MachineError, fsm_engine.DocumentError)
    assert issubclass(fsm_engine.ScriptError, fsm_engine.DocumentError)
    assert issubclass(fsm_engine.DocumentError, ValueError)
    assert issubclass(fsm_engine.MachineError, ValueError)
    assert issubclass(fsm_engine.ScriptError, ValueError)
    assert issubclass(fsm_engine.ProviderError, fsm_engine.RunError)
    assert issubclass(fsm_engine.RunError, RuntimeError)


# Checked statically by mypy: a concrete class that drifts from its Protocol fails CI.
_inputs: list[InputProvider] = [ConstantInputs({}), ScriptedInputs([])]
_held: list[HeldInputProvider] = [ConstantInputs({}), ScriptedInputs([])]
_random: list[RandomProvider] = [DisabledRandom(), FixedRandom(0), SequenceRandom([0]),
                                 SeededRandom(0)]
_clocks: list[Clock] = [VirtualClock(), MonotonicClock()]


DOCUMENTED_MODULES = ["fsm_engine", "fsm_engine.providers", "fsm_engine.analysis",
                      "fsm_engine.export", "fsm_engine.realtime", "fsm_engine.trace",
                      "fsm_engine.replay", "fsm_engine.sim", "fsm_engine.wiring",
                      "fsm_engine.gpio", "fsm_engine.testing", "fsm_engine.codes",
                      "fsm_engine.documents", "fsm_engine.generate"]


@pytest.mark.parametrize("module_name", DOCUMENTED_MODULES)
def test_docs_api_md_names_every_public_name(module_name: str) -> None:
    page = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    module = importlib.import_module(module_name)
    missing = [name for name in module.__all__ if not re.search(rf"\b{name}\b", page)]
    assert missing == [], f"docs/api.md does not mention {module_name}: {missing}"


def test_docs_api_md_writes_bare_only_names_that_are_exported() -> None:
    """A class-like name written bare (`Table`) must be public somewhere; others are written
    qualified (`fsm_engine.export.markdown.Table`), so readers know where to import it from."""
    page = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    public = {name for module_name in [*DOCUMENTED_MODULES, *PUBLIC_MODULES]
              for name in importlib.import_module(module_name).__all__}
    bare = set(re.findall(r"`([A-Z][A-Za-z0-9_]*)[`(.\[]", page))
    unknown = sorted(name for name in bare if name not in public and not hasattr(builtins, name))
    assert unknown == [], f"docs/api.md names {unknown}, which no documented module exports"


def _module_level_names() -> tuple[set[str], set[str]]:
    """Names assigned at module level anywhere in the package, and those of them followed by
    an attribute docstring (the string literal on the next statement)."""
    assigned: set[str] = set()
    documented: set[str] = set()
    package = Path(fsm_engine.__file__).parent
    for path in package.rglob("*.py"):
        body = ast.parse(path.read_text(encoding="utf-8")).body
        for statement, following in zip(body, [*body[1:], None], strict=True):
            targets = (statement.targets if isinstance(statement, ast.Assign) else
                       [statement.target] if isinstance(statement, ast.AnnAssign) else [])
            names = {target.id for target in targets if isinstance(target, ast.Name)}
            assigned |= names
            if (isinstance(following, ast.Expr) and isinstance(following.value, ast.Constant)
                    and isinstance(following.value.value, str)):
                documented |= names
    return assigned, documented


def test_every_public_constant_and_type_alias_has_a_docstring() -> None:
    """Issue #9: `analysis.Mode` had none. Classes and functions: the test above."""
    assigned, documented = _module_level_names()
    public = {name: getattr(module, name) for module in map(
        importlib.import_module, [*DOCUMENTED_MODULES, *PUBLIC_MODULES]) for name in module.__all__}
    data = {name for name, value in public.items() if name in assigned
            and not inspect.isclass(value) and not callable(getattr(value, "__wrapped__", None))
            and not inspect.isroutine(value)}
    assert {"Mode", "RawValue", "DEFAULT_ARENA"} <= data  # the scan sees them
    assert sorted(data - documented) == []
