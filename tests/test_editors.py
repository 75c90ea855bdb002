"""Editor integration, tested with the real yaml-language-server (tests/js, pinned) over LSP:
on a repository made by ``fsm-engine init``, a misspelled key is flagged and a state's keys are
completed, through the machine's ``$schema`` comment and through .vscode/settings.json."""

from __future__ import annotations

import io
import json
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from fsm_engine.cli import main
from tests.export_tools import require
from tests.lsp_client import YAML_LANGUAGE_SERVER, LanguageServer

START = ("  Start:        {outputs: {Left_motor: Stop,    Right_motor: Stop},    "
         "description: initial state}\n")
# Start written as a block mapping that lacks its outputs, the cursor on its empty key line.
START_BEING_WRITTEN = "  Start:\n    description: initial state\n    \n"


@pytest.fixture
def demo(tmp_path: Path) -> Path:
    status = main(["init", str(tmp_path / "demo"), "--no-git"], io.StringIO(), io.StringIO())
    assert status == 0
    return tmp_path / "demo"


@pytest.fixture
def server(demo: Path) -> Iterator[LanguageServer]:
    require(shutil.which("node") is not None, "node")
    require(YAML_LANGUAGE_SERVER.is_file(),
            "the yaml-language-server npm package (npm ci --prefix tests/js)")
    settings = json.loads((demo / ".vscode/settings.json").read_text(encoding="utf-8"))
    yaml_settings = {"validate": True, "completion": True, "hover": True,
                     "schemas": {str(demo / key): globs
                                 for key, globs in settings["yaml.schemas"].items()}}
    language_server = LanguageServer(["node", str(YAML_LANGUAGE_SERVER), "--stdio"], demo,
                                     yaml_settings)
    yield language_server
    language_server.close()


def machine_text(demo: Path) -> str:
    return (demo / "machines/obstacle_avoider.yaml").read_text(encoding="utf-8")


def test_the_starter_machine_has_no_diagnostics(demo: Path, server: LanguageServer) -> None:
    path = demo / "machines/obstacle_avoider.yaml"
    server.open(path, machine_text(demo))
    assert server.diagnostics(path, non_empty=False) == []


def test_a_misspelled_key_is_flagged_through_the_schema_comment(
    demo: Path, server: LanguageServer
) -> None:
    path = demo / "machines/obstacle_avoider.yaml"
    text = machine_text(demo)
    assert "\ninitial: Start\n" in text
    server.open(path, text.replace("\ninitial: Start\n", "\nintial: Start\n"))
    messages = [d["message"] for d in server.diagnostics(path)]
    assert any("intial" in m and "not allowed" in m for m in messages), messages
    assert any("initial" in m and "Missing property" in m for m in messages), messages


def test_a_states_keys_are_completed(demo: Path, server: LanguageServer) -> None:
    path = demo / "machines/obstacle_avoider.yaml"
    text = machine_text(demo)
    assert START in text
    edited = text.replace(START, START_BEING_WRITTEN)
    server.open(path, edited)
    line = edited.splitlines().index("  Start:") + 2
    labels = server.completion_labels(path, line, 4)
    assert "outputs" in labels, labels
    assert "description" not in labels  # already there: only the keys the state still lacks


def test_settings_json_maps_a_fsm_yaml_file_without_a_schema_comment(
    demo: Path, server: LanguageServer
) -> None:
    path = demo / "robot.fsm.yaml"
    text = machine_text(demo).split("\n", 1)[1]  # drop the $schema comment line
    assert "yaml-language-server" not in text.splitlines()[0]
    server.open(path, text.replace("\ntick: 100ms", "\ntock: 100ms"))
    messages = [d["message"] for d in server.diagnostics(path)]
    assert any("tock" in m and "not allowed" in m for m in messages), messages
