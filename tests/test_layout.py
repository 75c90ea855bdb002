"""The suite mirrors the package, and imports its shared helpers one way (tests/README.md).

Every module of ``fsm_engine`` that has behaviour has a test file named after it:
``fsm_engine/x.py`` → ``tests/test_x.py``; ``fsm_engine/p/m.py`` → ``tests/test_p_m.py`` (a
leading underscore dropped: ``sim/_files.py`` → ``test_sim_files.py``); a package's
``__init__.py`` → ``tests/test_p.py``; the package root (the public API) → ``tests/test_api.py``.
The packages in :data:`WHOLE_PACKAGES` are tested as a whole by their ``tests/test_<p>*.py``
files. Pure re-export modules are listed in :data:`NO_BEHAVIOUR`, and the test checks they really
define nothing.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.paths import ROOT

PACKAGE = ROOT / "fsm_engine"
TESTS = ROOT / "tests"

NO_BEHAVIOUR = {
    "__main__": "runs cli.main; tested as `python -m fsm_engine` by tests/test_cli.py",
    "_version": "the version string",
    "expr": "package docstring only",
    "export": "re-exports its modules",
    "generate": "re-exports its modules",
    "providers": "re-exports its modules",
    "realtime": "re-exports its modules",
    "sim": "re-exports its modules",
}
"""Modules with no function or class of their own, so nothing of theirs to test: name → why."""

WHOLE_PACKAGES = {
    "analysis": "test_analysis.py, test_analysis_properties.py: one exploration, many findings",
    "cli": "test_cli*.py: the commands are tested through main(argv), as a user runs them",
    "documents": "test_documents.py: one pipeline, tested end to end per file kind",
    "providers": "test_providers.py: the providers side by side against their Protocols",
    "realtime": "test_realtime*.py: runner, faults and report are one loop",
    "testing": "test_testing.py: the strategies with the properties they promise",
}
"""Packages whose modules are tested together by ``tests/test_<package>*.py``: name → where."""


def modules() -> Iterator[str]:
    """Every module of the package, dotted relative to ``fsm_engine`` (``""`` is the root)."""
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts)


def mirrors(module: str) -> list[str]:
    """The test files, relative to tests/, any one of which mirrors ``module``."""
    if not module:
        return ["test_api.py"]
    *package, name = module.split(".")
    flat = "_".join([*package, name.lstrip("_")])
    names = [f"test_{flat}.py"]
    if package:
        names.append("/".join([*package, f"test_{name.lstrip('_')}.py"]))
    return names


def whole_package(module: str) -> str | None:
    """The package in :data:`WHOLE_PACKAGES` that ``module`` belongs to, if any."""
    top = module.split(".")[0]
    return top if top in WHOLE_PACKAGES else None


def has_tests(path: Path) -> bool:
    """Whether ``path`` exists and defines at least one test function."""
    if not path.is_file():
        return False
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return any(isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
               and node.name.startswith("test_") for node in ast.walk(tree))


def test_every_module_with_behaviour_has_its_test_file() -> None:
    missing = []
    for module in modules():
        if module in NO_BEHAVIOUR:
            continue
        package = whole_package(module)
        if package is not None:
            if any(has_tests(path) for path in TESTS.glob(f"test_{package}*.py")):
                continue
            missing.append(f"{module or 'fsm_engine'}: tests/test_{package}*.py")
            continue
        if not any(has_tests(TESTS / name) for name in mirrors(module)):
            missing.append(f"{module or 'fsm_engine'}: tests/{mirrors(module)[0]}")
    assert not missing, "modules without their test file (name: the file to write):\n" + \
        "\n".join(missing)


def _source(module: str) -> Path:
    relative = Path(*module.split(".")) if module else Path()
    path = PACKAGE / relative.with_suffix(".py") if module else PACKAGE / "__init__.py"
    return path if path.is_file() else PACKAGE / relative / "__init__.py"


@pytest.mark.parametrize("module", sorted(NO_BEHAVIOUR))
def test_a_module_listed_without_behaviour_defines_no_function_or_class(module: str) -> None:
    path = _source(module)
    assert path.is_file(), f"{module} is listed in NO_BEHAVIOUR but does not exist"
    tree = ast.parse(path.read_text(encoding="utf-8"))
    defined = [node.name for node in ast.walk(tree)
               if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)]
    assert not defined, f"{module} defines {defined}: give it a test file and drop it from the list"


def test_every_whole_package_listed_is_a_package() -> None:
    for package in WHOLE_PACKAGES:
        assert (PACKAGE / package / "__init__.py").is_file(), package


def test_the_mirror_names_follow_the_rule() -> None:
    """The naming rule itself, on examples (the layout test above relies on it)."""
    assert mirrors("") == ["test_api.py"]
    assert mirrors("model") == ["test_model.py"]
    assert mirrors("export") == ["test_export.py"]
    assert mirrors("export.dot") == ["test_export_dot.py", "export/test_dot.py"]
    assert mirrors("sim._files") == ["test_sim_files.py", "sim/test_files.py"]
    assert whole_package("cli._console") == "cli"
    assert whole_package("sim.arena") is None


# --- one import style for the shared helpers -------------------------------------------------

SCRIPTS = ("benchmarks", "golden", "js")
"""Folders under tests/ whose files also run as scripts (``python tests/benchmarks/bench_x.py``,
``python tests/golden/regenerate.py``) or hold no Python: they put the root on ``sys.path``
themselves, so only the tests' imports of them follow the rule."""


def _suite_files() -> Iterator[Path]:
    for path in sorted(TESTS.rglob("*.py")):
        parts = path.relative_to(TESTS).parts
        if parts[0] not in SCRIPTS:
            yield path


def _local_names() -> set[str]:
    """Top-level names a bare import could reach inside tests/: its modules and folders."""
    names = {path.stem for path in TESTS.rglob("*.py") if "node_modules" not in path.parts}
    names |= {path.name for path in TESTS.iterdir() if path.is_dir()}
    return names - {"tests"}


def _bad_imports(path: Path, local: set[str]) -> Iterator[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                yield f"line {node.lineno}: relative import (write from tests.<helper> import ...)"
                continue
            targets = [node.module or ""]
        elif isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        for target in targets:
            top = target.split(".")[0]
            if top in local:
                yield f"line {node.lineno}: import {target} (write tests.{target})"
            if target.split(".")[-1] == "conftest":
                yield f"line {node.lineno}: import {target} (conftest holds fixtures: ask for " \
                      "them by parameter name; paths are in tests.paths)"
        if isinstance(node, ast.Name) and node.id == "__file__" and path.name != "paths.py":
            yield f"line {node.lineno}: __file__ (the root and the machines are in tests.paths)"
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and isinstance(node.func.value, ast.Attribute)
                and node.func.value.attr == "path" and node.func.attr in {"insert", "append"}):
            yield f"line {node.lineno}: sys.path.{node.func.attr} (pyproject's pythonpath has " \
                  "the root already)"


def test_the_shared_helpers_are_imported_one_way() -> None:
    local = _local_names()
    problems = [f"tests/{path.relative_to(TESTS)} {problem}" for path in _suite_files()
                for problem in _bad_imports(path, local)]
    assert not problems, "\n".join(problems)


def test_the_import_rule_catches_each_other_style(tmp_path: Path) -> None:
    """The rule above cannot pass vacuously: each style it forbids is reported."""
    sample = tmp_path / "test_sample.py"
    sample.write_text("import sys\nfrom strategies import machines\nfrom tests.conftest import "
                      "ROOT\nfrom . import paths\nimport machine_texts\nsys.path.insert(0, '.')\n"
                      "from tests.strategies import machines as fine\n"
                      "ROOT = Path(__file__).parent\n", encoding="utf-8")
    found = list(_bad_imports(sample, {"strategies", "machine_texts", "conftest"}))
    assert [problem.split(":")[0] for problem in found] == [
        "line 2", "line 3", "line 4", "line 5", "line 6", "line 8"]
