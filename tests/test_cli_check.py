"""``fsm-engine check``: exit codes, JSON shape, text lines and witness files."""

from __future__ import annotations

import importlib
import json
from io import StringIO
from pathlib import Path
from typing import Any

import pytest

from fsm_engine import Machine
from fsm_engine.analysis import Report
from fsm_engine.cli import main
from tests.analysis_helpers import HEAD
from tests.paths import MACHINES

# The module, not the function fsm_engine.analysis re-exports under the same name.
explore_module = importlib.import_module("fsm_engine.analysis.explore")

OVERLAP = HEAD.replace("name: m\n", "name: overlap\n") + """states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
  Lost: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: A, to: C, guard: stop}
  - {from: B, to: A, guard: not go}
  - {from: C, to: A, guard: not stop}
  - {from: Lost, to: A, guard: go}
"""


def run(*argv: str) -> tuple[int, str, str]:
    out, err = StringIO(), StringIO()
    status = main(list(argv), stdout=out, stderr=err)
    return status, out.getvalue(), err.getvalue()


def test_obstacle_avoider_json_is_clean(obstacle_avoider_path: Path) -> None:
    """6 reachable states, no dead transition, exclusive guards, deterministic with the RNG
    disabled (the spec's claim; enabled, the draw decides the turn), exit 0."""
    status, out, _ = run("check", str(obstacle_avoider_path), "--format", "json")
    assert status == 0
    report = json.loads(out)
    assert len(report["states"]["reachable"]) == 6
    assert report["states"]["unreachable"] == []
    assert report["transitions"]["dead"] == []
    assert report["deterministic"] == {"rng_disabled": True, "rng_enabled": False}
    assert report["random_decides"] == {"rng_disabled": [], "rng_enabled": ["Move_back"]}
    assert report["overlaps"] == {"rng_disabled": 0, "rng_enabled": 0}
    assert report["exclusive_guards"] is False
    assert {f["code"] for f in report["findings"]} == {"I416"}  # it waits for its sensor
    assert set(report["findings"][0]) >= {"severity", "code", "message", "location", "witness"}


def test_unreachable_and_overlap_exit_1_with_text_lines(tmp_path: Path) -> None:
    path = tmp_path / "overlap.yaml"
    path.write_text(OVERLAP)
    status, out, _ = run("check", str(path))
    assert status == 1
    assert f"{path}:14:3: error E401 state 'Lost' is unreachable" in out
    assert ("warning W415 A -> B [go] and A -> C [stop] overlap (rng enabled) when go=true, "
            "stop=true, 0.1 s in state: the declared order decides, A -> B wins") in out
    assert "--rng disabled --ticks 1" in out
    assert "guards exclusive: no, the declared order decides 1 overlap" in out


def test_witness_dir_files_replay_through_run(tmp_path: Path) -> None:
    """The overlap witness, fed to `fsm-engine run`, ends with the winner firing."""
    path = tmp_path / "overlap.yaml"
    path.write_text(OVERLAP)
    witnesses = tmp_path / "w"
    status, out, _ = run("check", str(path), "--format", "json", "--witness-dir", str(witnesses))
    assert status == 1
    finding = next(f for f in json.loads(out)["findings"] if f["code"] == "W415")
    csv_path = finding["witness"]["file"]
    assert Path(csv_path).read_text() == "t,go,stop\n0,1,1\n"
    status, trace, _ = run("run", str(path), "--inputs", csv_path, "--rng",
                           finding["witness"]["rng"], "--ticks", str(finding["witness"]["ticks"]),
                           "--format", "jsonl")
    assert status == 0
    last = json.loads(trace.splitlines()[-1])
    assert last["state"] == "B"
    assert last["fired"] == {"index": 0, "from": "A", "to": "B", "guard": "go"}


def test_exclusive_guards_make_the_overlap_error_e404_exit_1(tmp_path: Path) -> None:
    path = tmp_path / "overlap.yaml"
    path.write_text(OVERLAP.replace("states:\n", "exclusive_guards: true\nstates:\n", 1)
                    .replace("  - {from: Lost, to: A, guard: go}\n", ""))
    path.write_text(path.read_text().replace("  Lost: {outputs: {Motor: Go}}\n", ""))
    status, out, _ = run("check", str(path))
    assert status == 1
    assert ("error E404 nondeterministic (rng enabled): A -> B [go] and A -> C [stop] both "
            "hold when go=true, stop=true, 0.1 s in state, but the machine declares "
            "exclusive_guards; the declared order picks A -> B") in out
    assert "guards exclusive: no (declared), the declared order decides 1 overlap" in out


def test_strict_turns_warnings_into_exit_1_and_keeps_exit_4(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Warnings alone exit 0, or 1 with --strict; info never fails; a crash stays exit 4."""
    path = tmp_path / "overlap.yaml"
    path.write_text(OVERLAP.replace("  Lost: {outputs: {Motor: Go}}\n", "")
                    .replace("  - {from: Lost, to: A, guard: go}\n", ""))
    assert run("check", str(path))[0] == 0
    assert run("check", str(path), "--strict")[0] == 1
    assert run("check", str(path), "--strict", "--format", "json")[0] == 1
    info_only = tmp_path / "info.yaml"
    info_only.write_text(HEAD + """random:
  r: {values: [0, 1], disabled: 0}
states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: r == 1 and (go or stop)}
  - {from: B, to: A, guard: go}
  - {from: B, to: A, guard: not go}
""")
    status, out, _ = run("check", str(info_only), "--strict", "--rng", "disabled")
    assert " 0 errors, 0 warnings, " in out
    assert " 0 info" not in out
    assert status == 0
    from fsm_engine import analysis

    def broken(machine: Machine, rng: str = "enabled", **options: Any) -> Report:
        raise KeyError("a bug")

    monkeypatch.setattr(analysis, "analyse", broken)
    assert run("check", str(path), "--strict")[0] == 4


def test_rng_disabled_mode_reports_info_and_exits_0(obstacle_avoider_path: Path) -> None:
    status, out, _ = run("check", str(obstacle_avoider_path), "--rng", "disabled")
    assert status == 0
    assert "info I401 state 'Turn_left' is reachable only with the RNG enabled" in out
    assert "--rng sequence:1 --ticks 41" in out


def test_invalid_file_exits_2_and_other_files_are_still_checked(
        tmp_path: Path, obstacle_avoider_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: 1\nname: [\n")
    status, out, err = run("check", str(bad), str(obstacle_avoider_path))
    assert status == 2
    assert str(bad) in err
    assert "Traceback" not in err
    assert "obstacle_avoider (rng enabled): 6 of 6 states reachable" in out


def test_several_files_give_a_json_list(obstacle_avoider_path: Path) -> None:
    status, out, _ = run("check", str(obstacle_avoider_path), str(obstacle_avoider_path),
                         "--format", "json")
    assert status == 0
    assert [r["machine"] for r in json.loads(out)] == ["obstacle_avoider"] * 2


def test_internal_failure_is_exit_4_with_a_message_not_1(
        tmp_path: Path, obstacle_avoider_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A bug inside check (here: analyse raising KeyError) is exit 4; other files still run."""
    from fsm_engine import analysis
    from fsm_engine.analysis import analyse

    def broken(machine: Machine, rng: str = "enabled", **options: Any) -> Report:
        if machine.name == "overlap":
            raise KeyError("mode has no raw value for 'Y'")
        return analyse(machine, rng, **options)  # type: ignore[arg-type]

    # check imports analyse when it runs (not at start-up), so patch it where it is defined.
    monkeypatch.setattr(analysis, "analyse", broken)
    path = tmp_path / "overlap.yaml"
    path.write_text(OVERLAP)
    status, out, err = run("check", str(path), str(obstacle_avoider_path))
    assert status == 4
    assert f"fsm-engine: error: internal error while checking {path}: KeyError:" in err
    assert "Traceback" not in err
    assert "obstacle_avoider (rng enabled): 6 of 6 states reachable" in out


def _ring(states: int) -> str:
    """A ring S0 -> S1 -> ... -> S0 on `go`: every state waits (I416) while go is false."""
    lines = [HEAD.replace("initial: A", "initial: S0"), "states:"]
    lines += [f"  S{i}: {{outputs: {{Motor: Stop}}}}" for i in range(states)]
    lines.append("transitions:")
    lines += [f"  - {{from: S{i}, to: S{(i + 1) % states}, guard: go}}" for i in range(states)]
    return "\n".join(lines) + "\n"


def test_text_shows_the_first_findings_of_a_code_and_counts_the_rest(tmp_path: Path) -> None:
    """25 similar I416: the first 10 in full, one line for the other 15; JSON lists all 25."""
    path = tmp_path / "ring.yaml"
    path.write_text(_ring(25))
    status, out, _ = run("check", str(path))
    assert status == 0
    assert out.count("info I416") == 10
    assert out.count("    witness: ") == 10
    assert f"{path}: 15 more I416 findings not shown (25 in all;" in out
    _, everything, _ = run("check", str(path), "--limit", "0")
    assert everything.count("info I416") == 25
    _, three, _ = run("check", str(path), "--limit", "3")
    assert three.count("info I416") == 3
    _, document, _ = run("check", str(path), "--format", "json")
    findings = [f for f in json.loads(document)["findings"] if f["code"] == "I416"]
    assert len(findings) == 25
    assert all(f["witness"]["cycle_ticks"] == 1 for f in findings)


def test_many_similar_overlaps_are_summarised_like_any_code(tmp_path: Path) -> None:
    """25 states that each prefer the sensor to a time-out: 25 W415, the first 10 in full."""
    path = tmp_path / "ring.yaml"
    path.write_text(_ring(25) + "".join(f"  - {{from: S{i}, to: S0, guard: after 100ms}}\n"
                                        for i in range(25)))
    status, out, _ = run("check", str(path))
    assert status == 0
    assert out.count("warning W415") == 10
    assert f"{path}: 15 more W415 findings not shown (25 in all;" in out
    assert "guards exclusive: no, the declared order decides 25 overlaps" in out
    assert run("check", str(path), "--strict")[0] == 1


def test_limit_must_be_a_whole_number(tmp_path: Path) -> None:
    status, _, err = run("check", "x.yaml", "--limit", "-1")
    assert status == 2
    assert "expected a whole number >= 0" in err


def test_past_an_analysis_limit_is_exit_2_with_a_located_e405(
        tmp_path: Path, obstacle_avoider_path: Path) -> None:
    """The issue's `after 99999999999999999999999s`: a clear error at once; others still run."""
    path = tmp_path / "long.yaml"
    path.write_text(OVERLAP.replace("guard: not go}", "guard: after 99999999999999999999999s}"))
    status, out, err = run("check", str(path), str(obstacle_avoider_path))
    assert status == 2
    assert f"{path}:18:29: E405 state 'B' is too large to check exactly" in err
    assert "Traceback" not in err
    assert "obstacle_avoider (rng enabled)" in out


class _Terminal(StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_goes_to_a_terminal_only_after_a_second(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Progress lines on a TTY once the check has run a second; never on a pipe or file."""
    from fsm_engine.cli import check

    path = tmp_path / "ring.yaml"
    path.write_text(_ring(50))
    monkeypatch.setattr(explore_module, "PROGRESS_EVERY", 10)
    monkeypatch.setattr(check, "PROGRESS_AFTER_S", 0.0)
    terminal = _Terminal()
    assert main(["check", str(path), "--limit", "1"], StringIO(), terminal) == 0
    assert "exploring (rng enabled):" in terminal.getvalue()
    assert terminal.getvalue().endswith("\r\x1b[K")  # the line is erased before the report
    pipe = StringIO()
    assert main(["check", str(path), "--limit", "1"], StringIO(), pipe) == 0
    assert pipe.getvalue() == ""
    monkeypatch.setattr(check, "PROGRESS_AFTER_S", 3600.0)
    quick = _Terminal()
    assert main(["check", str(path), "--limit", "1"], StringIO(), quick) == 0
    assert quick.getvalue() == ""


class _ClosedPipe(StringIO):
    """A stdout whose reader has gone away, as `fsm-engine check ... | head` leaves it."""

    def write(self, text: str) -> int:
        raise BrokenPipeError(32, "Broken pipe")


def test_a_closed_stdout_is_not_an_internal_error() -> None:
    err = StringIO()
    status = main(["check", str(MACHINES / "obstacle_avoider.yaml")], stdout=_ClosedPipe(),
                  stderr=err)
    assert status == 0
    assert "internal error" not in err.getvalue()
