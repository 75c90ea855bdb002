"""CLI conveniences (issue #14 item 6) and the CLI defects of issue #9, one test each."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

from fsm_engine.cli import EXIT_CODES, main
from tests.paths import ROOT

ROBOT = str(ROOT / "machines" / "obstacle_avoider.yaml")


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(list(args), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def test_bare_fsm_engine_prints_the_help_and_exits_2() -> None:
    status, out, err = cli()
    assert (status, out) == (2, "")
    assert err.startswith("usage: fsm-engine")
    assert "validate" in err
    assert "exit status:" in err


def test_the_help_epilog_lists_every_exit_status() -> None:
    status, out, _ = cli("--help")
    assert status == 0
    epilog = " ".join(out.split("exit status:")[1].split())
    for code, meaning in EXIT_CODES:
        assert f"{code} {' '.join(meaning.split())}" in epilog


@pytest.mark.parametrize("argv", [["-q", "validate", ROBOT], ["validate", "--quiet", ROBOT],
                                  ["validate", ROBOT, "-q"]])
def test_quiet_drops_the_ok_lines_before_or_after_the_command(argv: list[str]) -> None:
    assert cli(*argv) == (0, "", "")


def test_quiet_keeps_the_problems(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: 1\n")
    status, out, err = cli("-q", "validate", ROBOT, str(bad))
    assert (status, out) == (2, "")
    assert "E101" in err


def test_validate_json_has_one_object_per_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: 1\nname: x\n")
    status, out, _ = cli("validate", ROBOT, str(bad), "--format", "json")
    assert status == 2
    good, broken = json.loads(out)
    assert good == {"file": ROBOT, "valid": True, "machine": "obstacle_avoider", "states": 6,
                    "transitions": 7, "diagnostics": []}
    assert broken["file"] == str(bad)
    assert broken["valid"] is False
    assert {d["code"] for d in broken["diagnostics"]} == {"E101"}
    assert broken["diagnostics"][0]["location"]["file"] == str(bad)


def test_check_json_includes_a_file_that_does_not_load(tmp_path: Path) -> None:
    """Issue #9: `check ok.yaml bad.yaml --format json` left bad.yaml out."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: 1\nname: x\n")
    status, out, err = cli("check", ROBOT, str(bad), "--format", "json")
    assert status == 2
    documents = json.loads(out)
    assert [d["file"] for d in documents] == [ROBOT, str(bad)]
    assert documents[1]["valid"] is False
    assert documents[1]["diagnostics"][0]["code"] == "E101"
    assert "E101" in err  # still on stderr for people


def test_simulate_json_is_the_summary(tmp_path: Path) -> None:
    picture = tmp_path / "p.svg"
    status, out, _ = cli("simulate", "--seconds", "5", "-o", str(picture), "--format", "json")
    assert status == 0
    summary = json.loads(out)
    assert summary["machine"] == "obstacle_avoider"
    assert summary["arena"] == "clutter"
    assert summary["seconds"] == 5
    assert summary["rng"] == "seed 1"
    assert sum(summary["time_in_state_s"].values()) == pytest.approx(5, abs=0.11)
    assert summary["picture"] == str(picture)
    assert "<svg" in picture.read_text()


def test_replay_json(tmp_path: Path) -> None:
    trace = tmp_path / "t.jsonl"
    assert cli("run", ROBOT, "--ticks", "20", "--trace", str(trace))[0] == 0
    status, out, _ = cli("replay", str(trace), "--format", "json")
    assert status == 0
    assert json.loads(out) == {"trace": str(trace), "machine_file": ROBOT, "identical": True,
                               "ticks": 21, "same_file": True, "divergence": None}


def test_simulate_trace_header_says_rng_like_run(tmp_path: Path) -> None:
    """One glossary word: the header's providers key is "rng" for run and simulate alike."""
    run_trace, sim_trace = tmp_path / "r.jsonl", tmp_path / "s.jsonl"
    assert cli("run", ROBOT, "--ticks", "1", "--trace", str(run_trace))[0] == 0
    assert cli("simulate", "--seconds", "1", "-o", str(tmp_path / "p.svg"),
               "--trace", str(sim_trace), "--seed", "4")[0] == 0
    run_header = json.loads(run_trace.read_text().splitlines()[0])
    sim_header = json.loads(sim_trace.read_text().splitlines()[0])
    assert run_header["providers"]["rng"] == "disabled"
    assert sim_header["providers"]["rng"] == "seed:4"
    assert "random" not in sim_header["providers"]


def test_simulate_shows_progress_on_a_terminal(monkeypatch: pytest.MonkeyPatch,
                                               tmp_path: Path) -> None:
    from fsm_engine.cli import simulate

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(simulate, "_PROGRESS_AFTER_S", 0.0)
    err = Terminal()
    status = main(["simulate", "--seconds", "30", "-o", str(tmp_path / "p.svg")],
                  stdout=io.StringIO(), stderr=err)
    assert status == 0
    assert "\rsimulating [" in err.getvalue()
    assert err.getvalue().endswith("\r")  # the line is wiped at the end


def test_the_help_lists_the_shipped_arenas() -> None:
    from fsm_engine.cli.simulate import DEFAULT_ARENA, shipped_arena_names
    from fsm_engine.sim import DEFAULT_ARENA as SIM_DEFAULT
    from fsm_engine.sim import shipped_arenas

    assert shipped_arena_names() == list(shipped_arenas())
    assert DEFAULT_ARENA == SIM_DEFAULT


def test_completion_prints_a_bash_script() -> None:
    pytest.importorskip("shtab", reason="the optional completion extra (in [test])")
    status, out, _ = cli("completion", "bash")
    assert status == 0
    assert "fsm-engine" in out
    assert "--witness-dir" in out


def test_completion_without_shtab_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "shtab", None)
    status, out, err = cli("completion", "zsh")
    assert (status, out) == (2, "")
    assert err == ("shtab: E542 shell completion needs shtab, which is not installed "
                   "(pip install 'robot-fsm-engine[completion]')\n")


@pytest.mark.parametrize("option", [["--policy", "hold-safe"], ["--resume-after", "3"]])
def test_realtime_options_without_realtime_are_refused(option: list[str]) -> None:
    """Issue #9: they were silently ignored."""
    status, out, err = cli("run", ROBOT, "--ticks", "1", *option)
    assert (status, out) == (2, "")
    assert err == (f"{option[0]}: E503 {option[0]} needs --realtime "
                   f"(fsm-engine run --realtime {option[0]} ...)\n")


def test_resume_after_without_hold_safe_is_refused() -> None:
    status, _, err = cli("run", ROBOT, "--realtime", "--ticks", "1", "--resume-after", "3")
    assert status == 2
    assert "--resume-after: E503 --resume-after needs --policy hold-safe" in err


NAMED = """\
format: 1
name: named
tick: 100ms
initial: A
inputs:
  {input}: {{type: bool, default: 0}}
outputs:
  {output}: {{values: [Off, On]}}
states:
  A: {{outputs: {{{output}: Off}}}}
transitions: []
"""


@pytest.mark.parametrize(("input_name", "output_name", "bad"),
                         [("t", "Lamp", "t"), ("Button", "state", "state"),
                          ("Button", "fired", "fired"), ("tick", "Lamp", "tick")])
def test_a_name_the_csv_formats_reserve_is_refused_at_load_time(
        tmp_path: Path, input_name: str, output_name: str, bad: str) -> None:
    """Issue #9: an input `t` made `run --format csv` print `tick,t,state,...,t` and
    `check --witness-dir` write `t,t` scripts that then failed with E514."""
    path = tmp_path / "m.yaml"
    path.write_text(NAMED.format(input=input_name, output=output_name))
    status, out, err = cli("run", str(path), "--format", "csv", "--ticks", "1")
    assert (status, out) == (2, "")
    assert f"E211 '{bad}' cannot be the name of an" in err
    assert "rename it" in err


def test_generated_pages_name_the_command_that_made_them(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue #9: pages always said `fsm-engine docs machines/*.yaml -o docs/machines/`."""
    monkeypatch.chdir(tmp_path)
    Path("robots").mkdir()
    Path("robots/bot.yaml").write_bytes(Path(ROBOT).read_bytes())
    status, _, _ = cli("docs", "robots/bot.yaml", "-o", "site/pages/")
    assert status == 0
    command = "fsm-engine docs robots/bot.yaml -o site/pages"
    page = Path("site/pages/bot.md").read_text()
    assert page.splitlines()[0].endswith(f"run `{command}`. -->")
    assert f"`{command}`" in Path("site/pages/index.md").read_text()
    assert "machines/*.yaml" not in page
    assert cli("docs", "--check", "robots/bot.yaml", "-o", "site/pages")[0] == 0


def test_quiet_docs_writes_without_naming_each_file(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").write_bytes(Path(ROBOT).read_bytes())
    assert cli("docs", "-q", "m.yaml", "-o", "out") == (0, "", "")
    assert sorted(p.name for p in Path("out").iterdir()) == ["index.md", "m.md", "m.svg"]
