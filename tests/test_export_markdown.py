"""The tables as Markdown and CSV: the spec's rows, and any text surviving a real parser."""

from __future__ import annotations

import csv
import io
from html.parser import HTMLParser
from pathlib import Path

import markdown
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine import load_machine
from fsm_engine.export.markdown import (
    Table,
    render_csv,
    render_markdown,
    state_table,
    transition_table,
)
from tests.export_tools import labels
from tests.machine_texts import pulse
from tests.paths import MACHINES


class _Cells(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.cells: list[str] = []
        self._open = False

    def handle_starttag(self, tag: str, attrs: object) -> None:
        if tag in ("td", "th"):
            self._open = True
            self.cells.append("")

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th"):
            self._open = False

    def handle_data(self, data: str) -> None:
        if self._open:
            self.cells[-1] += data


def _cells(markdown_text: str) -> list[str]:
    parser = _Cells()
    parser.feed(markdown.markdown(markdown_text, extensions=["tables"]))
    return parser.cells


def test_state_table_is_the_spec_first_table(obstacle_avoider_path: Path) -> None:
    table = state_table(load_machine(obstacle_avoider_path))
    assert table.header[:3] == ("State", "Left_motor", "Right_motor")
    assert table.rows[4][:3] == ("Turn_left", "Reverse", "Forward")
    assert len(table.rows) == 6


def test_transition_table_keeps_file_order(obstacle_avoider_path: Path) -> None:
    table = transition_table(load_machine(obstacle_avoider_path))
    assert table.header == ("From state", "To state", "Rule")
    assert [row[:2] for row in table.rows[3:5]] == [("Move_back", "Turn_left"),
                                                     ("Move_back", "Turn_right")]


@given(st.lists(st.tuples(labels, labels), min_size=1, max_size=4))
def test_markdown_cells_round_trip_through_python_markdown(rows: list[tuple[str, str]]) -> None:
    table = Table(("A", "B"), tuple(rows))
    assert _cells(render_markdown(table)) == ["A", "B", *(cell for row in rows for cell in row)]


@given(st.lists(st.tuples(labels, labels), min_size=1, max_size=4))
def test_csv_round_trips(rows: list[tuple[str, str]]) -> None:
    table = Table(("A", "B"), tuple(rows))
    assert [tuple(r) for r in csv.reader(io.StringIO(render_csv(table)))] == [("A", "B"), *rows]


def test_a_mealy_machine_has_no_output_columns_on_states_and_one_per_output_on_transitions(
        ) -> None:
    machine = pulse()
    assert state_table(machine).header == ("State",)
    table = transition_table(machine)
    assert table.header == ("From state", "To state", "Rule", "Left", "Right")
    assert table.rows == (("Wait", "Drive", "Go", "Fwd", "Fwd"),
                          ("Drive", "Drive", "after 300ms and Go", "Rev", ""),  # Right holds
                          ("Drive", "Wait", "not Go", "Stop", "Stop"))


def test_a_mealy_machine_page_explains_the_edge_labels_and_shows_the_initial_outputs() -> None:
    from fsm_engine.export.page import build_page

    page = build_page(pulse(), "pulse", "machines/pulse.yaml").markdown
    assert "Outputs are set by transitions (Mealy machine)" in page
    assert "a blank cell holds the output's value" in page
    assert "Initial outputs (at tick 0): Left=Stop, Right=Stop" in page
    assert "s1 --> s1 : 1. after 300ms and Go / Left=Rev" in page  # the Mermaid block
    assert "| Drive | Drive | after 300ms and Go | Rev |  |" in page
    moore = build_page(load_machine(MACHINES / "obstacle_avoider.yaml"), "o", "o.yaml").markdown
    assert "Outputs depend on the state only (Moore machine)" in moore
    assert "Initial outputs" not in moore
