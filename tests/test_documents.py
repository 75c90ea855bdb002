"""The document pipeline: one bounded reader, strict YAML, one schema translation, shipped files."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from fsm_engine import documents
from fsm_engine.documents import (
    KINDS,
    LineIndex,
    read_document,
    read_source,
    read_yaml_source,
    read_yaml_text,
    schema_validator,
    shipped_file,
    shipped_names,
    size_limit,
    text_source,
)
from fsm_engine.errors import DocumentError, MachineError, ScriptError
from tests.paths import ROOT


def codes_of(exc: DocumentError) -> list[str]:
    return [d.code for d in exc.diagnostics]


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_a_fifo_is_refused_at_once_for_every_kind(kind: str, tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    started = time.monotonic()
    with pytest.raises(DocumentError) as caught:
        read_source(fifo, kind)
    assert time.monotonic() - started < 5  # reading would block forever: no writer
    assert codes_of(caught.value) == ["E001"]
    assert "a FIFO (named pipe), not a regular file" in str(caught.value)
    assert caught.value.kind == kind


@pytest.mark.parametrize(("path", "what"), [("/dev/zero", "a device"), (".", "a directory")])
def test_devices_and_directories_are_refused_without_reading(path: str, what: str) -> None:
    with pytest.raises(DocumentError) as caught:
        read_source(path, "trace")
    assert codes_of(caught.value) == ["E001"]
    assert f"it is {what}, not a regular file" in str(caught.value)


def test_the_error_class_follows_the_kind(tmp_path: Path) -> None:
    missing = tmp_path / "missing"
    with pytest.raises(MachineError) as machine:
        read_source(missing, "machine")
    assert machine.value.kind == "machine"
    for kind in ("wiring", "arena", "robot", "script", "trace"):
        with pytest.raises(ScriptError) as other:
            read_source(missing, kind)
        assert other.value.kind == kind
        assert f"cannot read the {KINDS[kind]}: No such file" in str(other.value)


def test_the_size_limit_is_per_kind_and_settable(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(b"a: 1\n" * 30)
    assert read_source(path, "machine").text.startswith("a: 1")
    with pytest.raises(MachineError, match="E002 the machine file is larger than 100 bytes"):
        read_source(path, "machine", max_bytes=100)
    with size_limit(100), pytest.raises(ScriptError, match="larger than 100 bytes"):
        read_source(path, "script")
    assert read_source(path, "script").kind == "script"  # the block's limit is gone
    assert documents.MAX_BYTES["machine"] >= 4 * 1024 * 1024


def test_text_is_size_checked_as_utf8() -> None:
    with pytest.raises(MachineError, match="E002"):
        text_source("é" * 60, "t", "machine", max_bytes=100)
    assert text_source("\ufeffa: 1", "t", "machine").text == "a: 1"


@pytest.mark.parametrize(("data", "where"), [
    (b"a: 1\nb: \xff\n", (2, 4)),
    (b"a: 1\rb: 2\rc: \xe9\r", (3, 4)),  # CR-only: the lines an editor shows
    (b"a: 1\r\nb: \x80\r\n", (2, 4)),
    ("a: 'x\u2028y'\nb: 'z\u0085'\nc: \udc80".encode("utf-8", "surrogateescape"), (3, 4)),
])
def test_a_bad_byte_is_reported_where_an_editor_shows_it(tmp_path: Path, data: bytes,
                                                         where: tuple[int, int]) -> None:
    path = tmp_path / "bad.csv"
    path.write_bytes(data)
    with pytest.raises(ScriptError) as caught:
        read_source(path, "script")
    (problem,) = caught.value.diagnostics
    assert problem.code == "E003"
    assert (problem.location.line, problem.location.col) == where


def test_line_index_counts_only_editor_line_breaks() -> None:
    text = "a\u2028b\u0085c\rd\r\ne\nf"
    index = LineIndex(text)
    assert index.position(text.index("d")) == (2, 1)
    assert index.position(text.index("e")) == (3, 1)
    assert index.position(text.index("f")) == (4, 1)
    assert index.position(text.index("c")) == (1, 5)


@pytest.mark.parametrize("fast", [True, False])
def test_yaml_positions_are_not_shifted_by_unicode_line_separators(fast: bool) -> None:
    text = "a: 'x\u2028y'\nb: \"p\u0085q\"\nc: [1, oops\r"
    with pytest.raises(MachineError):
        read_yaml_source(text_source(text, "m.yaml", "machine"), fast=fast)
    doc = read_yaml_source(text_source("a: 'x\u2028y'\nb: 'p\u0085q'\rc: 3\n", "m.yaml",
                                       "machine"), fast=fast)
    assert (doc.values[("c",)].line, doc.values[("c",)].col) == (3, 4)
    assert doc.keys[("b",)].line == 2


def test_cr_only_yaml_gets_the_lines_an_editor_shows() -> None:
    with pytest.raises(MachineError) as caught:
        read_yaml_text("a: 1\rb: 2\ra: 3\r", "m.yaml")
    (problem,) = caught.value.diagnostics
    assert (problem.code, problem.location.line, problem.location.col) == ("E005", 3, 1)
    assert "first written at line 1" in (problem.hint or "")


@pytest.mark.parametrize(("text", "line", "message", "hint"), [
    ("a:\n\tb: 1\n", 2, "a tab is not allowed here", "indent with spaces, not tabs"),
    ("states:\n  A: 1\n    B: 2\n  C: 3\n", 3,
     "this line is indented deeper than its siblings on line 2", "indent it by 2 spaces"),
    ("states:\n  A: 1\n  B: 2\n C: 3\nx: 1\n", 4,
     "this line is indented shallower than its siblings on line 3", "indent it by 2 spaces"),
    ("states:\n  A: {x: 1}\n    B: {y: 2}\n", 3,
     "this line is indented deeper than its siblings on line 2", "indent it by 2 spaces"),
    ("states:\n  A:\n    x: 1\n   # note\n   y: 2\n", 5,
     "this line is indented shallower than its siblings on line 3", "indent it by 4 spaces"),
])
def test_common_yaml_mistakes_are_said_in_plain_words(text: str, line: int, message: str,
                                                      hint: str) -> None:
    with pytest.raises(MachineError) as caught:
        read_yaml_text(text, "m.yaml")
    (problem,) = caught.value.diagnostics
    assert problem.code == "E004"
    assert problem.location.line == line
    assert problem.message.startswith(message)
    assert hint in (problem.hint or "")
    written = text.splitlines()[line - 1]
    assert problem.location.col == len(written) - len(written.lstrip(" ")) + 1


def test_other_yaml_syntax_errors_keep_the_parser_words() -> None:
    with pytest.raises(MachineError, match="E004 YAML syntax error: expected ','"):
        read_yaml_text("a: [1\n", "m.yaml")


@pytest.mark.parametrize("kind", ["wiring", "arena", "robot"])
def test_every_yaml_kind_gets_the_loader_schema_words(kind: str, tmp_path: Path) -> None:
    path = tmp_path / f"x.{kind}.yaml"
    path.write_text("format: 1\nfromat: 2\n")
    with pytest.raises(ScriptError) as caught:
        read_document(path, kind)
    assert caught.value.kind == kind
    unknown = [d for d in caught.value.diagnostics if d.code == "E102"]
    assert unknown
    assert str(unknown[0]).startswith(f"{path}:2:1: E102 unknown property 'fromat' in the file")
    assert "did you mean 'format'?" in str(unknown[0])
    assert any(d.code == "E101" for d in caught.value.diagnostics)


def test_each_validator_is_built_once() -> None:
    assert schema_validator("wiring") is schema_validator("wiring")
    assert schema_validator("machine") is not schema_validator("arena")


@pytest.mark.parametrize("relative", [
    "schemas/machine.schema.json", "machines/obstacle_avoider.yaml",
    "machines/scenarios/obstacle_avoider.csv", "arenas/clutter.yaml",
    "robots/obstacle_avoider.yaml",
])
def test_one_lookup_finds_every_shipped_file(relative: str) -> None:
    assert shipped_file(relative).read_bytes()


def test_shipped_names_lists_arenas_and_robots() -> None:
    assert {"clutter", "corridor", "open"} <= set(shipped_names("arenas"))
    assert "obstacle_avoider" in shipped_names("robots")
    with pytest.raises(FileNotFoundError):
        shipped_file("arenas/nowhere.yaml")


def test_no_module_but_the_lookup_uses_importlib_resources() -> None:
    users = [p.relative_to(ROOT).as_posix() for p in (ROOT / "fsm_engine").rglob("*.py")
             if "importlib.resources" in p.read_text(encoding="utf-8")]
    assert users == ["fsm_engine/documents/shipped.py"]


@pytest.mark.parametrize("fast", [True, False])
def test_value_locations_are_value_location_of_each_path(fast: bool) -> None:
    """The loader's one-pass lookup gives what one call per path gives: for written paths,
    missing ones (their nearest written ancestor) and the root, with either reader."""
    source = documents.read_source(ROOT / "machines" / "obstacle_avoider.yaml", "machine")
    doc = documents.read_yaml_source(source, fast=fast)
    paths = [*doc.values, ("transitions", 0, "nothing"), ("no", "such"), ()]
    assert doc.value_locations(paths) == [doc.value_location(p) for p in paths]
    plain = documents.YamlDocument(doc.data, doc.source, dict(doc.values), dict(doc.keys))
    assert plain.value_locations(paths) == doc.value_locations(paths)
