"""fsm_engine.sim.summary: what a run amounts to, added up by hand on a run written out tick by
tick — each period counts for the state that drove it."""

from __future__ import annotations

import math

import pytest

from fsm_engine.sim.summary import STUCK_WINDOW_MS, format_summary, summarize
from tests.sim_runs import hand_run, still_run


def test_time_in_state_counts_each_period_for_the_state_that_drove_it() -> None:
    summary = summarize(hand_run())
    assert dict(summary.time_in_state) == pytest.approx({
        "Start": 0.2, "Move_forward": 0.2, "Move_back": 0.1, "Obstacle": 0.2,
        "Turn_left": 0.0, "Turn_right": 0.0})
    assert list(summary.time_in_state) == ["Start", "Move_forward", "Move_back", "Obstacle",
                                           "Turn_left", "Turn_right"]  # declared order
    assert summary.seconds == pytest.approx(0.7)
    assert summary.share("Start") == pytest.approx(0.2 / 0.7)
    assert summary.share("Nope") == 0.0


def test_distance_collisions_contact_and_encounters() -> None:
    summary = summarize(hand_run())
    assert summary.distance == pytest.approx(0.3)
    assert summary.collisions == 1  # two ticks in contact are one episode
    assert summary.contact_seconds == pytest.approx(0.2)
    assert summary.encounters == 1
    assert summary.stuck_seconds == 0.0  # shorter than the stuck window


def test_standing_still_for_the_window_counts_as_stuck() -> None:
    window = STUCK_WINDOW_MS // 100  # ticks of the obstacle avoider's 100 ms
    assert summarize(still_run(window - 1)).stuck_seconds == 0.0
    assert summarize(still_run(window)).stuck_seconds == pytest.approx(window / 10)
    assert summarize(still_run(window + 10)).stuck_seconds == pytest.approx(window / 10 + 1)


def test_an_empty_run_shares_nothing() -> None:
    summary = summarize(still_run(0))
    assert summary.seconds == 0.0
    assert summary.share("Start") == 0.0
    assert not math.isnan(summary.distance)


def test_the_printed_summary_lines_up_every_number() -> None:
    run = hand_run()
    lines = format_summary(run, summarize(run)).splitlines()
    assert lines[0] == "obstacle_avoider in arena small, 0.7 s, seed 1"
    assert lines[1] == "  distance travelled   0.30 m"
    assert lines[3] == "    Start            0.2 s   28.6 %"
    assert lines[-3:] == ["  collisions           1 (0.2 s in contact)",
                          "  time stuck           0.0 s (>= 5 s within 0.1 m)",
                          "  obstacle encounters  1"]
    assert format_summary(still_run(1), summarize(still_run(1))).splitlines()[0] == \
        "obstacle_avoider in arena small, 0.1 s"
