"""``fsm-engine generate``: writes the files, and ``--check`` finds stale ones and says why."""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import pytest

from fsm_engine.cli import main
from tests.paths import MACHINES


def run(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(args), out, err)
    return status, out.getvalue(), err.getvalue()


@pytest.fixture
def machine_file(tmp_path: Path) -> Path:
    path = tmp_path / "robot.yaml"
    shutil.copy(MACHINES / "obstacle_avoider.yaml", path)
    return path


@pytest.mark.parametrize(("lang", "names"), [("c", ["obstacle_avoider.c", "obstacle_avoider.h"]),
                                             ("python", ["obstacle_avoider.py"])])
def test_generate_writes_the_files_with_their_provenance(machine_file: Path, tmp_path: Path,
                                                         lang: str, names: list[str]) -> None:
    out = tmp_path / "build" / "deep"
    status, stdout, _ = run("generate", str(machine_file), "--lang", lang, "-o", str(out))
    assert status == 0
    assert sorted(p.name for p in out.iterdir()) == names
    assert stdout.count("wrote ") == len(names)
    text = (out / names[0]).read_text("utf-8")
    assert "machine file: robot.yaml" in text
    assert "generator: fsm-engine 0.1.0 generate --lang " + lang in text
    status, stdout, _ = run("generate", str(machine_file), "--lang", lang, "-o", str(out))
    assert (status, stdout) == (0, "")  # unchanged files are not rewritten


def test_check_passes_on_fresh_files_and_fails_on_a_changed_machine(machine_file: Path,
                                                                    tmp_path: Path) -> None:
    out = str(tmp_path / "gen")
    assert run("generate", str(machine_file), "--lang", "c", "-o", out)[0] == 0
    status, stdout, _ = run("generate", str(machine_file), "--lang", "c", "-o", out, "--check")
    assert status == 0
    assert "up to date" in stdout
    machine_file.write_text(machine_file.read_text("utf-8").replace("after 3s", "after 2s"),
                            "utf-8")
    status, stdout, stderr = run("generate", str(machine_file), "--lang", "c", "-o", out,
                                 "--check")
    assert status == 1
    assert "obstacle_avoider.c: generated from another version of robot.yaml" in stdout
    assert '+    {obstacle_avoider_state_Start, obstacle_avoider_state_Move_forward, "after 2s"}' \
        in stdout
    assert "2 generated file(s) out of date" in stderr


def test_check_names_missing_and_hand_edited_files(machine_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "gen"
    assert run("generate", str(machine_file), "--lang", "python", "-o", str(out))[0] == 0
    module = out / "obstacle_avoider.py"
    module.write_text(module.read_text("utf-8") + "# tweak\n", "utf-8")
    status, stdout, _ = run("generate", str(machine_file), "--lang", "python", "-o", str(out),
                            "--check")
    assert status == 1
    assert "edited by hand" in stdout
    module.unlink()
    status, stdout, _ = run("generate", str(machine_file), "--lang", "python", "-o", str(out),
                            "--check")
    assert (status, stdout.strip()) == (1, f"{module.as_posix()}: missing")


def test_name_sets_the_file_name_and_the_prefix(machine_file: Path, tmp_path: Path) -> None:
    status, _, _ = run("generate", str(machine_file), "--lang", "c", "-o", str(tmp_path),
                       "--name", "left_robot")
    assert status == 0
    assert "left_robot_step(" in (tmp_path / "left_robot.c").read_text("utf-8")


def test_an_invalid_machine_is_exit_2_with_diagnostics(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: 1\nname: x\n", "utf-8")
    status, _, stderr = run("generate", str(bad), "--lang", "c", "-o", str(tmp_path))
    assert status == 2
    assert "E101" in stderr
    assert not list(tmp_path.glob("*.c"))


def test_an_unwritable_output_directory_is_e504(machine_file: Path, tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("", "utf-8")
    status, _, stderr = run("generate", str(machine_file), "--lang", "c", "-o", str(blocker))
    assert status == 2
    assert "E504" in stderr
