"""fsm_engine.output: an output file is written whole or not at all, keeps its permissions, and
is never one of the command's inputs (tests/test_cli_outputs.py runs the same through the CLI)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from fsm_engine.codes import E504, E540
from fsm_engine.errors import ScriptError
from fsm_engine.output import OutputError, refuse_input, write_output_file


def test_a_new_file_gets_the_data_and_no_temporary_is_left(tmp_path: Path) -> None:
    target = tmp_path / "out.svg"
    write_output_file(target, b"<svg/>")
    assert target.read_bytes() == b"<svg/>"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.svg"]


def test_an_existing_file_is_replaced_and_keeps_its_mode(tmp_path: Path) -> None:
    target = tmp_path / "out.md"
    target.write_bytes(b"old text that is longer than the new")
    target.chmod(0o640)
    write_output_file(target, b"new")
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640


def test_a_new_file_gets_the_umask_mode_not_the_private_temporary_one(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        write_output_file(tmp_path / "new.txt", b"x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == 0o644


@pytest.mark.parametrize("where", ["missing/dir/out.svg", "adir"])
def test_a_file_that_cannot_be_written_is_e504_naming_it(tmp_path: Path, where: str) -> None:
    (tmp_path / "adir").mkdir()
    target = tmp_path / where
    with pytest.raises(OutputError) as caught:
        write_output_file(target, b"x")
    (problem,) = caught.value.diagnostics
    assert problem.code == E504
    assert problem.location.file == str(target)
    assert problem.message.startswith(f"cannot write {target}: ")
    assert isinstance(caught.value, ScriptError)  # callers that catch ScriptError see it
    assert not list(tmp_path.rglob("*.tmp"))


def test_a_failed_write_keeps_the_old_file_whole(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "page.md"
    target.write_bytes(b"the old page")

    def full_disk(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(OutputError, match="No space left on device"):
        write_output_file(target, b"the new page")
    assert target.read_bytes() == b"the old page"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["page.md"]


def test_a_device_is_written_in_place() -> None:
    write_output_file(os.devnull, b"discarded")  # a rename over /dev/null would fail
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_an_input_is_refused_by_any_name(tmp_path: Path) -> None:
    machine = tmp_path / "robot.yaml"
    machine.write_text("x", encoding="utf-8")
    link = tmp_path / "link.yaml"
    link.symlink_to(machine)
    for target in (machine, link, tmp_path / "." / "robot.yaml"):
        with pytest.raises(OutputError) as caught:
            refuse_input(target, [None, machine], what="trace")
        (problem,) = caught.value.diagnostics
        assert problem.code == E540
        assert problem.message == f"refusing to write the trace over the input file {machine}"
    assert machine.read_text(encoding="utf-8") == "x"


def test_an_output_that_is_no_input_passes(tmp_path: Path) -> None:
    machine = tmp_path / "robot.yaml"
    machine.write_text("x", encoding="utf-8")
    refuse_input(tmp_path / "robot.svg", [machine, None, tmp_path / "missing.csv"])
