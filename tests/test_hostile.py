"""Hostile input (issue 11): every class of value a user controls ends in exit 2 and a located
``file:line:col CODE`` message, never a traceback, for every file kind and command.

The classes are parametrized across file kinds (machine, CSV script, trace, wiring, arena,
robot) and commands. Work that used to grow faster than its input runs in a subprocess with a
timeout: the bound is the subprocess's, not a timed assertion. The per-kind Hypothesis fuzz is
in ``tests/test_hostile_fuzz.py``.
"""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from fsm_engine.cli import main
from fsm_engine.loader import load_machine
from fsm_engine.providers.inputs import MAX_SECONDS, ScriptedInputs, seconds_to_ms
from fsm_engine.wiring import pin_problem
from tests.paths import ROOT

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"
WIRING = ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"
ROBOT = ROOT / "fsm_engine" / "sim" / "robots" / "obstacle_avoider.yaml"
ARENA = ROOT / "fsm_engine" / "sim" / "arenas" / "clutter.yaml"
SUBPROCESS_BOUND_S = 120  # far above the linear cost (a few s), far below the quadratic one

LOCATED = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+):(?P<col>\d+): (?P<code>[EW]\d{3}) ", re.M)


def cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(argv), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def refused(argv: list[str], code: str, file: Path | str | None = None) -> str:
    """Run the CLI; assert exit 2 with ``code`` at a line and column of ``file``."""
    status, _, err = cli(*argv)
    assert status == 2, err
    assert "Traceback" not in err
    found = [m for m in LOCATED.finditer(err) if m["code"] == code]
    assert found, err
    if file is not None:
        assert any(m["file"] == str(file) for m in found), err
    return err


def edit(tmp_path: Path, source: Path, old: str, new: str, name: str | None = None) -> Path:
    text = source.read_text(encoding="utf-8")
    assert old in text, f"{old!r} not in {source}"
    path = tmp_path / (name or source.name)
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def run_bounded(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "fsm_engine", *argv], capture_output=True,
                          text=True, timeout=SUBPROCESS_BOUND_S, check=False)


# -- How each file kind is fed to the command that reads it ---------------------------------

def _machine_argv(path: Path) -> list[str]:
    return ["validate", str(path)]


def _wiring_argv(path: Path) -> list[str]:
    return ["run", "--realtime", "--ticks", "1", "--wiring", str(path), str(MACHINE)]


def _arena_argv(path: Path) -> list[str]:
    return ["simulate", "--seconds", "1", "--arena", str(path), "-o",
            str(path.with_suffix(".svg")), str(MACHINE)]


def _robot_argv(path: Path) -> list[str]:
    return ["simulate", "--seconds", "1", "--robot", str(path), "-o",
            str(path.with_suffix(".svg")), str(MACHINE)]


YAML_KINDS: dict[str, tuple[Path, Callable[[Path], list[str]]]] = {
    "machine": (MACHINE, _machine_argv),
    "wiring": (WIRING, _wiring_argv),
    "arena": (ARENA, _arena_argv),
    "robot": (ROBOT, _robot_argv),
}

# -- Class 4: NaN, infinities and floats posing as integers ----------------------------------

NON_FINITE = [
    ("machine", "tick: 100ms", "tick: .nan"),
    ("machine", "default: 1", "default: .inf"),
    ("machine", "disabled: 0", "disabled: -.inf"),
    ("wiring", "pwm: false                                   #", "speeds: {Forward: .nan}\n    #"),
    ("arena", "start: {x: 0.5, y: 0.5, heading: 20}", "start: {x: .nan, y: 0.5}"),
    ("arena", "heading: 20", "heading: .inf"),
    ("arena", "size: {width: 4.0", "size: {width: .NaN"),
    ("arena", "radius: 0.15", "radius: 1e999"),
    ("robot", "radius: 0.1 ", "radius: .nan "),
    ("robot", "wheel_base: 0.16", "wheel_base: .nan"),
    ("robot", "cone: 50", "cone: .nan"),
    ("robot", "range: 0.25", "range: .inf"),
    ("robot", "Forward: 0.2,", "Forward: .nan,"),
]


@pytest.mark.parametrize(("kind", "old", "new"), NON_FINITE,
                         ids=[f"{k}-{n.split(':')[0].split('{')[-1]}" for k, _, n in NON_FINITE])
def test_a_non_finite_number_is_refused_at_its_position(tmp_path: Path, kind: str, old: str,
                                                         new: str) -> None:
    source, argv = YAML_KINDS[kind]
    path = edit(tmp_path, source, old, new)
    refused(argv(path), "E011", path)


FLOAT_INTEGERS = [
    ("machine", "format: 1", "format: 1.0", "E103"),
    ("machine", "{raw: 0, value: true}", "{raw: 0.0, value: true}", "E103"),
    ("wiring", "format: 1", "format: 1.0", "E103"),
    ("wiring", "{pin: 17,", "{pin: 17.0,", "E103"),
    ("arena", "format: 1", "format: 1.0", "E103"),
    ("robot", "format: 1", "format: 1.0", "E103"),
    ("robot", "rays: 5", "rays: 5.0", "E103"),
    ("robot", "obstacle: 0 ", "obstacle: 0.0 ", "E103"),
]


@pytest.mark.parametrize(("kind", "old", "new", "code"), FLOAT_INTEGERS,
                         ids=[f"{k}-{n}" for k, _, n, _ in FLOAT_INTEGERS])
def test_a_float_is_not_taken_for_an_integer(tmp_path: Path, kind: str, old: str, new: str,
                                             code: str) -> None:
    source, argv = YAML_KINDS[kind]
    path = edit(tmp_path, source, old, new)
    refused(argv(path), code, path)


@pytest.mark.parametrize("pin", ["banana", "BOARD1", "99999", "' 13 '", "gpio17", "WPI99",
                                 "'" + "9" * 5000 + "'", "9" * 5000, "28", "BOARD2"])
def test_a_pin_gpiozero_would_refuse_is_refused_at_its_line_and_column(tmp_path: Path,
                                                                        pin: str) -> None:
    path = edit(tmp_path, WIRING, "{pin: 17,", f"{{pin: {pin},")
    err = refused(_wiring_argv(path), "E614", path)
    assert f"{path}:10:28: E614" in err


def test_every_pin_the_wiring_accepts_opens_on_gpiozero_and_the_others_do_not() -> None:
    from gpiozero.pins.mock import MockFactory

    factory = MockFactory()
    specs: list[object] = list(range(-1, 42))
    specs += [f"{prefix}{n}" for prefix in ("GPIO", "BCM", "BOARD", "J8:", "gpio", "board", "")
              for n in range(42)]
    specs += ["banana", " 13 ", "BOARD011", "GPIO017", "17 ", ""]
    disagree = []
    for spec in specs:
        ours = pin_problem(spec) is None
        try:
            factory.pin(spec)
            theirs = True
        except Exception:
            theirs = False
        if ours and not theirs:
            disagree.append(spec)
    assert disagree == []
    assert pin_problem(17) is None
    assert pin_problem("BOARD11") is None


def test_pwm_false_with_a_speed_below_one_is_refused_at_the_speed(tmp_path: Path) -> None:
    path = edit(tmp_path, WIRING, "pwm: false                                   #",
                "pwm: false\n    speeds: {Forward: 0.5}\n    #")
    err = refused(_wiring_argv(path), "E602", path)
    assert "speed 0.5 needs PWM" in err


@pytest.mark.parametrize(("old", "new"), [
    ("  Start:        {", "  Caf\u00e9: {outputs: {Left_motor: Stop, Right_motor: Stop}}\n"
                         "  Cafe\u0301: {outputs: {Left_motor: Stop, Right_motor: Stop}}\n"
                         "  Start:        {"),
    ("values: [Stop, Forward, Reverse]", "values: [Stop, Forward, Reverse, \ufb01ne, fine]"),
    ("  Right_motor:\n", "  Left_mo\u0301tor:\n    values: [A]\n"
                         "  Left_m\u00f3tor:\n    values: [A]\n  Right_motor:\n"),
], ids=["states", "output-values", "outputs"])
def test_names_equal_after_unicode_normalisation_are_refused_naming_both(
        tmp_path: Path, old: str, new: str) -> None:
    path = edit(tmp_path, MACHINE, old, new)
    err = refused(_machine_argv(path), "E212", path)
    assert "same name after Unicode normalisation" in err


def test_distinct_non_ascii_names_are_accepted(tmp_path: Path) -> None:
    path = edit(tmp_path, MACHINE, "  Start:        {",
                "  Caf\u00e9: {outputs: {Left_motor: Stop, Right_motor: Stop}}\n"
                "  Cafe: {outputs: {Left_motor: Stop, Right_motor: Stop}}\n  Start:        {")
    status, _, err = cli("validate", str(path))
    assert (status, err) == (0, "")


# -- Class 3: lone surrogates, in every YAML kind and command ---------------------------------

@pytest.mark.parametrize("command", [
    ["validate"], ["check"], ["table"], ["run", "--ticks", "2"], ["diagram", "--format", "mermaid"],
])
def test_a_lone_surrogate_in_a_name_is_refused_by_every_command(tmp_path: Path,
                                                                command: list[str]) -> None:
    path = edit(tmp_path, MACHINE, "name: obstacle_avoider", 'name: "bad\\ud800name"')
    argv = [*command, str(path)]
    if command[0] == "run":
        argv += ["--trace", str(tmp_path / "t.jsonl")]
    refused(argv, "E012", path)


def test_a_lone_surrogate_is_refused_by_docs(tmp_path: Path) -> None:
    path = edit(tmp_path, MACHINE, "  Start:  ", '  "St\\udfffart":  ')
    refused(["docs", str(path), "-o", str(tmp_path / "site")], "E012", path)


@pytest.mark.parametrize("kind", ["wiring", "arena", "robot"])
def test_a_lone_surrogate_is_refused_in_every_yaml_kind(tmp_path: Path, kind: str) -> None:
    source, argv = YAML_KINDS[kind]
    path = edit(tmp_path, source, "format: 1", 'format: 1\ndescription: "x\\ud83dy"')
    refused(argv(path), "E012", path)


def test_a_surrogate_pair_written_as_one_escape_is_accepted(tmp_path: Path) -> None:
    path = edit(tmp_path, MACHINE, "description: >-", 'description: "robot \\U0001F916"\n'
                "x_old_description: >-")
    _status, _, err = cli("validate", str(path))
    assert "E012" not in err
    assert "E102" in err


# -- Class 3: one seconds parser for scripts and options --------------------------------------

HUGE = ["1e999999", "1e-999999", "9" * 5000, "nan", "-inf", "Infinity", "-1", "1e12",
        "\u0661", "1_0", "0x10", ""]


@pytest.mark.parametrize("value", HUGE)
@pytest.mark.parametrize("option", [
    ["run", "--until"], ["simulate", "--seconds"], ["run", "--realtime", "--input-deadline"],
    ["run", "--realtime", "--overrun-limit"],
])
def test_every_seconds_option_refuses_what_it_cannot_count(option: list[str],
                                                           value: str) -> None:
    status, _, err = cli(*option[:-1], f"{option[-1]}={value}", str(MACHINE))
    assert status == 2, err
    assert "Traceback" not in err
    assert f"{option[-1]}: E502 {option[-1]} " in err


@pytest.mark.parametrize("value", HUGE)
def test_a_csv_time_the_parser_cannot_count_is_e516_at_its_line(tmp_path: Path,
                                                                value: str) -> None:
    script = tmp_path / "s.csv"
    script.write_text(f"t,Obstacle_detector\n0,1\n{value or '?'},0\n", encoding="utf-8")
    err = refused(["run", str(MACHINE), "--inputs", str(script)], "E516", script)
    assert f"{script}:3:1: E516" in err


def test_the_seconds_parser_is_exact_and_bounded() -> None:
    assert [seconds_to_ms(t) for t in ("0", "2.5", ".5", "1e3", " 3 ", "0e999999")] == \
        [0, 2500, 500, 1_000_000, 3000, 0]
    assert seconds_to_ms(str(MAX_SECONDS)) == MAX_SECONDS * 1000
    assert seconds_to_ms(str(MAX_SECONDS + 1)) is None
    assert seconds_to_ms("0.0001") is None  # not whole milliseconds
    assert seconds_to_ms("3600.001", 3600) is None


def test_simulate_seconds_has_an_upper_bound_and_the_bound_itself_is_accepted() -> None:
    from fsm_engine.sim import MAX_SIMULATED_SECONDS

    status, _, err = cli("simulate", "--seconds", "1e9", str(MACHINE))
    assert status == 2
    assert f"from 0 to {MAX_SIMULATED_SECONDS}" in err
    assert seconds_to_ms(str(MAX_SIMULATED_SECONDS), MAX_SIMULATED_SECONDS) is not None


def test_an_input_deadline_too_long_is_an_option_error_before_tick_0(tmp_path: Path) -> None:
    trace = tmp_path / "t.jsonl"
    status, out, err = cli("run", "--realtime", "--ticks", "1", "--input-deadline", "1e12",
                           "--trace", str(trace), str(MACHINE))
    assert status == 2
    assert "E502" in err
    assert out == ""
    assert not trace.exists()


# -- Class 3: the simulator's files and names -------------------------------------------------

def test_a_robot_too_small_for_its_speed_is_refused_before_the_run(tmp_path: Path) -> None:
    path = edit(tmp_path, ROBOT, "radius: 0.1 ", "radius: 1e-9")
    err = refused(_robot_argv(path), "E613", path)
    assert "sub-steps per tick" in err


@pytest.mark.parametrize("name", ["a" * 300, "a" * 300 + ".yaml", "d/" + "a" * 300])
def test_an_arena_name_too_long_for_the_file_system_is_a_clear_error(name: str) -> None:
    status, _, err = cli("simulate", "--seconds", "1", "--arena", name, str(MACHINE))
    assert status == 2
    assert "Traceback" not in err
    assert re.search(r"E001 |E612 ", err), err  # a path that cannot be opened, or a name
    if "/" not in name and not name.endswith(".yaml"):  # a name, not a path: cut short
        assert len(err.splitlines()[0]) < 200


# -- Class 3 and 8: traces --------------------------------------------------------------------

@pytest.fixture
def trace_lines(tmp_path: Path) -> list[str]:
    trace = tmp_path / "good.jsonl"
    status, _, err = cli("run", str(MACHINE), "--ticks", "4", "--rng", "seed:1",
                         "--trace", str(trace))
    assert status == 0, err
    return trace.read_text(encoding="utf-8").splitlines()


def _tick(lines: list[str], tick: int) -> dict[str, object]:
    record: dict[str, object] = json.loads(lines[tick + 1])
    return record


BAD_TICK_LINES: dict[str, Callable[[str], str]] = {
    "nested-100000": lambda line: "[" * 100_000 + "]" * 100_000,
    "5000-digit-tick": lambda line: line.replace('"tick":2', '"tick":' + "9" * 5000),
    "list-input": lambda line: line.replace('"Obstacle_detector":1', '"Obstacle_detector":[1]'),
    "dict-input": lambda line: line.replace('"Obstacle_detector":1', '"Obstacle_detector":{}'),
    # A float input is a raw value (of a number input, S17); replay refuses it for this bool.
    "bool-input": lambda line: line.replace('"Obstacle_detector":1', '"Obstacle_detector":true'),
    "nan-input": lambda line: line.replace('"Obstacle_detector":1', '"Obstacle_detector":NaN'),
    "list-output": lambda line: line.replace('"Left_motor":"Stop"', '"Left_motor":["Stop"]'),
    "surrogate": lambda line: line.replace('"Start"', '"St\\ud800art"'),
    "too-long": lambda line: line.replace('"faults":[]', '"faults":["' + "x" * 1_000_001 + '"]'),
}


@pytest.mark.parametrize("damage", list(BAD_TICK_LINES))
def test_a_damaged_trace_line_is_e703_at_its_line(tmp_path: Path, trace_lines: list[str],
                                                  damage: str) -> None:
    lines = list(trace_lines)
    lines[3] = BAD_TICK_LINES[damage](lines[3])
    assert lines[3] != trace_lines[3]
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    status, _, err = cli("replay", str(path), str(MACHINE))
    assert status == 2, err
    assert "Traceback" not in err
    assert f"{path}:4" in err
    assert "E703" in err


@pytest.mark.parametrize(("at", "line_of"), [(3, 2), (4, 1)], ids=["repeated", "backwards"])
def test_a_duplicated_or_reordered_tick_line_is_refused(tmp_path: Path, trace_lines: list[str],
                                                        at: int, line_of: int) -> None:
    lines = list(trace_lines)
    lines.insert(at, lines[line_of])
    path = tmp_path / "dup.jsonl"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    status, _, err = cli("replay", str(path), str(MACHINE))
    assert status == 2, err
    assert f"{path}:{at + 1}" in err
    assert "E703 tick" in err


def test_a_bad_recorded_draw_is_a_draws_divergence(tmp_path: Path) -> None:
    from fsm_engine.replay import replay
    from fsm_engine.trace import read_trace

    trace = tmp_path / "t.jsonl"
    status, _, err = cli("run", str(MACHINE), "--until", "5", "--rng", "seed:1",
                         "--inputs", str(ROOT / "machines" / "scenarios" / "obstacle_avoider.csv"),
                         "--trace", str(trace))
    assert status == 0, err
    text = trace.read_text(encoding="utf-8")
    drawn = re.search(r'"draws":\{"Rnd_num_generator":[01]\}', text)
    assert drawn is not None, "the scenario draws the turn direction within 5 s"
    broken = tmp_path / "broken.jsonl"
    broken.write_text(text.replace(drawn.group(), '"draws":{"Rnd_num_generator":7}', 1),
                      encoding="utf-8")
    result = replay(read_trace(broken), load_machine(MACHINE))
    assert result.divergence is not None
    assert result.divergence.what == "draws"


# -- Class 2: work that grew faster than its input --------------------------------------------

def test_validate_of_a_random_source_with_100000_values_is_linear(tmp_path: Path) -> None:
    values = ", ".join(str(i) for i in range(100_000))
    path = edit(tmp_path, MACHINE, "values: [0, 1]", f"values: [{values}]")
    done = run_bounded("validate", str(path))
    assert done.returncode == 0, done.stderr


def test_validate_of_an_encoding_with_30000_entries_is_linear(tmp_path: Path) -> None:
    rows = "".join(f"      - {{raw: {i}, value: {'true' if i % 2 else 'false'}}}\n"
                   for i in range(2, 30_000))
    path = edit(tmp_path, MACHINE, "      - {raw: 1, value: false}  # no_obstacle_detected=1\n",
                "      - {raw: 1, value: false}\n" + rows)
    done = run_bounded("validate", str(path))
    assert done.returncode == 0, done.stderr


def test_a_duplicate_in_a_long_list_is_still_found(tmp_path: Path) -> None:
    values = ", ".join(str(i) for i in range(2000)) + ", 1999"
    path = edit(tmp_path, MACHINE, "values: [0, 1]", f"values: [{values}]")
    err = refused(["validate", str(path)], "E207", path)
    assert "lists 1999 twice" in err


def test_a_csv_header_of_100000_columns_is_linear(tmp_path: Path) -> None:
    script = tmp_path / "wide.csv"
    columns = ",".join(["Obstacle_detector"] * 2 + [f"c{i}" for i in range(100_000)])
    script.write_text(f"t,{columns}\n", encoding="utf-8")
    done = run_bounded("run", str(MACHINE), "--inputs", str(script), "--ticks", "1")
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert f"{script}:1:3: E514 column 'Obstacle_detector' appears twice" in done.stderr


def test_script_rows_with_the_same_values_share_one_mapping() -> None:
    machine = load_machine(MACHINE)
    rows = "".join(f"{i / 10:.1f},{i % 2}\n" for i in range(1000))
    script = ScriptedInputs.from_csv_text("t,Obstacle_detector\n" + rows, machine)
    read = [script.read(t) for t in range(0, 100_000, 100)]
    assert [dict(r) for r in read[:3]] == [{"Obstacle_detector": 0}, {"Obstacle_detector": 1},
                                           {"Obstacle_detector": 0}]
    assert len({id(r) for r in read}) == 2


@pytest.mark.parametrize(("old", "new", "code"), [
    ("  Start:        {", "  " + "S" * 65 + ": {outputs: {Left_motor: Stop, Right_motor: Stop}}\n"
     "  Start:        {", "E209"),
    ("name: obstacle_avoider", "name: " + "n" * 101, "E106"),
], ids=["state", "machine"])
def test_names_have_a_length_limit(tmp_path: Path, old: str, new: str, code: str) -> None:
    path = edit(tmp_path, MACHINE, old, new)
    err = refused(_machine_argv(path), code, path)
    assert "longer than" in err


def test_the_longest_name_allowed_is_accepted(tmp_path: Path) -> None:
    path = edit(tmp_path, MACHINE, "  Start:        {", "  " + "S" * 64 + ": {outputs: "
                "{Left_motor: Stop, Right_motor: Stop}}\n  Start:        {")
    status, _, err = cli("validate", str(path))
    assert (status, err) == (0, "")


def test_simulate_help_states_the_simulators_own_bound() -> None:
    from fsm_engine.cli._options import SIMULATED_SECONDS_HELP
    from fsm_engine.sim import MAX_SIMULATED_SECONDS

    assert f"at most {MAX_SIMULATED_SECONDS}" == SIMULATED_SECONDS_HELP
    status, out, _ = cli("simulate", "--help")
    assert status == 0
    assert SIMULATED_SECONDS_HELP in " ".join(out.split())
