"""Fuzz every user file kind through the real command line (issue 11).

Each example damages a valid file of one kind (machine, CSV script, trace, wiring, arena,
robot) with hostile values, then runs the command that reads it as a separate process. Only
documented outcomes may come out: the command's success or finding status, or exit 2 with every
message a diagnostic ``file:line:col: CODE message`` (``file: CODE`` for a problem with the
file as a whole); never a traceback. The subprocess timeout is the time bound: a hang or a
cost that grows faster than the file fails the test.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.paths import ROOT

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"
SCRIPT = ROOT / "machines" / "scenarios" / "obstacle_avoider.csv"
WIRING = ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"
ROBOT = ROOT / "fsm_engine" / "sim" / "robots" / "obstacle_avoider.yaml"
ARENA = ROOT / "fsm_engine" / "sim" / "arenas" / "clutter.yaml"
TIMEOUT_S = 60  # a damaged file is read, checked and refused in well under a second
# Per kind: each example is a fresh process, so a tenth of the profile's count (dev: 6, ci: 15,
# thorough: 200).
EXAMPLES = max(6, (settings.default.max_examples or 60) // 10)

DIAGNOSTIC = re.compile(r"^.+?(:\d+(:\d+)?)?: [EW]\d{3} \S")
# Lines a successful run may also print on stderr (the real-time report, progress).
HARMLESS = re.compile(r"^(realtime: |fsm-engine: warning: |\s*$)")

# Values a hostile user writes in place of a YAML scalar.
YAML_VALUES = [
    ".nan", ".inf", "-.inf", "1e999", "-1e999", "9" * 5000, '"\\ud800"', '"a\\udfffb"',
    "5.0", "0.0", "1.0", "-1", "0", "true", "null", "~", "[]", "{}", "[" * 30 + "]" * 30,
    "x" * 300, "'Caf\u00e9'", "'Cafe\u0301'", '"\\u0000"', "&a 1", "*a",
    "!!python/object:os.system x", "1e-9", "1e9", "0x10", "0o7", "'\u2028'", "' 13 '",
    "banana", "BOARD1", "17.0",
]
# Values a hostile user writes in place of a JSON value of a trace line.
JSON_VALUES = [
    "NaN", "Infinity", "-Infinity", "1e999", "9" * 5000, '"\\ud800"', "[1]", '{"a":1}', "true",
    "null", "-1", "1.5", "[" * 100_000 + "]" * 100_000, '"' + "x" * 2000 + '"', '""',
]
# Cells a hostile user writes in an input script.
CSV_CELLS = [
    "1e999999", "1e-999999", "nan", "-inf", "9" * 5000, "-1", "0.0001", "\u0661", "1_0", "",
    '"', '"a""b"', "\x00", "\u2028", "x" * 300, "1,2,3", " 1 ", "0", "1", "4.0",
]


def _replace_value(line: str, value: str) -> str:
    key, sep, _ = line.partition(": ")
    return f"{key}{sep}{value}" if sep else value


@st.composite
def damaged_yaml(draw: st.DrawFn, source: Path) -> str:
    """``source`` with a few lines damaged: a value replaced, text inserted, a line repeated,
    or the file cut short."""
    lines = source.read_text(encoding="utf-8").split("\n")
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(lines) - 1))
        how = draw(st.sampled_from(["value", "value", "value", "insert", "repeat", "cut"]))
        if how == "value":
            lines[i] = _replace_value(lines[i], draw(st.sampled_from(YAML_VALUES)))
        elif how == "insert":
            at = draw(st.integers(0, len(lines[i])))
            junk = draw(st.text(max_size=8) | st.sampled_from(YAML_VALUES))
            lines[i] = lines[i][:at] + junk + lines[i][at:]
        elif how == "repeat":
            lines.insert(i, lines[i])
        else:
            lines = lines[: i + 1]
            lines[-1] = lines[-1][: draw(st.integers(0, len(lines[-1])))]
    return "\n".join(lines)


@st.composite
def damaged_csv(draw: st.DrawFn) -> str:
    """The shipped scenario with cells replaced, rows repeated or the header damaged."""
    rows = [row.split(",") for row in SCRIPT.read_text(encoding="utf-8").splitlines()]
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(rows) - 1))
        how = draw(st.sampled_from(["cell", "cell", "repeat", "extra"]))
        if how == "cell":
            j = draw(st.integers(0, len(rows[i]) - 1))
            rows[i][j] = draw(st.sampled_from(CSV_CELLS) | st.text(max_size=6))
        elif how == "repeat":
            rows.insert(i, list(rows[i]))
        else:
            rows[i].append(draw(st.sampled_from(CSV_CELLS)))
    return "".join(",".join(row) + "\n" for row in rows)


_JSON_VALUE = re.compile(r'(?<=:)(-?\d+(\.\d+)?|"[^"]*"|null|true|false)')


@st.composite
def damaged_trace(draw: st.DrawFn, lines: list[str]) -> str:
    """A recorded trace with values replaced, lines repeated, dropped or swapped, or cut."""
    lines = list(lines)
    for _ in range(draw(st.integers(1, 2))):
        i = draw(st.integers(0, len(lines) - 1))
        how = draw(st.sampled_from(["value", "value", "repeat", "drop", "swap", "cut"]))
        if how == "value":
            spots = list(_JSON_VALUE.finditer(lines[i]))
            if spots:
                spot = spots[draw(st.integers(0, len(spots) - 1))]
                value = draw(st.sampled_from(JSON_VALUES))
                lines[i] = lines[i][: spot.start()] + value + lines[i][spot.end() :]
        elif how == "repeat":
            lines.insert(i, lines[i])
        elif how == "drop" and len(lines) > 1:
            del lines[i]
        elif how == "swap" and i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        elif how == "cut":
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
            lines = lines[: i + 1]
    return "".join(line + "\n" for line in lines)


def run_cli(argv: list[str], where: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "GPIOZERO_PIN_FACTORY": "mock", "PYTHONIOENCODING": "utf-8:strict"}
    return subprocess.run([sys.executable, "-m", "fsm_engine", *argv], cwd=where, env=env,
                          capture_output=True, text=True, timeout=TIMEOUT_S, check=False)


def assert_documented_outcome(done: subprocess.CompletedProcess[str], ok: set[int]) -> None:
    assert "Traceback" not in done.stderr, done.stderr
    assert done.returncode in ok | {2}, (done.returncode, done.stderr)
    if done.returncode == 2:
        lines = [line for line in done.stderr.splitlines() if not HARMLESS.match(line)]
        assert lines, "exit 2 says why"
        assert all(DIAGNOSTIC.match(line) for line in lines), done.stderr


FUZZ = settings(max_examples=EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

YAML_KINDS: dict[str, tuple[Path, Callable[[Path], list[str]], set[int]]] = {
    "machine": (MACHINE, lambda p: ["validate", str(p)], {0}),
    "wiring": (WIRING, lambda p: ["run", "--realtime", "--ticks", "1", "--wiring", str(p),
                                  str(MACHINE)], {0}),
    "arena": (ARENA, lambda p: ["simulate", "--seconds", "2", "--arena", str(p), "-o",
                                str(p.with_suffix(".svg")), str(MACHINE)], {0}),
    "robot": (ROBOT, lambda p: ["simulate", "--seconds", "2", "--robot", str(p), "-o",
                                str(p.with_suffix(".svg")), str(MACHINE)], {0}),
}


@pytest.mark.parametrize("kind", list(YAML_KINDS))
def test_a_damaged_yaml_file_gives_only_located_diagnostics(kind: str) -> None:
    source, argv, ok = YAML_KINDS[kind]

    @FUZZ
    @given(damaged_yaml(source))
    def check(text: str) -> None:
        with tempfile.TemporaryDirectory() as where:
            path = Path(where) / f"{kind}.yaml"
            path.write_text(text, encoding="utf-8", errors="surrogatepass")
            assert_documented_outcome(run_cli(argv(path), Path(where)), ok)

    check()


@FUZZ
@given(damaged_csv())
def test_a_damaged_input_script_gives_only_located_diagnostics(text: str) -> None:
    with tempfile.TemporaryDirectory() as where:
        path = Path(where) / "script.csv"
        path.write_text(text, encoding="utf-8")
        done = run_cli(["run", str(MACHINE), "--inputs", str(path), "--until", "20"], Path(where))
        assert_documented_outcome(done, {0})


@pytest.fixture(scope="module")
def recorded_trace(tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    path = tmp_path_factory.mktemp("trace") / "t.jsonl"
    done = run_cli(["run", str(MACHINE), "--inputs", str(SCRIPT), "--rng", "seed:3",
                    "--until", "8", "--trace", str(path)], path.parent)
    assert done.returncode == 0, done.stderr
    return path.read_text(encoding="utf-8").splitlines()


def test_a_damaged_trace_gives_only_located_diagnostics(recorded_trace: list[str]) -> None:
    @FUZZ
    @given(damaged_trace(recorded_trace))
    def check(text: str) -> None:
        with tempfile.TemporaryDirectory() as where:
            path = Path(where) / "t.jsonl"
            path.write_text(text, encoding="utf-8")
            done = run_cli(["replay", str(path), str(MACHINE)], Path(where))
            assert_documented_outcome(done, {0, 1})  # 1: the replay diverges

    check()


def test_a_file_name_that_is_not_utf8_is_shown_not_a_traceback(tmp_path: Path) -> None:
    path = tmp_path / os.fsdecode(b"\xff-robot.yaml")
    path.write_bytes(MACHINE.read_bytes())
    trace = tmp_path / "t.jsonl"
    for argv in (["validate", str(path)], ["run", str(path), "--ticks", "2", "--trace",
                                          str(trace)], ["replay", str(trace)]):
        done = run_cli(argv, tmp_path)
        assert done.returncode == 0, done.stderr
        assert "Traceback" not in done.stderr
    assert "\\udcff-robot.yaml" in done.stdout
