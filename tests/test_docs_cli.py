"""docs/cli.md documents every command with its current options and their help text.

The usage blocks are the commands' ``--help`` output (COLUMNS=100); after changing an option,
refresh them with ``python tests/test_docs_cli.py``. The comparison is by option names and
help sentences, so argparse's layout changes between Python versions do not matter.
"""

from __future__ import annotations

import argparse
import io
import os
import re

import pytest

from fsm_engine.cli import build_parser, main
from fsm_engine.cli._console import Console
from tests.paths import ROOT

PAGE = ROOT / "docs" / "cli.md"
BLOCK = re.compile(r"(## `fsm-engine (?P<name>\w+)`\n.*?```text\n)(?P<help>.*?)(```)", re.DOTALL)


def subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser(Console(io.StringIO(), io.StringIO()))
    (action,) = (a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


COMMANDS = subparsers()


def help_text(name: str) -> str:
    """What ``fsm-engine NAME --help`` prints in a 100-column terminal."""
    previous = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"
    try:
        out = io.StringIO()
        main([name, "--help"], stdout=out, stderr=io.StringIO())
    finally:
        if previous is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = previous
    return out.getvalue()


def documented() -> dict[str, str]:
    return {m["name"]: m["help"] for m in BLOCK.finditer(PAGE.read_text(encoding="utf-8"))}


def words(text: str) -> str:
    return " ".join(text.split())


def test_every_command_has_a_section() -> None:
    assert sorted(documented()) == sorted(COMMANDS)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_the_usage_block_shows_every_option_and_its_help(name: str) -> None:
    block = words(documented()[name])
    for action in COMMANDS[name]._actions:
        for option in action.option_strings:
            assert re.search(rf"(^|[\s\[,]){re.escape(option)}\b", block), (name, option)
        if action.help and action.help != argparse.SUPPRESS:
            assert words(action.help % vars(action)) in block, (name, action.help)


if __name__ == "__main__":
    text = PAGE.read_text(encoding="utf-8")
    PAGE.write_text(BLOCK.sub(lambda m: m[1] + help_text(m["name"]) + m[4], text), "utf-8")
    print(f"refreshed {PAGE.relative_to(ROOT)}")
