"""fsm-engine: run robot behaviour written as tables.

Load a machine with :func:`load_machine`, run it with :class:`Interpreter`; providers for time,
inputs and random values are in :mod:`fsm_engine.providers`.

The loader (and with it YAML and jsonschema) is imported on first use of :func:`load_machine`
or :func:`load_machine_text`, so ``import fsm_engine.cli`` and ``fsm-engine --help`` stay fast.
"""

from typing import TYPE_CHECKING, Any

from .errors import (
    Diagnostic,
    FsmError,
    Location,
    MachineError,
    ProviderError,
    RunError,
    ScriptError,
    Severity,
)
from .interpreter import Interpreter, Snapshot, TickInputs, initial_snapshot, step
from .model import Input, Machine, Output, RandomSource, State, Transition

if TYPE_CHECKING:
    from .loader import load_machine, load_machine_text

__version__ = "0.1.0"

_LAZY = {"load_machine", "load_machine_text"}


def __getattr__(name: str) -> Any:
    # PEP 562: the loader's names resolve on first use (see the module docstring).
    if name in _LAZY:
        from . import loader

        value = getattr(loader, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "Diagnostic",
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
    "__version__",
    "initial_snapshot",
    "load_machine",
    "load_machine_text",
    "step",
]
