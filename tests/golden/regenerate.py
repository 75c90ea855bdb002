"""Rewrite the golden traces after a deliberate change of behaviour.

Run ``python tests/golden/regenerate.py``, then review ``git diff tests/golden`` tick by tick:
a golden file changes only when the semantics (docs/semantics.md) or the machine changed.
"""

from __future__ import annotations

import io
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from fsm_engine.cli import main  # noqa: E402

# golden file name -> the `fsm-engine` arguments that produce it
GOLDEN = {
    "obstacle_avoider_demo.jsonl": ["run", "--format", "jsonl"],
    "obstacle_avoider_left_right.jsonl": [
        "run",
        "--format",
        "jsonl",
        "--rng",
        "sequence:1,0",
        "--until",
        "12",
    ],
    "obstacle_avoider_demo.csv": ["run", "--format", "csv", "--ticks", "60"],
}


def produce(arguments: list[str]) -> str:
    """What ``fsm-engine <arguments>`` writes to stdout; raises if it fails."""
    out, err = io.StringIO(), io.StringIO()
    status = main(arguments, stdout=out, stderr=err)
    if status != 0:
        raise RuntimeError(f"fsm-engine {' '.join(arguments)} exited {status}: {err.getvalue()}")
    return out.getvalue()


if __name__ == "__main__":
    for name, arguments in GOLDEN.items():
        (HERE / name).write_text(produce(arguments), encoding="utf-8")
        print(f"wrote tests/golden/{name}")
