"""The obstacle-avoider in other Python FSM libraries, for bench_tick.py; each is optional."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable

from fsm_engine.model import Machine
from fsm_engine.providers import ScriptedInputs

Runner = Callable[[Machine, int], tuple[float, str, int]]
Scenario = Callable[[int], ScriptedInputs]

PEERS = ("transitions", "statemachine", "sismic")


def missing() -> list[str]:
    """Peer libraries that are not installed."""
    return [name for name in PEERS if importlib.util.find_spec(name) is None]


def available(scenario: Scenario, seed: int) -> dict[str, Runner]:
    """Runners for the installed peers."""
    return {}
