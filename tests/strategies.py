"""The suite's random valid machines: a re-export of the shipped :mod:`fsm_engine.testing`.

Kept so test modules can go on writing ``from tests.strategies import machines``.
"""

from __future__ import annotations

from fsm_engine.testing import MachineSpec, machine_specs, machine_texts, machines

__all__ = ["MachineSpec", "machine_specs", "machine_texts", "machines"]
