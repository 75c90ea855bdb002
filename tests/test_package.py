"""Packaging: the sdist and wheel pass twine's checks, carry the licence, the metadata, the schema
and the machines; the wheel works outside the checkout; the sdist holds every tracked file."""

from __future__ import annotations

import email
import filecmp
import os
import shutil
import subprocess
import sys
import tarfile
import zipfile
from email.message import Message
from pathlib import Path

import pytest

import fsm_engine
from tests.export_tools import require
from tests.paths import ROOT

DATA_DIRS = ("schemas", "machines")


DISTRIBUTION = "robot-fsm-engine"  # "fsm-engine" on PyPI is someone else's project


@pytest.fixture(scope="module")
def dist(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The sdist and the wheel, built without network by hatchling from this environment."""
    target = tmp_path_factory.mktemp("dist")
    build = subprocess.run(
        [sys.executable, "-m", "hatchling", "build", "-d", str(target)],
        check=False, capture_output=True, text=True, cwd=ROOT,
    )
    assert build.returncode == 0, build.stderr
    return target


@pytest.fixture(scope="module")
def wheel(dist: Path) -> Path:
    (built,) = dist.glob("robot_fsm_engine-*.whl")
    return built


@pytest.fixture(scope="module")
def sdist(dist: Path) -> Path:
    (built,) = dist.glob("robot_fsm_engine-*.tar.gz")
    return built


@pytest.fixture(scope="module")
def unpacked_wheel(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel, unzipped: what pip would put in site-packages."""
    target = tmp_path_factory.mktemp("site")
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(target)  # noqa: S202 - the wheel we just built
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
    (entry_points,) = unpacked_wheel.glob("robot_fsm_engine-*.dist-info/entry_points.txt")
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


def test_twine_check_strict_passes_on_both_artefacts(dist: Path) -> None:
    artefacts = sorted(str(p) for p in dist.iterdir())
    assert len(artefacts) == 2
    result = subprocess.run([sys.executable, "-m", "twine", "check", "--strict", *artefacts],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.count("PASSED") == 2


def wheel_metadata(unpacked_wheel: Path) -> Message:
    (metadata,) = unpacked_wheel.glob("robot_fsm_engine-*.dist-info/METADATA")
    return email.message_from_string(metadata.read_text(encoding="utf-8"))


def test_the_wheel_holds_the_licence_and_names_our_distribution(unpacked_wheel: Path) -> None:
    (licence,) = unpacked_wheel.glob("robot_fsm_engine-*.dist-info/licenses/LICENSE")
    assert licence.read_text(encoding="utf-8") == (ROOT / "LICENSE").read_text(encoding="utf-8")
    metadata = wheel_metadata(unpacked_wheel)
    assert metadata["Name"] == DISTRIBUTION
    assert metadata["License-Expression"] == "MIT"
    assert any(url.startswith("Documentation, https://")
               for url in metadata.get_all("Project-URL", []))


def test_the_classifiers_name_versions_status_audience_and_topic(unpacked_wheel: Path) -> None:
    classifiers = set(wheel_metadata(unpacked_wheel).get_all("Classifier", []))
    for minor in range(10, 14):
        assert f"Programming Language :: Python :: 3.{minor}" in classifiers
    assert "Topic :: Software Development :: Embedded Systems" in classifiers
    assert "Operating System :: OS Independent" in classifiers
    assert any(c.startswith("Development Status :: ") for c in classifiers)
    assert any(c.startswith("Intended Audience :: ") for c in classifiers)


def test_the_sdist_holds_every_tracked_file(sdist: Path) -> None:
    """What the tests read (mkdocs.yml, .ci/run, tests/js/…) is in the sdist, so they run there."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs a git checkout to list the tracked files (this is an unpacked sdist)")
    tracked = subprocess.run(["git", "ls-files"], capture_output=True, text=True, check=True,
                             cwd=ROOT).stdout.split()
    with tarfile.open(sdist) as archive:
        members = {name.split("/", 1)[1] for name in archive.getnames() if "/" in name}
    assert "LICENSE" in members
    assert [name for name in tracked if name not in members] == []
    assert not any(name.startswith("tests/js/node_modules/") for name in members)


def test_init_from_the_wheel_writes_a_repository_that_validates(
    unpacked_wheel: Path, tmp_path: Path
) -> None:
    """What a wheel user gets: the example machine, the schema and the hooks' configuration."""
    assert (unpacked_wheel / "fsm_engine/_data/.pre-commit-hooks.yaml").is_file()
    environment = {**os.environ, "PYTHONPATH": str(unpacked_wheel)}
    made = subprocess.run([sys.executable, "-m", "fsm_engine", "init", "demo", "--no-git"],
                          capture_output=True, text=True, check=False, cwd=tmp_path,
                          env=environment)
    assert made.returncode == 0, made.stderr
    demo = tmp_path / "demo"
    for name in ("machines/obstacle_avoider.yaml", "schemas/machine.schema.json",
                 ".pre-commit-config.yaml", ".vscode/settings.json"):
        assert (demo / name).is_file(), name
    checked = subprocess.run(
        [sys.executable, "-m", "fsm_engine", "validate", "machines/obstacle_avoider.yaml"],
        capture_output=True, text=True, check=False, cwd=demo, env=environment)
    assert checked.returncode == 0, checked.stderr


def test_the_done_when_commands_work_in_a_fresh_venv_from_the_wheel(
    wheel: Path, tmp_path: Path
) -> None:
    """Issue 14's check, outside the checkout: a new venv, the wheel (its two dependencies from
    the package registry), then `fsm-engine init demo && cd demo && fsm-engine validate
    machines/*.yaml && pre-commit run --all-files`."""
    require(shutil.which("git") is not None, "git (init makes a repository for pre-commit)")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    installed = subprocess.run([str(venv / "bin" / "pip"), "install", "-q",
                                "--disable-pip-version-check", str(wheel)],
                               capture_output=True, text=True, check=False, timeout=600)
    assert installed.returncode == 0, installed.stderr
    environment = {**os.environ, "PATH": f"{venv / 'bin'}{os.pathsep}{os.environ['PATH']}",
                   "PRE_COMMIT_HOME": str(tmp_path / "pre-commit-home")}
    environment.pop("PYTHONPATH", None)
    # pre-commit itself comes from this environment; the hooks run the venv's fsm-engine.
    pre_commit = f"'{sys.executable}' -m pre_commit"
    command = ("fsm-engine init demo && cd demo && fsm-engine validate machines/*.yaml && "
               f"{pre_commit} run --all-files")
    done = subprocess.run(["bash", "-c", command], capture_output=True, text=True, check=False,
                          cwd=tmp_path, env=environment, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "machines/obstacle_avoider.yaml: ok" in done.stdout
    assert done.stdout.count("Passed") == 2
    which = subprocess.run(["bash", "-c", "command -v fsm-engine"], capture_output=True,
                           text=True, check=True, env=environment)
    assert which.stdout.strip() == str(venv / "bin" / "fsm-engine")
