"""Exact analysis of a machine: reachability, dead transitions, traps, nondeterminism, stalls.

:func:`analyse` explores the machine's configuration graph with the RNG enabled and disabled
(see :mod:`.explore`), runs the checks of :mod:`.findings` for the mode asked, and returns a
:class:`Report`. Imports the model, the errors and the guard compiler; never the loader, the
interpreter or the CLI (the CLI and the tests replay witnesses through the interpreter).
"""

from __future__ import annotations

import gc
from dataclasses import dataclass, replace
from typing import Any

from ..errors import Severity
from ..model import Machine, Transition
from .explore import (
    Configuration,
    Exploration,
    Guards,
    Mode,
    Progress,
    TooLargeError,
    configuration_of,
    explore,
)
from .findings import Finding, dead_transitions, find_all, overlaps, random_decides
from .witness import Witness, build_witness

__all__ = [
    "Configuration",
    "Finding",
    "Mode",
    "Progress",
    "Report",
    "TooLargeError",
    "Witness",
    "analyse",
    "configuration_of",
]


@dataclass(frozen=True)
class Report:
    """What :func:`analyse` found.

    Attributes:
        mode: the RNG mode checked.
        reachable: reachable states, in declared order (in ``mode``).
        unreachable: the other states, in declared order.
        configurations: every reachable configuration (in ``mode``).
        dead: transitions that never fire (in ``mode``), in file order.
        deterministic: per mode (``"disabled"``, ``"enabled"``), whether the run is a pure
            function of the inputs: no random value ever decides what fires (spec footnote 1).
            The declared order decides between guards that hold at once (S6), so overlaps do
            not make a run nondeterministic; with the RNG disabled this is always proved.
        random_states: per mode, the reachable states where a random value decides.
        overlap_count: per mode, the pairs of transitions the declared order decides between
            (:func:`.findings.overlaps`); 0 means the guards of every state are exclusive.
        findings: every finding, in file order.
        exploration: the configuration graph of ``mode``.
    """

    machine: Machine
    mode: Mode
    reachable: tuple[str, ...]
    unreachable: tuple[str, ...]
    configurations: frozenset[Configuration]
    dead: tuple[Transition, ...]
    deterministic: dict[str, bool]
    random_states: dict[str, tuple[str, ...]]
    overlap_count: dict[str, int]
    findings: tuple[Finding, ...]
    exploration: Exploration

    def witness(self, state: str) -> Witness:
        """A shortest run that reaches ``state``. Raises ``KeyError`` if it is unreachable."""
        return build_witness(self.exploration, self.exploration.entries[state])

    @property
    def has_errors(self) -> bool:
        """Whether any finding is an error."""
        return any(f.severity is Severity.ERROR for f in self.findings)

    @property
    def has_warnings(self) -> bool:
        """Whether any finding is a warning (what ``check --strict`` fails on, besides errors)."""
        return any(f.severity is Severity.WARNING for f in self.findings)

    def to_json(self) -> dict[str, Any]:
        """The JSON shape of ``fsm-engine check --format json``."""
        return {
            "machine": self.machine.name,
            "file": self.machine.source,
            "rng": self.mode,
            "states": {"reachable": list(self.reachable), "unreachable": list(self.unreachable)},
            "transitions": {"dead": [_transition_json(t) for t in self.dead]},
            "deterministic": {"rng_disabled": self.deterministic["disabled"],
                              "rng_enabled": self.deterministic["enabled"]},
            "random_decides": {"rng_disabled": list(self.random_states["disabled"]),
                               "rng_enabled": list(self.random_states["enabled"])},
            "overlaps": {"rng_disabled": self.overlap_count["disabled"],
                         "rng_enabled": self.overlap_count["enabled"]},
            "exclusive_guards": self.machine.exclusive_guards,
            "findings": [f.to_json() for f in self.findings],
        }


def _transition_json(transition: Transition) -> dict[str, Any]:
    return {"index": transition.index, "from": transition.source, "to": transition.target,
            "guard": transition.guard_text}


def analyse(machine: Machine, rng: Mode = "enabled", *,
            progress: Progress | None = None) -> Report:
    """Explore every configuration of ``machine`` and check it.

    Args:
        machine: a loaded machine.
        rng: ``"enabled"`` (every random value possible) or ``"disabled"`` (each random
            source fixed to its disabled value).
        progress: called now and then with a line saying how far a long analysis got.

    Returns:
        The report for that mode; ``deterministic`` covers both modes. Witnesses are built
        when first read (:attr:`Finding.witness`).

    Raises:
        TooLargeError: the machine is past a documented limit of the analysis (E405).
    """
    if rng not in ("enabled", "disabled"):
        raise ValueError(f"rng must be 'enabled' or 'disabled', not {rng!r}")
    # The analysis builds hundreds of thousands of small objects and no reference cycles:
    # the cyclic garbage collector, rescanning them all again and again, only costs time.
    paused = gc.isenabled()
    gc.disable()
    try:
        return _analyse(machine, rng, progress)
    finally:
        if paused:
            gc.enable()


def _analyse(machine: Machine, rng: Mode, progress: Progress | None) -> Report:
    guards = Guards(machine)
    enabled = explore(machine, "enabled", guards, progress)
    # Without random sources both modes explore the same graph: explore it once.
    disabled = explore(machine, "disabled", guards, progress) if machine.random_sources else (
        replace(enabled, mode="disabled"))
    checked = enabled if rng == "enabled" else disabled
    graphs = {"disabled": disabled, "enabled": enabled}
    reachable = checked.reachable_states
    return Report(
        machine=machine,
        mode=rng,
        reachable=tuple(s for s in machine.state_names if s in reachable),
        unreachable=tuple(s for s in machine.state_names if s not in reachable),
        configurations=frozenset(checked.parents),
        dead=tuple(dead_transitions(checked)),
        deterministic={mode: not random_decides(graph) for mode, graph in graphs.items()},
        random_states={mode: tuple(random_decides(graph)) for mode, graph in graphs.items()},
        overlap_count={mode: len(overlaps(graph)) for mode, graph in graphs.items()},
        findings=tuple(find_all(checked, enabled, disabled)),
        exploration=checked,
    )
