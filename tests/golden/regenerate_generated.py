"""Rewrite the golden generated code after a deliberate change of a generator.

Run ``python tests/golden/regenerate_generated.py``, then review ``git diff tests/golden``: the
files change only when a generator, the generator version or the machine changed. The test
(tests/test_generate_c.py) runs ``fsm-engine generate ... --check`` against them.
"""

from __future__ import annotations

import io
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT))

from fsm_engine.cli import main  # noqa: E402

MACHINE = "machines/obstacle_avoider.yaml"
OUTPUT = "tests/golden/generated"
LANGUAGES = ("c", "python")


def arguments(lang: str, *extra: str) -> list[str]:
    """The ``fsm-engine`` arguments that write (or, with ``--check``, check) one language."""
    return ["generate", str(ROOT / MACHINE), "--lang", lang, "-o", str(ROOT / OUTPUT), *extra]


if __name__ == "__main__":
    for lang in LANGUAGES:
        out = io.StringIO()
        if main(arguments(lang), stdout=out) != 0:
            raise SystemExit(f"fsm-engine generate --lang {lang} failed")
        print(out.getvalue(), end="")
