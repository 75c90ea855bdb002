"""fsm_engine.export.page: a machine's docs page — header naming its source and the command that
regenerates it, diagram, tables, interface, findings — and the index of pages."""

from __future__ import annotations

import pytest

from fsm_engine import load_machine
from fsm_engine.errors import Diagnostic, Location, Severity
from fsm_engine.export.dot import render_dot
from fsm_engine.export.graph import from_machine
from fsm_engine.export.page import GENERATED_MARK, MachinePage, build_page, render_index
from fsm_engine.model import Machine
from tests.machine_texts import small_machine
from tests.paths import MACHINES


@pytest.fixture(scope="module")
def robot() -> Machine:
    return load_machine(MACHINES / "obstacle_avoider.yaml")


def test_the_page_names_its_source_and_the_command_that_made_it(robot: Machine) -> None:
    page = build_page(robot, "robot", "machines/obstacle_avoider.yaml",
                      command="fsm-engine docs machines/obstacle_avoider.yaml -o site/")
    first = page.markdown.splitlines()[0]
    assert first == (f"{GENERATED_MARK} from machines/obstacle_avoider.yaml. Do not edit: "
                     "change the YAML and run `fsm-engine docs machines/obstacle_avoider.yaml "
                     "-o site/`. -->")
    assert "\n# obstacle_avoider\n" in page.markdown
    assert "tick 100ms · initial state Start · 6 states · 7 transitions" in page.markdown


def test_without_a_command_the_page_asks_to_regenerate_it(robot: Machine) -> None:
    first = build_page(robot, "robot", "r.yaml").markdown.splitlines()[0]
    assert first.endswith("Do not edit: change the YAML and regenerate this page. -->")
    assert "fsm-engine docs machines/" not in first


def test_the_page_holds_diagram_tables_and_interface(robot: Machine) -> None:
    page = build_page(robot, "robot", "r.yaml")
    markdown = page.markdown
    assert "[![State diagram of obstacle_avoider](robot.svg)](robot.svg)" in markdown
    assert "```mermaid\nstateDiagram-v2\n" in markdown
    for heading in ("## Diagram", "## States and outputs", "## Transitions",
                    "## Inputs, random sources and outputs"):
        assert f"\n{heading}\n" in markdown
    assert "0 → true, 1 → false" in markdown  # the active-low encoding
    assert "Safe outputs (driven when something goes wrong): Left_motor=Stop, " \
        "Right_motor=Stop" in markdown
    assert "## Findings" not in markdown  # no analysis given
    assert page.dot == render_dot(from_machine(robot))
    assert (page.page_name, page.svg_name) == ("robot.md", "robot.svg")


def test_a_simulation_picture_is_shown_under_the_diagram_with_its_title(robot: Machine) -> None:
    """Issue #12: a machine's page shows its simulation picture where there is one."""
    title = "obstacle_avoider in arena clutter, seed 1, 120 s"
    markdown = build_page(robot, "robot", "r.yaml", simulation=title).markdown
    section = markdown.split("\n## Simulation\n\n")[1].split("\n## ")[0]
    assert section.splitlines()[0] == (
        f"[![{title}](robot.simulation.svg)](robot.simulation.svg)")
    assert f"as `fsm-engine simulate` draws it ({title})" in section
    assert markdown.index("## Diagram") < markdown.index("## Simulation") < markdown.index(
        "## States and outputs")
    assert "## Simulation" not in build_page(robot, "robot", "r.yaml").markdown


def test_findings_are_listed_with_line_and_column_only(robot: Machine) -> None:
    finding = Diagnostic("W403", "state X is a dead end", Location("/abs/path/r.yaml", 12, 3),
                         Severity.WARNING, hint="add a transition")
    markdown = build_page(robot, "robot", "r.yaml", [finding]).markdown
    assert "## Findings of `fsm-engine check`" in markdown
    row = next(line for line in markdown.splitlines() if line.startswith("| W403"))
    assert "line 12:3" in row
    assert "/abs/path" not in row
    assert "add a transition" in row
    assert "No findings." in build_page(robot, "robot", "r.yaml", []).markdown


def test_a_final_state_is_explained_under_the_diagram() -> None:
    note = "a final state, where the run ends, has a double border"
    final = small_machine([("A", "B", "Button")], final=("B",))
    assert note in build_page(final, "m", "m.yaml").markdown
    assert note not in build_page(small_machine([("A", "B", "Button")]), "m", "m.yaml").markdown


def test_the_index_links_every_page_in_order_with_its_description() -> None:
    pages = [MachinePage("b", "beta", "the second", "", ""),
             MachinePage("a", "a|b", "", "", "")]
    lines = render_index(pages, command="fsm-engine docs m/*.yaml -o d/").splitlines()
    assert lines[0] == (f"{GENERATED_MARK}. Do not edit: run `fsm-engine docs m/*.yaml -o d/`. "
                        "-->")
    assert lines[-2:] == ["- [beta](b.md): the second", "- [a&#124;b](a.md)"]  # escaped
