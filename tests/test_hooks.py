"""pre-commit: the hooks of .pre-commit-hooks.yaml, installed by ``pre-commit try-repo`` from this
repository (pip fetches hatchling from the package registry), and the local hooks ``fsm-engine
init`` writes, pass on the starter repository and fail, naming the code, on a broken machine."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.export_tools import require
from tests.paths import ROOT

BROKEN = "format: 1\nname: broken\ntick: 100ms\ninitial: Nowhere\nstates: {}\n"



def environment(home: Path) -> dict[str, str]:
    bin_dir = str(Path(sys.executable).parent)  # this venv's fsm-engine, as a user's shell has it
    return {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
            "PRE_COMMIT_HOME": str(home),
            # try-repo commits uncommitted changes to a shadow repository: give git a name.
            "GIT_AUTHOR_NAME": "test", "GIT_AUTHOR_EMAIL": "test@localhost",
            "GIT_COMMITTER_NAME": "test", "GIT_COMMITTER_EMAIL": "test@localhost"}


@pytest.fixture(scope="module")
def home(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One pre-commit cache for the module: try-repo installs the hook environment once."""
    require(shutil.which("git") is not None, "git (pre-commit needs a repository)")
    return tmp_path_factory.mktemp("pre-commit-home")


def starter(tmp_path: Path, home: Path) -> Path:
    demo = tmp_path / "demo"
    made = subprocess.run(["fsm-engine", "init", str(demo)], capture_output=True, text=True,
                          check=False, env=environment(home))
    assert made.returncode == 0, made.stderr
    return demo


def pre_commit(demo: Path, home: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "pre_commit", *args], cwd=demo,
                          capture_output=True, text=True, check=False, env=environment(home),
                          timeout=600)


def break_a_machine(demo: Path, home: Path) -> None:
    (demo / "machines" / "broken.yaml").write_text(BROKEN, encoding="utf-8")
    subprocess.run(["git", "add", "machines/broken.yaml"], cwd=demo, check=True,
                   env=environment(home))


def test_the_starter_repositorys_local_hooks_pass(tmp_path: Path, home: Path) -> None:
    demo = starter(tmp_path, home)
    result = pre_commit(demo, home, "run", "--all-files")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "fsm-engine validate" in result.stdout
    assert "fsm-engine check" in result.stdout
    assert result.stdout.count("Passed") == 2


def test_the_starter_repositorys_local_hooks_fail_on_a_broken_machine(
    tmp_path: Path, home: Path
) -> None:
    demo = starter(tmp_path, home)
    break_a_machine(demo, home)
    result = pre_commit(demo, home, "run", "--all-files")
    assert result.returncode == 1
    assert "machines/broken.yaml:4:10: E201 unknown state 'Nowhere'" in result.stdout


def test_try_repo_installs_this_repositorys_hooks_and_they_pass_then_fail(
    tmp_path: Path, home: Path
) -> None:
    demo = starter(tmp_path, home)
    passed = pre_commit(demo, home, "try-repo", str(ROOT), "--all-files")
    assert passed.returncode == 0, passed.stdout + passed.stderr
    assert "id: fsm-validate" in passed.stdout
    assert "id: fsm-check" in passed.stdout
    assert passed.stdout.count("Passed") == 2
    break_a_machine(demo, home)
    failed = pre_commit(demo, home, "try-repo", str(ROOT), "fsm-validate", "--all-files")
    assert failed.returncode == 1
    assert "machines/broken.yaml:4:10: E201 unknown state 'Nowhere'" in failed.stdout
