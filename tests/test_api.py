"""The public API: every exported name exists and is documented; providers satisfy the Protocols.

The assignments at the bottom are checked by ``mypy --strict`` (run by .ci/run on this file):
each concrete provider is assignable to its Protocol.
"""

from __future__ import annotations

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
    InputProvider,
    MonotonicClock,
    RandomProvider,
    ScriptedInputs,
    SeededRandom,
    SequenceRandom,
    VirtualClock,
)

PUBLIC_MODULES = ["fsm_engine", "fsm_engine.providers", "fsm_engine.errors", "fsm_engine.model",
                  "fsm_engine.interpreter"]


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
     (DisabledRandom(), RandomProvider), (FixedRandom(0), RandomProvider),
     (SequenceRandom([0]), RandomProvider), (SeededRandom(0), RandomProvider),
     (VirtualClock(), Clock), (MonotonicClock(), Clock)],
)
def test_each_provider_satisfies_its_protocol_at_run_time(provider: object, protocol: type) -> None:
    assert isinstance(provider, protocol)


def test_the_error_tree_extends_builtins() -> None:
    assert issubclass(fsm_engine.MachineError, fsm_engine.FsmError)
    assert issubclass(fsm_engine.MachineError, ValueError)
    assert issubclass(fsm_engine.ScriptError, ValueError)
    assert issubclass(fsm_engine.ProviderError, fsm_engine.RunError)
    assert issubclass(fsm_engine.RunError, RuntimeError)


# Checked statically by mypy: a concrete class that drifts from its Protocol fails CI.
_inputs: list[InputProvider] = [ConstantInputs({}), ScriptedInputs([])]
_random: list[RandomProvider] = [DisabledRandom(), FixedRandom(0), SequenceRandom([0]),
                                 SeededRandom(0)]
_clocks: list[Clock] = [VirtualClock(), MonotonicClock()]


DOCUMENTED_MODULES = ["fsm_engine", "fsm_engine.providers", "fsm_engine.analysis",
                      "fsm_engine.export", "fsm_engine.realtime", "fsm_engine.trace",
                      "fsm_engine.replay", "fsm_engine.sim", "fsm_engine.wiring",
                      "fsm_engine.gpio", "fsm_engine.generate"]


@pytest.mark.parametrize("module_name", DOCUMENTED_MODULES)
def test_docs_api_md_names_every_public_name(module_name: str) -> None:
    page = (Path(__file__).resolve().parents[1] / "docs" / "api.md").read_text(encoding="utf-8")
    module = importlib.import_module(module_name)
    missing = [name for name in module.__all__ if not re.search(rf"\b{name}\b", page)]
    assert missing == [], f"docs/api.md does not mention {module_name}: {missing}"
