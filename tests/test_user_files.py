"""Every kind of user file reports its problems the same way, through the command that reads it.

Machine, wiring, arena, robot, input script (CSV) and trace: a malformed file is
``file:line:col: CODE message (hint)`` with exit 2, and a FIFO or a device is refused at once.
"""

from __future__ import annotations

import io
import os
import re
import shlex
import threading
from pathlib import Path

import pytest

from fsm_engine import FsmError, load_machine_text
from fsm_engine.cli import main
from fsm_engine.documents import KINDS, load_schema, schema_validator
from fsm_engine.sim import load_arena_text, load_robot_text
from tests.paths import ROOT


@pytest.mark.parametrize("name", ["machine", "wiring", "arena", "robot"])
def test_each_shipped_schema_loads_once(name: str) -> None:
    assert load_schema(name)["$schema"].endswith("2020-12/schema")
    assert schema_validator(name) is schema_validator(name)


@pytest.mark.parametrize("load", [load_machine_text, load_arena_text, load_robot_text])
def test_missing_properties_are_each_reported_once_about_the_file(load: object) -> None:
    with pytest.raises(FsmError) as caught:
        load("format: 1\n", source="f.yaml")  # type: ignore[operator]
    lines = [str(d) for d in caught.value.diagnostics]  # type: ignore[attr-defined]
    assert len(lines) == len(set(lines)) >= 2
    assert all(line.startswith("f.yaml:1:1: E101 the file is missing the required property")
               for line in lines)


# Every user file kind, through the command that reads it: ``{f}`` is the file.
COMMANDS = {
    "machine": "validate {f}",
    "wiring": "run --realtime --ticks 1 --wiring {f} machines/obstacle_avoider.yaml",
    "arena": "simulate --arena {f} --seconds 1 -o out.svg",
    "robot": "simulate --robot {f} --seconds 1 -o out.svg",
    "script": "run machines/obstacle_avoider.yaml --inputs {f}",
    "trace": "replay {f}",
}

# A file of each kind that is malformed in its own format, and where the problem is.
MALFORMED = {
    "machine": ("format: 1\nname: [oops\n", "3:1: E004"),
    "wiring": ("format: 1\n\tmachine: x\n", "2:1: E004"),
    "arena": ("format: 1\nsize: {width: 4, height: 3}\nstart: {x: 1, y: 1}\nname: a\nsize: {}\n",
              "5:1: E005"),
    "robot": ("format: 1\nbody:\n  radius: 0.1\n    wheel_base: 0.16\n", "4:5: E004"),
    "script": ("t,Obstacle_detector\n0,1\n0.5,maybe\n", "3:5: E518"),
    "trace": ('{"type": "header", "format": 1}\n{"type": "tick", "tick": }\n{}\n', "2:26: E703"),
}

DIAGNOSTIC = re.compile(r"^(?P<file>\S+?):(?P<line>\d+):(?P<col>\d+): (?P<code>[EW]\d{3}) "
                        r"(?P<message>.+?)(?: \((?P<hint>.+)\))?$")


def run_cli(command: str, path: str, cwd: Path) -> tuple[int, str]:
    """Run ``fsm-engine COMMAND`` in-process in ``cwd``, failing if it takes over 20 s."""
    out, err = io.StringIO(), io.StringIO()
    result: list[int] = []
    argv = shlex.split(command.format(f=shlex.quote(path)))
    previous = os.getcwd()
    os.chdir(cwd)
    try:
        worker = threading.Thread(target=lambda: result.append(main(argv, out, err)),
                                  daemon=True)
        worker.start()
        worker.join(20)
    finally:
        os.chdir(previous)
    assert result, f"fsm-engine {command} did not finish: it blocked on {path}"
    return result[0], err.getvalue() + out.getvalue()


@pytest.fixture
def workdir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GPIOZERO_PIN_FACTORY", "mock")
    (tmp_path / "machines").symlink_to(ROOT / "machines")
    return tmp_path


def assert_one_located_diagnostic(printed: str, path: str, code: str) -> re.Match[str]:
    assert "Traceback" not in printed
    lines = [line for line in printed.splitlines() if DIAGNOSTIC.match(line)]
    assert lines, printed
    match = DIAGNOSTIC.match(lines[0])
    assert match is not None
    assert match["file"] == path
    assert match["code"] == code
    return match


@pytest.mark.parametrize("kind", sorted(COMMANDS))
def test_a_malformed_file_of_every_kind_is_reported_the_same_way(kind: str,
                                                                 workdir: Path) -> None:
    text, where = MALFORMED[kind]
    (workdir / "bad").write_text(text)
    status, printed = run_cli(COMMANDS[kind], "bad", workdir)
    assert status == 2, printed
    position, code = where.rsplit(": ", 1)
    match = assert_one_located_diagnostic(printed, "bad", code)
    assert f"{match['line']}:{match['col']}" == position, printed


@pytest.mark.parametrize("kind", sorted(COMMANDS))
def test_a_file_of_every_kind_that_is_not_utf8_is_reported_the_same_way(kind: str,
                                                                         workdir: Path) -> None:
    (workdir / "latin1").write_bytes(b"format: 1\nname: caf\xe9\n")
    status, printed = run_cli(COMMANDS[kind], "latin1", workdir)
    assert status == 2, printed
    match = assert_one_located_diagnostic(printed, "latin1", "E003")
    assert (match["line"], match["col"]) == ("2", "10")
    assert match["message"] == f"the {KINDS[kind]} is not UTF-8: byte 0xe9 cannot be decoded"
    assert match["hint"] == "save the file as UTF-8"


@pytest.mark.parametrize("special", ["fifo", "/dev/zero"])
@pytest.mark.parametrize("kind", sorted(COMMANDS))
def test_a_fifo_or_a_device_of_every_kind_is_refused_fast(kind: str, special: str,
                                                          workdir: Path) -> None:
    path = special
    if special == "fifo":
        os.mkfifo(workdir / "fifo")
    status, printed = run_cli(COMMANDS[kind], path, workdir)
    assert status == 2, printed
    assert "Traceback" not in printed
    assert f"{path}: E001 cannot read the {KINDS[kind]}: it is a" in printed
    assert "not a regular file (give the path of a regular file)" in printed


def test_a_trace_naming_a_fifo_as_its_machine_file_is_refused(workdir: Path) -> None:
    os.mkfifo(workdir / "m.yaml")
    (workdir / "t.jsonl").write_text(
        '{"type": "header", "format": 1, "machine": "m", "machine_file": "m.yaml"}\n')
    status, printed = run_cli("replay {f}", "t.jsonl", workdir)
    assert status == 2
    assert "m.yaml: E001 cannot read the machine file: it is a FIFO" in printed
