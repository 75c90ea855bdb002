"""Providers: where a running machine gets its time, its inputs and its random values.

``base`` holds the Protocols only; ``clock``, ``random`` and ``inputs`` hold implementations.
Any object with the right methods works; plain callables are accepted where one function
suffices (see :func:`fsm_engine.providers.base.as_input_provider`).
"""

from .base import (
    Clock,
    HeldInputProvider,
    InputProvider,
    InputsLike,
    OutputProvider,
    OutputsLike,
    RandomLike,
    RandomProvider,
    as_input_provider,
    as_output_provider,
    as_random_provider,
)
from .clock import MonotonicClock, VirtualClock
from .inputs import ConstantInputs, ScriptedInputs
from .random import DisabledRandom, FixedRandom, SeededRandom, SequenceRandom, random_from_spec

__all__ = [
    "Clock",
    "ConstantInputs",
    "DisabledRandom",
    "FixedRandom",
    "HeldInputProvider",
    "InputProvider",
    "InputsLike",
    "MonotonicClock",
    "OutputProvider",
    "OutputsLike",
    "RandomLike",
    "RandomProvider",
    "ScriptedInputs",
    "SeededRandom",
    "SequenceRandom",
    "VirtualClock",
    "as_input_provider",
    "as_output_provider",
    "as_random_provider",
    "random_from_spec",
]
