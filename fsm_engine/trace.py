"""Trace records: a :class:`~fsm_engine.interpreter.Snapshot` as a JSON-ready dict and back.

One record per tick, as written by ``fsm-engine run --format jsonl``. Imports the model and
the interpreter's Snapshot; never the CLI.
"""

from __future__ import annotations

import json
from typing import Any

from .interpreter import Snapshot
from .model import Transition

__all__ = ["record_line", "snapshot_record", "transition_record"]


def transition_record(transition: Transition | None) -> dict[str, Any] | None:
    """``{"index", "from", "to", "guard"}`` for a transition, ``None`` for none."""
    if transition is None:
        return None
    return {
        "index": transition.index,
        "from": transition.source,
        "to": transition.target,
        "guard": transition.guard_text,
    }


def snapshot_record(snapshot: Snapshot) -> dict[str, Any]:
    """The JSON object of one tick: tick, t (seconds), state, outputs, inputs, draws, fired."""
    return {
        "tick": snapshot.tick,
        "t": snapshot.time_ms / 1000,
        "state": snapshot.state,
        "time_in_state": snapshot.time_in_state_ms / 1000,
        "outputs": dict(snapshot.outputs),
        "inputs": dict(snapshot.raw_inputs),
        "draws": dict(snapshot.draws),
        "fired": transition_record(snapshot.fired),
    }


def record_line(record: dict[str, Any]) -> str:
    """One JSON Lines line (no newline): compact, keys in insertion order, non-ASCII kept."""
    return json.dumps(record, ensure_ascii=False, separators=(",", ":"))
