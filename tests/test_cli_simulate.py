"""``fsm-engine simulate``: picture, summary, trace and clear errors."""

from __future__ import annotations

import json
import struct
import sys
from io import StringIO
from pathlib import Path

import pytest

from fsm_engine.cli import main
from tests.paths import ROOT


def _run(*argv: str) -> tuple[int, str, str]:
    out, err = StringIO(), StringIO()
    status = main(["simulate", *argv], stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def test_no_arguments_writes_simulation_svg_and_prints_a_summary(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    status, out, err = _run()
    assert (status, err) == (0, "")
    assert (tmp_path / "simulation.svg").read_text(encoding="utf-8").startswith("<svg")
    for words in ("obstacle_avoider in arena clutter, 120 s, seed 1", "distance travelled",
                  "Move_forward", "collisions", "time stuck", "obstacle encounters"):
        assert words in out
    # The picture in the README and docs is exactly what this command draws today.
    committed = ROOT / "docs" / "machines" / "obstacle_avoider.simulation.svg"
    assert (tmp_path / "simulation.svg").read_bytes() == committed.read_bytes()


def test_the_sonar_avoider_simulates_with_its_shipped_robot(tmp_path: Path) -> None:
    """``fsm-engine simulate machines/sonar_avoider.yaml`` finds robots/sonar_avoider.yaml by
    the machine's name; its picture is the one docs/simulation.md shows."""
    picture = tmp_path / "sonar.svg"
    status, out, err = _run(str(ROOT / "machines" / "sonar_avoider.yaml"), "-o", str(picture))
    assert (status, err) == (0, "")
    for words in ("sonar_avoider in arena clutter, 120 s, seed 1", "Slow_down",
                  "obstacle encounters  19"):
        assert words in out
    committed = ROOT / "docs" / "machines" / "sonar_avoider.simulation.svg"
    assert picture.read_bytes() == committed.read_bytes()


def test_every_machine_that_simulates_has_its_picture_on_its_page(tmp_path: Path) -> None:
    """Issue #12: each shipped machine that `simulate` can drive (a robot is shipped for it)
    has docs/machines/<name>.simulation.svg, exactly what `fsm-engine simulate
    machines/<name>.yaml` draws today, and its page shows it; the others have none."""
    pages = ROOT / "docs" / "machines"
    pictures = {path.name.removesuffix(".simulation.svg")
                for path in pages.glob("*.simulation.svg")}
    drawn = set()
    for machine in sorted((ROOT / "machines").glob("*.yaml")):
        picture = tmp_path / f"{machine.stem}.svg"
        status, _, err = _run(str(machine), "-o", str(picture))
        if status != 0:
            assert "E604 no simulated robot is shipped" in err
            continue
        drawn.add(machine.stem)
        committed = pages / f"{machine.stem}.simulation.svg"
        assert picture.read_bytes() == committed.read_bytes(), machine.stem
        page = (pages / f"{machine.stem}.md").read_text(encoding="utf-8")
        assert f"]({machine.stem}.simulation.svg)" in page
    assert pictures == drawn
    assert drawn == {"obstacle_avoider", "escape_avoider", "mealy_avoider", "sonar_avoider"}


def test_options_choose_arena_length_seed_output_and_trace(tmp_path: Path) -> None:
    picture, trace = tmp_path / "c.svg", tmp_path / "t.jsonl"
    status, out, _ = _run("--arena", "corridor", "--seconds", "10", "--rng", "sequence:1,0",
                          "-o", str(picture), "--trace", str(trace))
    assert status == 0
    assert "arena corridor, 10 s, rng sequence:1,0" in out
    assert picture.exists()
    lines = [json.loads(line) for line in trace.read_text(encoding="utf-8").splitlines()]
    assert lines[0]["type"] == "header"
    assert [r["tick"] for r in lines if r["type"] == "tick"] == list(range(101))


def test_an_unknown_arena_exits_2_with_the_shipped_names(tmp_path: Path) -> None:
    status, _, err = _run("--arena", "kitchen", "-o", str(tmp_path / "x.svg"))
    assert status == 2
    assert "no shipped arena called 'kitchen'" in err
    assert "clutter" in err


def test_a_broken_arena_file_exits_2_naming_file_line_and_column(tmp_path: Path) -> None:
    arena = tmp_path / "bad.yaml"
    arena.write_text("format: 1\nname: x\nsize: {width: 2}\nstart: {x: 1, y: 1}\n",
                     encoding="utf-8")
    status, _, err = _run("--arena", str(arena), "-o", str(tmp_path / "x.svg"))
    assert status == 2
    assert f"{arena}:3:7:" in err
    assert "height" in err
    assert "Traceback" not in err


def test_a_machine_without_a_robot_file_exits_2_saying_to_pass_one(tmp_path: Path) -> None:
    machine = tmp_path / "m.yaml"
    machine.write_text(
        "format: 1\nname: blinker\ntick: 100ms\ninitial: A\n"
        "outputs: {Led: {values: [Off, On]}}\n"
        "states: {A: {outputs: {Led: Off}}}\ntransitions: []\n", encoding="utf-8")
    status, _, err = _run(str(machine), "-o", str(tmp_path / "x.svg"))
    assert status == 2
    assert "no simulated robot is shipped for machine 'blinker'" in err
    assert "--robot" in err


def test_an_output_that_is_neither_svg_nor_png_exits_2(tmp_path: Path) -> None:
    status, _, err = _run("-o", str(tmp_path / "x.jpg"))
    assert status == 2
    assert "end the name in .svg or .png" in err


def test_png_output_is_a_real_picture(tmp_path: Path) -> None:
    """With the [png] extra (in [test]), -o x.png writes a PNG image of a sensible size."""
    picture = tmp_path / "x.png"
    status, _, err = _run("--seconds", "5", "-o", str(picture))
    assert (status, err) == (0, "")
    data = picture.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert width >= 600
    assert height >= 400


def test_png_without_matplotlib_says_what_to_install(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import fails as if not installed
    status, _, err = _run("--seconds", "1", "-o", str(tmp_path / "x.png"))
    assert status == 2
    assert "pip install 'robot-fsm-engine[png]'" in err
    assert not (tmp_path / "x.png").exists()
