"""The C generator: golden files, strict compilers, 10,000 states, no heap, clear refusals."""

from __future__ import annotations

import dataclasses
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from fsm_engine import MachineError, load_machine, load_machine_text
from fsm_engine.cli import main
from fsm_engine.expr.ast import Span
from fsm_engine.generate import generate_c, generate_python
from tests.generate_tools import (
    CFLAGS,
    build_c_harness,
    c_trace,
    compiler,
    machine_trace,
    robot_ring,
    write_c,
)
from tests.golden.regenerate_generated import LANGUAGES, arguments
from tests.paths import ROOT

GOLDEN = ROOT / "tests" / "golden" / "generated"


@pytest.mark.parametrize("lang", LANGUAGES)
def test_the_golden_generated_files_are_what_generate_writes(lang: str) -> None:
    """Regenerate with tests/golden/regenerate_generated.py after a deliberate change."""
    assert main(arguments(lang, "--check")) == 0


def _compilers() -> list[str]:
    # gcc always (CI installs it); clang too where it is installed.
    return ["gcc"] + (["clang"] if shutil.which("clang") else [])


@pytest.mark.parametrize("cc", _compilers())
@pytest.mark.parametrize("optimise", ["-O0", "-O2"])
def test_the_robot_compiles_warning_free_with_strict_flags(cc: str, optimise: str,
                                                           tmp_path: Path) -> None:
    result = subprocess.run([compiler(cc), *CFLAGS, optimise, "-c", str(GOLDEN /
                             "obstacle_avoider.c"), "-o", str(tmp_path / "robot.o")],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""


def test_the_header_compiles_as_cpp_too(tmp_path: Path) -> None:
    """An Arduino sketch is C++: the header has extern "C" and no C++ keyword as a name."""
    unit = tmp_path / "use.cpp"
    unit.write_text('#include "obstacle_avoider.h"\nint main() { obstacle_avoider_machine m; '
                    "obstacle_avoider_init(&m); return m.state; }\n", "utf-8")
    result = subprocess.run([compiler("g++"), "-std=c++11", "-Wall", "-Wextra", "-Werror",
                             "-pedantic", "-I", str(GOLDEN), "-c", str(unit), "-o",
                             str(tmp_path / "use.o")], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr


def test_the_generated_c_uses_no_heap_no_float_and_no_recursion() -> None:
    text = (GOLDEN / "obstacle_avoider.c").read_text("utf-8")
    code = re.sub(r"/\*.*?\*/|\"(\\.|[^\"\\])*\"", "", text, flags=re.DOTALL)
    assert not re.search(r"\b(malloc|calloc|realloc|free|float|double)\b", code)
    functions = re.findall(r"^\w[\w\s\*]*\b(\w+)\(([^)]*)\)\n\{(.*?)^\}", code,
                           flags=re.MULTILINE | re.DOTALL)
    assert {name for name, _, _ in functions} >= {"obstacle_avoider_step",
                                                  "obstacle_avoider_init"}
    for name, _, body in functions:
        assert not re.search(rf"\b{name}\(", body), f"{name} calls itself"


def test_a_10000_state_machine_compiles_warning_free_and_runs_like_the_interpreter(
        tmp_path: Path) -> None:
    """10,002 states (1,667 robots in a ring): strict flags, and the same trace."""
    machine = robot_ring(1667)
    binary = build_c_harness([("ring", machine)], tmp_path)
    scenario = ROOT / "machines" / "scenarios" / "obstacle_avoider.csv"
    expected = machine_trace(machine, scenario, 300, "sequence:1,0,0")
    assert '"state":"Move_forward_2"' in expected[0]
    assert c_trace(binary, "ring", scenario, 300, "sequence:1,0,0") == expected


def test_after_beyond_49_days_counts_time_in_64_bits(tmp_path: Path) -> None:
    machine = load_machine(str(ROOT / "machines" / "obstacle_avoider.yaml"))
    slow = dataclasses.replace(machine.transitions[0], guard=dataclasses.replace(
        machine.transitions[0].guard, ms=5_000_000_000))
    machine = dataclasses.replace(machine, transitions=(slow, *machine.transitions[1:]))
    header, source = generate_c(machine)
    assert "uint64_t time_in_state_ms" in header.text
    assert "UINT64_C(5000000000)" in source.text
    write_c(machine, "slow", tmp_path)
    result = subprocess.run([compiler(), *CFLAGS, "-c", str(tmp_path / "slow.c"), "-o",
                             str(tmp_path / "slow.o")], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 0, result.stderr


def test_a_construct_the_generator_cannot_translate_is_refused_with_e530() -> None:
    """A guard node no generator knows (a future construct) is an error naming it."""

    @dataclasses.dataclass(frozen=True)
    class Sometime:
        span: Span

    machine = load_machine(str(ROOT / "machines" / "obstacle_avoider.yaml"))
    odd = dataclasses.replace(machine.transitions[2], guard=Sometime(Span(0, 3)))  # type: ignore[arg-type]
    machine = dataclasses.replace(machine, transitions=(*machine.transitions[:2], odd,
                                                        *machine.transitions[3:]))
    with pytest.raises(MachineError) as caught:
        generate_c(machine)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E530"
    assert "Sometime" in diagnostic.message
    assert diagnostic.location.line == odd.guard_location.line  # type: ignore[union-attr]


def test_a_raw_value_wider_than_32_bits_is_refused_not_truncated() -> None:
    machine = load_machine(str(ROOT / "machines" / "obstacle_avoider.yaml"))
    (sensor,) = machine.inputs
    wide = dataclasses.replace(sensor, encoding=((2**40, True), (1, False)))
    with pytest.raises(MachineError) as caught:
        generate_c(dataclasses.replace(machine, inputs=(wide,)))
    assert [d.code for d in caught.value.diagnostics] == ["E530"]
    assert "32 bits" in caught.value.diagnostics[0].message


def test_docs_show_the_generated_step_of_the_golden_file() -> None:
    """docs/generate.md shows the robot's step exactly as generated."""
    source = (GOLDEN / "obstacle_avoider.c").read_text("utf-8")
    step = re.search(r"^obstacle_avoider_status obstacle_avoider_step.*?^\}\n", source,
                     flags=re.MULTILINE | re.DOTALL)
    assert step is not None
    assert "```c\n" + step[0] + "```" in (ROOT / "docs" / "generate.md").read_text("utf-8")


NUMBER_MACHINE = """format: 1
name: ranger
tick: 100ms
initial: Far
inputs:
  Distance: {type: number, range: [0, 400], default: 400}
states:
  Far: {}
  Near: {}
transitions:
  - {from: Far, to: Near, guard: Distance < 20}
"""


@pytest.mark.parametrize("generate", [generate_c, generate_python])
def test_number_inputs_are_refused_by_name_not_half_translated(generate: Any) -> None:
    """Number inputs (S17) landed after the generators: E530 names them and their guards."""
    with pytest.raises(MachineError) as caught:
        generate(load_machine_text(NUMBER_MACHINE, "ranger.yaml"))
    messages = [(d.code, d.location.line, d.message) for d in caught.value.diagnostics]
    assert [code for code, _, _ in messages] == ["E530", "E530"]
    assert "the number input Distance" in messages[0][2]
    assert "Order" in messages[1][2]
    assert messages[1][1] == 11
