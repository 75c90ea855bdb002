"""``fsm-engine schema`` and ``fsm-engine init``: the packaged schema, a starter repository that
validates and whose pre-commit hooks pass, and never an overwritten file."""

from __future__ import annotations

import io
import json
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

from fsm_engine.cli import main
from fsm_engine.schema import load_schema
from tests.export_tools import require
from tests.paths import ROOT

KINDS = ("machine", "wiring", "arena", "robot")
STARTER = ["machines/obstacle_avoider.yaml", "machines/scenarios/obstacle_avoider.csv",
           "schemas/machine.schema.json", ".vscode/settings.json", ".pre-commit-config.yaml"]


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(args), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("kind", KINDS)
def test_schema_writes_the_packaged_file_byte_for_byte(kind: str, tmp_path: Path) -> None:
    target = tmp_path / f"{kind}.json"
    assert cli("schema", kind, "-o", str(target)) == (0, "", "")
    packaged = (ROOT / "schemas" / f"{kind}.schema.json").read_bytes()
    assert target.read_bytes() == packaged
    status, out, _ = cli("schema", kind)
    assert (status, out.encode("utf-8")) == (0, packaged)


def test_schema_without_a_kind_is_the_machine_schema() -> None:
    status, out, _ = cli("schema")
    assert status == 0
    assert json.loads(out) == load_schema("machine")


@pytest.mark.parametrize("kind", KINDS)
def test_each_schema_has_a_stable_id_under_the_documentation_url(kind: str) -> None:
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    (docs_url,) = [line.split('"')[1] for line in pyproject.splitlines()
                   if line.startswith("Documentation = ")]
    assert load_schema(kind)["$id"] == f"{docs_url}en/stable/schemas/{kind}.schema.json"


def test_schema_to_an_unwritable_place_is_a_clear_error(tmp_path: Path) -> None:
    status, _, err = cli("schema", "-o", str(tmp_path / "missing" / "x.json"))
    assert status == 2
    assert "E504" in err
    assert "Traceback" not in err


def test_init_writes_the_starter_files(tmp_path: Path) -> None:
    status, out, err = cli("init", str(tmp_path / "demo"), "--no-git")
    assert (status, err) == (0, "")
    demo = tmp_path / "demo"
    assert sorted(str(p.relative_to(demo)) for p in demo.rglob("*") if p.is_file()) == sorted(
        STARTER)
    assert (demo / STARTER[0]).read_bytes() == (ROOT / STARTER[0]).read_bytes()
    assert (demo / STARTER[1]).read_bytes() == (ROOT / STARTER[1]).read_bytes()
    assert (demo / STARTER[2]).read_bytes() == (ROOT / STARTER[2]).read_bytes()
    assert f"wrote {demo / '.vscode/settings.json'}" in out
    assert cli("validate", str(demo / STARTER[0]))[0] == 0


def test_the_machines_schema_comment_finds_the_written_schema(tmp_path: Path) -> None:
    cli("init", str(tmp_path), "--no-git")
    first = (tmp_path / STARTER[0]).read_text(encoding="utf-8").splitlines()[0]
    relative = first.split("$schema=", 1)[1]
    assert (tmp_path / "machines" / relative).resolve() == (tmp_path / STARTER[2]).resolve()


def test_vscode_settings_map_machine_globs_to_the_written_schema(tmp_path: Path) -> None:
    cli("init", str(tmp_path), "--no-git")
    settings = json.loads((tmp_path / ".vscode/settings.json").read_text(encoding="utf-8"))
    assert settings["yaml.schemas"] == {"./schemas/machine.schema.json":
                                        ["*.fsm.yaml", "machines/*.yaml"]}


def test_the_pre_commit_config_runs_the_published_hooks_locally(tmp_path: Path) -> None:
    cli("init", str(tmp_path), "--no-git")
    config = yaml.safe_load((tmp_path / ".pre-commit-config.yaml").read_text(encoding="utf-8"))
    published = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8"))
    (repo,) = config["repos"]
    assert repo["repo"] == "local"
    assert repo["hooks"] == [{**hook, "language": "system"} for hook in published]


def test_init_refuses_to_overwrite_and_writes_nothing(tmp_path: Path) -> None:
    (tmp_path / ".vscode").mkdir()
    (tmp_path / ".vscode/settings.json").write_text("{}\n", encoding="utf-8")
    status, out, err = cli("init", str(tmp_path), "--no-git")
    assert (status, out) == (2, "")
    assert err.count("E506") == 1
    assert str(tmp_path / ".vscode/settings.json") in err
    assert "never overwrites" in err
    assert (tmp_path / ".vscode/settings.json").read_text(encoding="utf-8") == "{}\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == [".vscode", "settings.json"]


def test_init_names_every_existing_file(tmp_path: Path) -> None:
    cli("init", str(tmp_path), "--no-git")
    status, _, err = cli("init", str(tmp_path), "--no-git")
    assert status == 2
    assert err.count("E506") == len(STARTER)


def test_init_makes_a_git_repository_with_the_files_staged(tmp_path: Path) -> None:
    require(shutil.which("git") is not None, "git")
    demo = tmp_path / "demo"
    status, out, _ = cli("init", str(demo))
    assert status == 0
    assert "initialised a git repository" in out
    staged = subprocess.run(["git", "diff", "--cached", "--name-only"], cwd=demo,
                            capture_output=True, text=True, check=True).stdout.split()
    assert sorted(staged) == sorted(STARTER)


def test_init_inside_a_repository_leaves_its_index_alone(tmp_path: Path) -> None:
    require(shutil.which("git") is not None, "git")
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    status, out, _ = cli("init", str(tmp_path / "robot"))
    assert status == 0
    assert "initialised" not in out
    staged = subprocess.run(["git", "diff", "--cached", "--name-only"], cwd=tmp_path,
                            capture_output=True, text=True, check=True).stdout
    assert staged == ""


def test_init_without_git_writes_the_files_and_says_so(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("fsm_engine.cli._initrepo.shutil.which", lambda name: None)
    status, out, _ = cli("init", str(tmp_path / "demo"))
    assert status == 0
    assert "git not found: no repository made (pre-commit needs one)" in out
    assert not (tmp_path / "demo" / ".git").exists()
    assert (tmp_path / "demo" / STARTER[0]).is_file()
