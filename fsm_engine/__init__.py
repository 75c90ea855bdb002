"""fsm-engine: run robot behaviour written as tables.

Load a machine with :func:`load_machine`, run it with :class:`Interpreter`; providers for time,
inputs and random values are in :mod:`fsm_engine.providers`.

Only :mod:`fsm_engine.errors` is imported with the package; the interpreter, the model and the
loader (and with it YAML and jsonschema) on first use of one of their names here, so that
``import fsm_engine.cli`` and ``fsm-engine --help`` stay fast.
"""

from typing import TYPE_CHECKING, Any

from .errors import (
    Diagnostic,
    DocumentError,
    FsmError,
    Location,
    MachineError,
    ProviderError,
    RunError,
    ScriptError,
    Severity,
)

if TYPE_CHECKING:
    from .actions import VariableRangeError
    from .interpreter import Interpreter, Snapshot, TickInputs, initial_snapshot, step
    from .loader import load_machine, load_machine_text
    from .model import Input, Machine, Output, RandomSource, State, Transition, Variable

from ._version import __version__ as __version__  # one place; see fsm_engine/_version.py

_LAZY = {
    **dict.fromkeys(("Interpreter", "Snapshot", "TickInputs", "initial_snapshot", "step"),
                    "interpreter"),
    **dict.fromkeys(("load_machine", "load_machine_text"), "loader"),
    **dict.fromkeys(("Input", "Machine", "Output", "RandomSource", "State", "Transition",
                     "Variable"), "model"),
    "VariableRangeError": "actions",
}


def __getattr__(name: str) -> Any:
    # PEP 562: these names resolve on first use (see the module docstring).
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "Diagnostic",
    "DocumentError",
    "FsmError",
    "Input",
    "Interpreter",
    "Location",
    "Machine",
    "MachineError",
    "Output",
    "ProviderError",
    "RandomSource",
    "RunError",
    "ScriptError",
    "Severity",
    "Snapshot",
    "State",
    "TickInputs",
    "Transition",
    "Variable",
    "VariableRangeError",
    "__version__",
    "initial_snapshot",
    "load_machine",
    "load_machine_text",
    "step",
]
