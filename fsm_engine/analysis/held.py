"""The outputs a Mealy machine holds: the exact exploration with the held outputs added.

Outputs never decide a guard (docs/semantics.md S25), so the configurations a Mealy machine
reaches are those of :func:`.explore.explore` (with the variables' values, S19-S22, followed as
it follows them); the held outputs (S27) only ride along with each. Searching (configuration,
held outputs) breadth first gives every (state, held outputs) pair the machine can reach and,
per transition, every combination of outputs held when it fires: what ``fsm-engine convert
--to moore`` splits states by (S29) and what ``check`` reads a redundant output of a transition
from (W414). Imports the model and :mod:`.explore`; never the loader, the interpreter or the
CLI.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Literal

from ..actions import VariableRangeError
from ..model import Machine, Transition, held_after
from .explore import MAX_CONFIGURATIONS, Effects, Guards, Mode

__all__ = ["Held", "HeldOutputs", "explore_held", "outputs_after", "start_outputs"]

Held = tuple[str, ...]
"""Every output's held value, in declared output order."""


@dataclass(frozen=True, slots=True)
class HeldOutputs:
    """What the search found.

    Attributes:
        pairs: every reachable (state, held outputs), in the order the search met them.
        before: per transition index, the held outputs at each tick it can fire at.
        stopped: ``None`` when the search is complete; ``"pairs"`` or ``"configurations"``
            when it stopped at the limit of that name (then ``pairs`` and ``before`` are only
            part of the truth).
    """

    pairs: dict[tuple[str, Held], None]
    before: dict[int, set[Held]]
    stopped: Literal["pairs", "configurations"] | None


def start_outputs(machine: Machine) -> Held:
    """The outputs at tick 0, in declared output order (S26)."""
    return tuple(machine.start_outputs[o.name] for o in machine.outputs)


def outputs_after(machine: Machine, held: Held, transition: Transition) -> Held:
    """``held`` once ``transition`` has fired (S27: what it sets; the rest holds)."""
    if not transition.outputs:
        return held
    names = [o.name for o in machine.outputs]
    after = held_after(dict(zip(names, held, strict=True)), transition.outputs)
    return tuple(after[name] for name in names)


def explore_held(machine: Machine, mode: Mode = "enabled", guards: Guards | None = None, *,
                 max_pairs: int | None = None,
                 max_configurations: int = MAX_CONFIGURATIONS) -> HeldOutputs:
    """Breadth-first search of (configuration, held outputs) over all input sequences.

    Args:
        mode: the RNG mode (``enabled``: every random value possible).
        guards: the analysis's compiled guards, if it has them already.
        max_pairs: stop once more (state, held outputs) pairs than this are found.
        max_configurations: stop once more search nodes than this are reached.

    Raises:
        TooLargeError: a state's guards are past a limit of the analysis (E405).
    """
    guards = guards if guards is not None else Guards(machine)
    guards.check_limits()
    tables = {state.name: guards.table(state.name, mode) for state in machine.states}
    effects = Effects(machine)
    start = (machine.initial, 0, start_outputs(machine),
             tuple(v.initial for v in machine.variables))
    seen = {start}
    pairs: dict[tuple[str, Held], None] = {(start[0], start[2]): None}
    before: dict[int, set[Held]] = {}
    queue = deque([start])
    while queue:
        state, ticks, held, memory = queue.popleft()
        table = tables[state]
        if ticks < table.cap:
            ticks += 1
        time_class = table.time_class(ticks) if table.cap else 0
        for position in table.outcomes(time_class, table.seen(memory)):
            if position is None:
                key = (state, ticks, held, memory)
            else:
                transition = table.transitions[position]
                before.setdefault(transition.index, set()).add(held)
                after = effects.after(transition, memory)
                if isinstance(after, VariableRangeError):
                    continue  # S22: the run stops at this tick; it holds nothing after it
                key = (transition.target, 0, outputs_after(machine, held, transition), after)
            if key in seen:
                continue
            seen.add(key)
            queue.append(key)
            pairs.setdefault((key[0], key[2]), None)
            if max_pairs is not None and len(pairs) > max_pairs:
                return HeldOutputs(pairs, before, "pairs")
            if len(seen) > max_configurations:
                return HeldOutputs(pairs, before, "configurations")
    return HeldOutputs(pairs, before, None)
