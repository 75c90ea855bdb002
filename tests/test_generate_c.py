"""The C generator: golden files, strict compilers, 10,000 states, no heap, clear refusals."""

from __future__ import annotations

import dataclasses
import re
import shutil
import subprocess
from pathlib import Path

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
from tests.paths import ROOT, SHIPPED_MACHINES

GOLDEN = ROOT / "tests" / "golden" / "generated"


@pytest.mark.parametrize("lang", LANGUAGES)
def test_the_golden_generated_files_are_what_generate_writes(lang: str) -> None:
    """Regenerate with tests/golden/regenerate_generated.py after a deliberate change."""
    assert main(arguments(lang, "--check")) == 0


def _compilers() -> list[str]:
    # gcc always (its absence fails the test: CI installs it); clang too where installed.
    return ["gcc"] + (["clang"] if shutil.which("clang") else [])


def _compile(cc: str, source: Path, *flags: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([compiler(cc), *CFLAGS, *flags, "-c", str(source), "-o",
                           str(source.with_suffix(".o"))], capture_output=True, text=True,
                          check=False)


@pytest.mark.parametrize("cc", _compilers())
@pytest.mark.parametrize("optimise", ["-O0", "-O2"])
def test_the_robot_compiles_warning_free_with_strict_flags(cc: str, optimise: str,
                                                           tmp_path: Path) -> None:
    shutil.copy(GOLDEN / "obstacle_avoider.c", tmp_path)
    shutil.copy(GOLDEN / "obstacle_avoider.h", tmp_path)
    result = _compile(cc, tmp_path / "obstacle_avoider.c", optimise)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""


@pytest.mark.parametrize("cc", _compilers())
@pytest.mark.parametrize("machine_file", SHIPPED_MACHINES, ids=lambda p: p.stem)
def test_every_shipped_machine_compiles_warning_free(cc: str, machine_file: Path,
                                                     tmp_path: Path) -> None:
    """Number inputs (sonar_avoider) and latched inputs read as edges (traffic_light) too."""
    machine = load_machine(str(machine_file))
    write_c(machine, machine_file.stem, tmp_path)
    result = _compile(cc, tmp_path / f"{machine_file.stem}.c", "-O2")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""


@pytest.mark.parametrize("cc", _compilers())
def test_a_10000_state_machine_compiles_warning_free(cc: str, tmp_path: Path) -> None:
    """With gcc the differential test below compiles it too; here with every compiler."""
    write_c(robot_ring(1667), "ring", tmp_path)
    result = _compile(cc, tmp_path / "ring.c")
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


@pytest.mark.parametrize("machine_file", SHIPPED_MACHINES, ids=lambda p: p.stem)
def test_the_generated_c_uses_no_heap_no_recursion_and_floats_only_for_number_inputs(
        machine_file: Path) -> None:
    """The robot's C has no float; sonar_avoider's has doubles for its Distance only."""
    machine = load_machine(str(machine_file))
    header, source = generate_c(machine, name="m")
    code = re.sub(r"/\*.*?\*/|\"(\\.|[^\"\\])*\"", "", header.text + source.text,
                  flags=re.DOTALL)
    assert not re.search(r"\b(malloc|calloc|realloc|free|float)\b", code)
    numbers = {item.name for item in machine.inputs if item.range is not None}
    doubles = [line for line in code.splitlines() if re.search(r"\bdouble\b", line)]
    assert bool(doubles) == bool(numbers)
    assert all(any(f"m_decode_{name}(" in line or f"double {name};" in line
                   for name in numbers) for line in doubles), doubles
    functions = re.findall(r"^\w[\w\s\*]*\b(\w+)\(([^)]*)\)\n\{(.*?)^\}", code,
                           flags=re.MULTILINE | re.DOTALL)
    assert {name for name, _, _ in functions} >= {"m_step", "m_init"}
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


def test_docs_show_the_robots_outputs_of_states_row_by_row_beside_the_spec() -> None:
    """docs/generate.md's table of the spec's outputs: each generated row as in the file."""
    source = (GOLDEN / "obstacle_avoider.c").read_text("utf-8")
    table = re.search(r"outputs_of_states\[[^]]*\] = \{\n(.*?)\n\};", source, flags=re.DOTALL)
    assert table is not None
    rows = [line.strip() for line in table[1].splitlines()]
    page = (ROOT / "docs" / "generate.md").read_text("utf-8")
    machine = load_machine(str(ROOT / "machines" / "obstacle_avoider.yaml"))
    for state, row in zip(machine.states, rows, strict=True):
        left, right = state.outputs["Left_motor"], state.outputs["Right_motor"]
        assert f"| {state.name} | {left} | {right} | `{row}` |" in page


def test_docs_main_loop_compiles_against_the_generated_header(tmp_path: Path) -> None:
    """The 100 ms main loop of docs/generate.md compiles with the strict flags, given
    declarations of the board functions it calls."""
    page = (ROOT / "docs" / "generate.md").read_text("utf-8")
    section = page[page.index("### Calling it from a microcontroller main loop"):]
    loop = re.search(r"```c\n(.*?)```", section, flags=re.DOTALL)
    assert loop is not None
    assert "obstacle_avoider_step(&robot" in loop[1]
    board = ("#include <stdint.h>\nvoid board_init(void);\nint32_t read_ir_pin(void);\n"
             "uint32_t hardware_random(void);\n")
    code = loop[1].replace('#include "obstacle_avoider.h"\n',
                           '#include "obstacle_avoider.h"\n'
                           "void drive_motors(const obstacle_avoider_outputs *outputs);\n")
    (tmp_path / "main.c").write_text(board + code, "utf-8")
    result = subprocess.run([compiler(), *CFLAGS, "-I", str(GOLDEN), "-c",
                             str(tmp_path / "main.c"), "-o", str(tmp_path / "main.o")],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""


NUMBER_MACHINE = """format: 1
name: ranger
tick: 100ms
initial: Far
inputs:
  Distance: {type: number, unit: cm, range: [-2.5, 400], default: 400}
states:
  Far: {}
  Near: {}
transitions:
  - {from: Far, to: Near, guard: Distance < 20 and not (Distance <= 12.5) and Distance != 15}
"""


def test_s17_a_number_input_is_a_double_compared_exactly_and_range_checked(
        tmp_path: Path) -> None:
    """A reading may be fractional (S17) whatever the constants: a double, never an integer
    that would truncate 19.7; decode refuses what the interpreter refuses (NaN, ±inf, out of
    the range) and keeps the reading as it is."""
    header, source = generate_c(load_machine_text(NUMBER_MACHINE, "ranger.yaml"))
    assert "    double Distance;  /* a number from -2.5 to 400 cm */" in header.text
    assert "in->Distance < 20.0" in source.text
    assert "raw >= -2.5 && raw <= 400.0" in source.text
    (tmp_path / header.name).write_text(header.text, "utf-8")
    (tmp_path / source.name).write_text(source.text, "utf-8")
    (tmp_path / "main.c").write_text("""#include <math.h>
#include <stdio.h>
#include "ranger.h"
int main(void)
{
    const double readings[] = {-2.5, 400.0, 19.7, 12.5, 15.0, -2.6, 400.0000001, NAN, INFINITY};
    unsigned k;
    for (k = 0; k < sizeof readings / sizeof readings[0]; k++) {
        ranger_machine m;
        ranger_inputs in;
        bool ok = ranger_decode_Distance(readings[k], &in.Distance);
        ranger_init(&m);
        if (ok) ranger_step(&m, &in, NULL, NULL);
        printf("%d %d\\n", ok, ok ? (int)m.state : -1);
    }
    return 0;
}
""", "utf-8")
    binary = tmp_path / "ranger"
    result = subprocess.run([compiler(), *CFLAGS, "-o", str(binary), str(tmp_path / "main.c"),
                             str(tmp_path / "ranger.c")], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 0, result.stderr
    lines = subprocess.run([str(binary)], capture_output=True, text=True, check=True).stdout
    # Far is 0, Near is 1: 19.7 < 20 and > 12.5 fires; 12.5 and 15 do not; the last four
    # readings are refused.
    assert lines.split("\n")[:-1] == ["1 0", "1 0", "1 1", "1 0", "1 0", "0 -1", "0 -1",
                                       "0 -1", "0 -1"]


def test_a_number_range_beyond_2_to_the_53_is_refused_with_e531() -> None:
    """Beyond ±2^53 a double skips integers the interpreter tells apart: refused, not
    rounded."""
    wide = NUMBER_MACHINE.replace("[-2.5, 400]", "[0, 9007199254740993]")
    with pytest.raises(MachineError) as caught:
        generate_c(load_machine_text(wide, "ranger.yaml"))
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E531"
    assert "Distance" in diagnostic.message
    assert diagnostic.location.line == 6
    assert generate_python(load_machine_text(wide, "ranger.yaml"))  # Python ints are exact
