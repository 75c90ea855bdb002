"""Packaging: the wheel carries the schema and the machines, and works outside the checkout."""

from __future__ import annotations

import filecmp
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import fsm_engine

ROOT = Path(__file__).resolve().parents[1]
DATA_DIRS = ("schemas", "machines")


@pytest.fixture(scope="module")
def unpacked_wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The project's wheel, built without network (hatchling from this environment), unzipped."""
    dist = tmp_path_factory.mktemp("dist")
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
         "-w", str(dist), str(ROOT)],
        check=False, capture_output=True, text=True,
    )
    assert build.returncode == 0, build.stderr
    (wheel,) = dist.glob("fsm_engine-*.whl")
    target = tmp_path_factory.mktemp("site")
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(target)
    return target


def shipped_files() -> list[Path]:
    return sorted(p.relative_to(ROOT) for d in DATA_DIRS for p in (ROOT / d).rglob("*")
                  if p.is_file())


def test_the_wheel_holds_copies_equal_to_the_top_level_files(unpacked_wheel: Path) -> None:
    files = shipped_files()
    assert Path("schemas/machine.schema.json") in files
    assert Path("machines/obstacle_avoider.yaml") in files
    packaged = unpacked_wheel / "fsm_engine" / "_data"
    for relative in files:
        assert filecmp.cmp(ROOT / relative, packaged / relative, shallow=False), relative


def test_the_wheel_is_typed_and_has_the_console_script(unpacked_wheel: Path) -> None:
    assert (unpacked_wheel / "fsm_engine" / "py.typed").is_file()
    (entry_points,) = unpacked_wheel.glob("fsm_engine-*.dist-info/entry_points.txt")
    assert "fsm-engine = fsm_engine.cli:main" in entry_points.read_text(encoding="utf-8")


def test_the_installed_cli_finds_its_files_outside_the_checkout(
    unpacked_wheel: Path, tmp_path: Path
) -> None:
    environment = {**os.environ, "PYTHONPATH": str(unpacked_wheel)}
    probe = subprocess.run(
        [sys.executable, "-c", "import fsm_engine; print(fsm_engine.__file__)"],
        capture_output=True, text=True, check=True, cwd=tmp_path, env=environment,
    )
    assert probe.stdout.strip().startswith(str(unpacked_wheel))
    result = subprocess.run(
        [sys.executable, "-m", "fsm_engine", "run", "--ticks", "31", "--format", "csv"],
        capture_output=True, text=True, check=False, cwd=tmp_path, env=environment,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[-1].startswith("31,3.1,Move_forward,Forward,Forward")


def test_the_version_is_the_projects() -> None:
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert f'version = "{fsm_engine.__version__}"' in pyproject
