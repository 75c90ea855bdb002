"""fsm_engine.sim.scene: a run as the neutral picture both renderers draw — strokes per state,
spots where it stood still, collisions, colours, legend — worked out by hand."""

from __future__ import annotations

from fsm_engine.sim.scene import PALETTE, Scene, build_scene
from fsm_engine.sim.summary import summarize
from fsm_engine.sim.world import Pose
from tests.sim_runs import hand_run

GREY = "#9a9a9a"


def scene_of_hand_run() -> Scene:
    run = hand_run()
    return build_scene(run, summarize(run))


def test_the_idle_initial_state_is_grey_and_the_others_take_the_palette_in_order() -> None:
    colours = {entry.state: entry.colour for entry in scene_of_hand_run().legend}
    assert colours == {"Start": GREY, "Move_forward": PALETTE[0], "Move_back": PALETTE[1],
                       "Obstacle": PALETTE[2], "Turn_left": PALETTE[3],
                       "Turn_right": PALETTE[4]}


def test_strokes_follow_the_path_driven_in_each_state() -> None:
    scene = scene_of_hand_run()
    assert [(s.state, s.colour, s.points) for s in scene.strokes] == [
        ("Move_forward", PALETTE[0], ((1.0, 1.0), (1.1, 1.0), (1.2, 1.0))),
        ("Move_back", PALETTE[1], ((1.2, 1.0), (1.1, 1.0)))]


def test_standing_still_is_one_spot_per_stay_not_one_per_tick() -> None:
    spots = scene_of_hand_run().spots
    assert [(s.state, s.points) for s in spots] == [("Start", ((1.0, 1.0),)),
                                                   ("Obstacle", ((1.2, 1.0),))]


def test_a_collision_is_marked_where_the_contact_began_once() -> None:
    assert scene_of_hand_run().collisions == ((1.3, 1.0),)


def test_title_subtitle_markers_and_legend_shares() -> None:
    scene = scene_of_hand_run()
    assert scene.title == "obstacle_avoider in arena small, seed 1, 0.7 s"
    assert scene.subtitle == "0.3 m driven, 1 collisions, 1 obstacles seen, 0 s stuck"
    assert (scene.width, scene.height, scene.robot_radius) == (3.0, 2.0, 0.1)
    assert scene.start == Pose(1.0, 1.0, 0.0)
    assert scene.end == Pose(1.1, 1.0, 0.0)
    assert len(scene.obstacles) == 2
    shares = {entry.state: round(entry.share, 3) for entry in scene.legend}
    assert shares["Move_back"] == round(0.1 / 0.7, 3)


def test_the_palette_has_ten_distinct_colours_none_of_them_the_idle_grey() -> None:
    assert len(PALETTE) == 10
    assert len(set(PALETTE)) == 10
    assert GREY not in PALETTE
