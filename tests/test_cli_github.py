"""``--format github`` for validate and check: GitHub Actions annotations on stdout."""

from __future__ import annotations

import io
from pathlib import Path

from fsm_engine.cli import main
from fsm_engine.cli._github import github_annotation
from fsm_engine.errors import Location, Severity
from tests.paths import ROOT

BROKEN = "format: 1\nname: broken\ntick: 100ms\ninitial: Nowhere\nstates: {}\n"
UNREACHABLE = """\
format: 1
name: lamp
tick: 100ms
initial: Dark
outputs:
  Lamp: {values: [Off, On]}
states:
  Dark: {outputs: {Lamp: Off}}
  Lit: {outputs: {Lamp: On}}
transitions: []
"""


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(args), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def test_validate_prints_one_error_annotation_per_problem(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN, encoding="utf-8")
    status, out, err = cli("validate", "--format", "github", str(path))
    assert (status, err) == (2, "")
    assert out.splitlines() == [
        f"::error file={path},line=1,col=1::E101 the file is missing the required property "
        "'transitions'",
        f"::error file={path},line=4,col=10::E201 unknown state 'Nowhere'",
        f"::error file={path},line=5,col=9::E106 states must not be empty",
    ]


def test_validate_github_of_a_good_file_prints_no_annotation() -> None:
    status, out, _ = cli("validate", "--format", "github",
                         str(ROOT / "machines/obstacle_avoider.yaml"))
    assert status == 0
    assert "::" not in out


def test_a_missing_file_is_an_annotation_too(tmp_path: Path) -> None:
    status, out, _ = cli("validate", "--format", "github", str(tmp_path / "gone.yaml"))
    assert status == 2
    assert out.startswith(f"::error file={tmp_path / 'gone.yaml'}")


def test_check_prints_findings_with_their_severity(tmp_path: Path) -> None:
    path = tmp_path / "lamp.yaml"
    path.write_text(UNREACHABLE, encoding="utf-8")
    status, out, _ = cli("check", "--format", "github", str(path))
    assert status == 1  # an unreachable state is an error finding
    annotations = [line for line in out.splitlines() if line.startswith("::")]
    assert any(line.startswith(f"::error file={path},line=9,col=3::E")
               and "'Lit'" in line for line in annotations), annotations
    assert out.splitlines()[-1] == f"{path}: {len(annotations)} findings"


def test_check_names_the_witness_file_only_when_one_is_written(tmp_path: Path) -> None:
    robot = str(ROOT / "machines/obstacle_avoider.yaml")
    _, without, _ = cli("check", "--format", "github", robot)
    notices = [line for line in without.splitlines() if line.startswith("::notice ")]
    assert len(notices) == 3  # I416: it waits for its sensor in three states
    assert "witness" not in without
    _, written, _ = cli("check", "--format", "github", "--witness-dir", str(tmp_path), robot)
    assert written.count("; witness: fsm-engine run ") == 3
    assert all(str(tmp_path) in line for line in written.splitlines() if "witness" in line)


def test_property_and_message_characters_are_escaped() -> None:
    line = github_annotation(Severity.WARNING, Location("a,b:c%.yaml", 3, 4), "W401",
                             "50% done\nnext line")
    assert line == "::warning file=a%2Cb%3Ac%25.yaml,line=3,col=4::W401 50%25 done%0Anext line"


def test_info_is_a_notice_and_a_location_without_a_line_has_only_the_file() -> None:
    assert github_annotation(Severity.INFO, Location("m.yaml"), "I401", "x") == (
        "::notice file=m.yaml::I401 x")
