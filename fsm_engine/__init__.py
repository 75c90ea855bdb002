"""fsm-engine: run robot behaviour written as tables.

Load a machine with :func:`load_machine`, run it with :class:`Interpreter`; providers for time,
inputs and random values are in :mod:`fsm_engine.providers`.
"""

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
from .interpreter import Interpreter, Snapshot, TickInputs, initial_snapshot, step
from .loader import load_machine, load_machine_text
from .model import Input, Machine, Output, RandomSource, State, Transition

__version__ = "0.1.0"
"""The version of fsm-engine (of the ``robot-fsm-engine`` distribution)."""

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
    "__version__",
    "initial_snapshot",
    "load_machine",
    "load_machine_text",
    "step",
]
