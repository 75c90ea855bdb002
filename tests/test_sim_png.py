"""fsm_engine.sim.png: the scene as a PNG through matplotlib (an optional extra): real image
bytes, written whole or not at all, and a clear error without matplotlib; the arena's lines
drawn."""

from __future__ import annotations

import dataclasses
import struct
import sys
from pathlib import Path

import pytest

from fsm_engine.codes import E504
from fsm_engine.errors import FsmError
from fsm_engine.output import OutputError
from fsm_engine.sim.png import PngUnavailableError, render_png, write_png
from fsm_engine.sim.scene import Scene, build_scene
from fsm_engine.sim.summary import summarize
from fsm_engine.sim.world import Line
from tests.sim_runs import hand_run

SIGNATURE = b"\x89PNG\r\n\x1a\n"


def scene() -> Scene:
    run = hand_run()
    return build_scene(run, summarize(run))


def test_the_png_is_an_image_wider_than_tall_for_a_wide_arena() -> None:
    data = render_png(scene())
    assert data.startswith(SIGNATURE)
    width, height = struct.unpack(">II", data[16:24])  # the IHDR chunk
    assert width > height > 100


def test_write_png_writes_the_file(tmp_path: Path) -> None:
    target = tmp_path / "run.png"
    write_png(scene(), target)
    assert target.read_bytes().startswith(SIGNATURE)


def test_a_png_into_a_missing_directory_is_e504(tmp_path: Path) -> None:
    with pytest.raises(OutputError) as caught:
        write_png(scene(), tmp_path / "no" / "run.png")
    assert caught.value.diagnostics[0].code == E504


def test_without_matplotlib_the_error_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now fails
    with pytest.raises(PngUnavailableError, match=r"pip install 'robot-fsm-engine\[png\]'") \
            as caught:
        render_png(scene())
    assert isinstance(caught.value, FsmError)


def test_the_arena_lines_are_drawn() -> None:
    lined = dataclasses.replace(scene(), lines=(Line(((0.2, 0.2), (1.0, 0.2)), 0.05),))
    with_line = render_png(lined)
    assert with_line.startswith(SIGNATURE)
    assert with_line != render_png(scene())  # the same picture, but for the tape
