"""CLI start-up (issue #10 item 6): a command imports only what it uses; commands stay apart.

Timings live in tests/benchmarks/bench_cli.py (no timed assertions here); these tests hold the
causes of a slow start in place: which modules ``import fsm_engine.cli`` loads, and that no
command module imports another.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from tests.paths import ROOT

CLI = ROOT / "fsm_engine" / "cli"
HEAVY = ("jsonschema", "urllib", "yaml", "xml", "http", "email", "ssl", "referencing")


def _imported(code: str) -> set[str]:
    """Every module ``python -X importtime -c code`` imports (top-level package names)."""
    result = subprocess.run([sys.executable, "-X", "importtime", "-c", code],
                            capture_output=True, text=True, check=True, cwd=ROOT)
    names = set()
    for line in result.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            name = line.rsplit("|", 1)[1].strip()
            if name != "imported package":
                names.add(name.split(".")[0])
    return names


def test_importing_the_cli_imports_neither_jsonschema_nor_urllib() -> None:
    imported = _imported("import fsm_engine.cli")
    assert "fsm_engine" in imported  # the measurement works
    assert sorted(imported & set(HEAVY)) == []


def test_export_dot_does_not_pull_in_xml_sax_and_urllib() -> None:
    imported = _imported("import fsm_engine.export.dot")
    assert sorted(imported & {"xml", "urllib", "http", "email", "ssl"}) == []


def test_load_machine_still_works_through_the_lazy_package() -> None:
    import fsm_engine

    machine = fsm_engine.load_machine(ROOT / "machines" / "obstacle_avoider.yaml")
    assert machine.name == "obstacle_avoider"
    assert fsm_engine.load_machine_text is fsm_engine.loader.load_machine_text
    with pytest.raises(AttributeError):
        fsm_engine.no_such_name  # noqa: B018 - the lazy __getattr__ still refuses unknown names


def _command_modules() -> set[str]:
    return {p.stem for p in CLI.glob("*.py") if not p.stem.startswith("_")}


def _cli_imports(path: Path) -> set[str]:
    """The fsm_engine.cli modules ``path`` imports, function-level imports included."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                found.add(node.module.split(".")[0])
            else:
                found.update(alias.name for alias in node.names)
    return found


@pytest.mark.parametrize("module", sorted(_command_modules()))
def test_no_command_module_imports_another(module: str) -> None:
    imported = _cli_imports(CLI / f"{module}.py") & _command_modules()
    assert sorted(imported - {module}) == []


@pytest.mark.parametrize("module", sorted(p.stem for p in CLI.glob("_*.py")
                                          if p.stem != "__init__"))
def test_no_shared_cli_module_imports_a_command(module: str) -> None:
    assert sorted(_cli_imports(CLI / f"{module}.py") & _command_modules()) == []


def test_the_plain_run_loop_is_not_in_the_realtime_module() -> None:
    source = (CLI / "_realtime.py").read_text(encoding="utf-8")
    assert "Interpreter(" not in source
    assert "def run_realtime" in source
