"""The code registry: every code unique, registered, used, and documented with an example.

docs/errors.md has one ``## CODE`` section per registered code. A section's example is its
``File `name`:`` blocks (written to a fresh directory beside the page's shared files) and its
``console`` block: ``$`` lines are run in order (``fsm-engine`` in-process, anything else by
bash), and every other line of the block must appear as a line of what the commands printed.
"""

from __future__ import annotations

import ast
import io
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from fsm_engine import codes, wiring
from fsm_engine.cli import main
from tests.paths import ROOT

PAGE = ROOT / "docs" / "errors.md"
PACKAGE = ROOT / "fsm_engine"
CODE = re.compile(r"[EWI][0-9]{3}")
_FILE = re.compile(r"^File `([^`]+)`:$")
_WITHOUT = re.compile(r"<!-- example: without (\w+) -->")  # an optional module hidden


@dataclass
class Example:
    """One documented code: the files its example writes, its commands and expected lines."""

    code: str
    files: dict[str, str] = field(default_factory=dict)
    commands: list[str] = field(default_factory=list)
    expected: list[str] = field(default_factory=list)
    without: list[str] = field(default_factory=list)


def _blocks(lines: list[str]) -> list[tuple[str | None, str, str]]:
    """(file name or None, fence language, text) of every fenced block, in order."""
    found: list[tuple[str | None, str, str]] = []
    name: str | None = None
    i = 0
    while i < len(lines):
        line = lines[i]
        match = _FILE.match(line)
        if match:
            name = match[1]
        elif line.startswith("```"):
            language = line[3:].strip()
            end = lines.index("```", i + 1)
            found.append((name, language, "".join(f"{t}\n" for t in lines[i + 1 : end])))
            name, i = None, end
        i += 1
    return found


def parse_page(text: str) -> tuple[dict[str, str], dict[str, Example]]:
    """The page's shared files and its examples by code."""
    sections = re.split(r"^## ", text, flags=re.M)
    shared: dict[str, str] = {}
    examples: dict[str, Example] = {}
    for block_name, _, body in _blocks(sections[0].splitlines()):
        if block_name is not None:
            shared[block_name] = body
    for section in sections[1:]:
        heading, _, rest = section.partition("\n")
        if not CODE.fullmatch(heading.strip()):
            continue
        example = Example(heading.strip(), without=_WITHOUT.findall(rest))
        for block_name, language, body in _blocks(rest.splitlines()):
            if block_name is not None:
                example.files[block_name] = body
            elif language == "console":
                for line in body.splitlines():
                    if line.startswith("$ "):
                        example.commands.append(line[2:])
                    elif line.strip():
                        example.expected.append(line)
        examples[example.code] = example
    return shared, examples


SHARED, EXAMPLES = parse_page(PAGE.read_text(encoding="utf-8"))


def run_example(example: Example, where: Path) -> str:
    """Write the example's files under ``where``, run its commands there, return the output."""
    for name, body in {**SHARED, **example.files}.items():
        target = where / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(body, encoding="utf-8")
    (where / "machines").symlink_to(ROOT / "machines")
    printed = []
    for command in example.commands:
        if command.startswith("fsm-engine "):
            out, err = io.StringIO(), io.StringIO()
            main(shlex.split(command)[1:], out, err)
            printed += [out.getvalue(), err.getvalue()]
        else:
            done = subprocess.run(["bash", "-c", command], cwd=where, capture_output=True,
                                  text=True, timeout=60, check=True)
            printed.append(done.stdout)
    return "".join(printed)


def _package_sources() -> list[Path]:
    return [p for p in sorted(PACKAGE.rglob("*.py")) if p.name != "codes.py"
            or p.parent != PACKAGE]


def _code_names_used(path: Path) -> set[str]:
    """Registry constants a module imports from :mod:`fsm_engine.codes` or reads off it."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and (node.module or "").endswith("codes"):
            names.update(alias.name for alias in node.names if CODE.fullmatch(alias.name))
        elif (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
              and node.value.id == "codes" and CODE.fullmatch(node.attr)):
            names.add(node.attr)
    return names


def test_every_code_is_registered_once_under_its_own_name() -> None:
    tree = ast.parse((PACKAGE / "codes.py").read_text(encoding="utf-8"))
    written = [node.value.args[0].value for node in ast.walk(tree)
               if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
               and isinstance(node.value.args[0], ast.Constant)]
    assert len(written) == len(set(written)), "a code is registered twice"
    assert sorted(written) == sorted(codes.REGISTRY)
    for code, info in codes.REGISTRY.items():
        assert getattr(codes, code) == code == info.code
        assert info.severity.value[0].upper() == code[0]
        assert info.summary
        assert info.anchor == f"errors.md#{code.lower()}"


def test_registering_a_code_twice_is_refused() -> None:
    with pytest.raises(ValueError, match="registered twice"):
        codes._code("E201", "again")


def test_no_module_writes_a_code_as_a_literal() -> None:
    """The issue's check, ``grep -rnE '"[EWI][0-9]{3}"' fsm_engine``, finds only the registry."""
    literal = re.compile(r"""["'][EWI][0-9]{3}["']""")
    found = [f"{path.relative_to(ROOT)}:{number}: {line.strip()}"
             for path in _package_sources()
             for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
             if literal.search(line)]
    assert found == []


def test_every_code_used_is_registered_and_every_registered_code_is_used() -> None:
    used: set[str] = set()
    for path in _package_sources():
        used |= _code_names_used(path)
    assert sorted(used - set(codes.REGISTRY)) == []
    assert sorted(set(codes.REGISTRY) - used) == []


def test_every_registered_code_has_a_section_in_docs_errors_md() -> None:
    assert sorted(EXAMPLES) == sorted(codes.REGISTRY)
    for example in EXAMPLES.values():
        assert example.commands, f"{example.code} has no example command"
        assert example.expected, f"{example.code}'s example shows no output to compare with"


def check_example(code: str, where: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run ``code``'s example in ``where`` and check that it prints what the page shows."""
    example = EXAMPLES[code]
    with monkeypatch.context() as patch:
        patch.chdir(where)
        patch.setenv("GPIOZERO_PIN_FACTORY", "mock")
        for module in example.without:
            patch.setitem(sys.modules, module, None)
        # The wiring caches gpiozero's header (or its absence) for the process: an example
        # run without gpiozero must not leave "no gpiozero" to the examples after it.
        wiring._board_info.cache_clear()
        try:
            printed = run_example(example, where)
        finally:
            wiring._board_info.cache_clear()
    assert re.search(rf"\b{code}\b", printed), printed
    lines = [line.rstrip() for line in printed.splitlines()]
    for line in example.expected:
        assert line in lines, f"docs/errors.md shows {line!r}; the command printed:\n{printed}"


@pytest.mark.parametrize("code", sorted(EXAMPLES))
def test_the_documented_example_reports_its_code(code: str, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    check_example(code, tmp_path, monkeypatch)


def test_an_example_without_gpiozero_does_not_change_the_next_one(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``pytest -k E61`` ran E610 (gpiozero hidden) before E614, which then found no gpiozero
    cached and reported E611 when the pins were opened instead of E614 at the pin."""
    assert EXAMPLES["E610"].without == ["gpiozero"]
    for code in ("E610", "E614", "E610"):
        where = tmp_path / f"{code}-{len(list(tmp_path.iterdir()))}"
        where.mkdir()
        check_example(code, where, monkeypatch)
