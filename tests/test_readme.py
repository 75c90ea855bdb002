"""The README's examples work as shown."""

from __future__ import annotations

import contextlib
import io
import re

import pytest

from tests.paths import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")


def blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.DOTALL)


def quick_start_commands() -> list[str]:
    section = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return [block.strip() for block in re.findall(r"```sh\n(.*?)```", section, flags=re.DOTALL)]


def test_the_quick_start_is_two_commands_main_job_then_tests() -> None:
    main_job, tests = quick_start_commands()
    assert "\n" not in main_job
    assert "\n" not in tests
    assert main_job.endswith("fsm-engine simulate")
    assert tests.endswith("python -m pytest")


def test_ci_runs_the_quick_start_commands_as_written() -> None:
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    for command in quick_start_commands():
        assert command in ci


@pytest.mark.parametrize("code", blocks("python"))
def test_python_examples_print_what_they_say(code: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})  # noqa: S102 - our own README, not user text
    expected = [line[2:] for line in code.splitlines() if line.startswith("# ")]
    assert out.getvalue().splitlines() == expected
