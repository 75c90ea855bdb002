"""fsm_engine.generate.provenance: the header every generated file starts with, and reading it
back from the first lines in any comment syntax (``generate --check`` relies on it)."""

from __future__ import annotations

import pytest

from fsm_engine.generate.provenance import Provenance, read_provenance
from tests.paths import ROOT

GOLDEN = ROOT / "tests" / "golden" / "generated"

HEADER = Provenance("obstacle_avoider.yaml", "0f" * 32, "fsm-engine 0.1.0 generate --lang c")


def test_the_header_lines_state_the_three_facts_and_the_warning() -> None:
    assert HEADER.lines() == (
        "machine file: obstacle_avoider.yaml",
        f"machine sha256: {'0f' * 32}",
        "generator: fsm-engine 0.1.0 generate --lang c",
        "Do not edit: change the machine file and generate again.",
    )


@pytest.mark.parametrize("start", ["# ", "// ", " * ", ""])
def test_the_header_reads_back_in_any_comment_syntax(start: str) -> None:
    text = "\n".join(f"{start}{line}" for line in HEADER.lines()) + "\n\nint x;\n"
    assert read_provenance(text) == HEADER


def test_the_golden_generated_files_carry_a_header_that_reads_back() -> None:
    for path in sorted(GOLDEN.glob("obstacle_avoider.*")):
        found = read_provenance(path.read_text(encoding="utf-8"))
        assert found is not None, path
        assert found.machine_file == "obstacle_avoider.yaml"
        assert len(found.sha256) == 64
        assert found.generator.startswith("fsm-engine ")


def test_a_file_without_all_three_facts_has_no_provenance() -> None:
    assert read_provenance("int main(void) { return 0; }\n") is None
    partial = "\n".join(f"# {line}" for line in HEADER.lines()[:2])
    assert read_provenance(partial) is None


def test_only_the_first_lines_are_read() -> None:
    header = "\n".join(f"# {line}" for line in HEADER.lines())
    assert read_provenance("\n" * 10 + header) is None  # the generator line is line 13
    assert read_provenance("\n" * 2 + header) == HEADER
