"""PhyScene's and SceneEval's scene metrics on hand-made rooms with known answers."""

import pytest

from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import Object, Opening, Room, Scene

HALL = Room(((0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (0.0, 2.0)))
# Wall 3 runs down x = 0; a door there opens onto the narrow side of a row of cabinets.
DOOR = Opening("door_0", "door", 3, 0.5, 0.9, 2.1, swing="none")


def _row(gap: float = 0.0):
    """Cabinets 0.4 m deep across the hall at x 1.0–1.4: five 0.4 m wide, or two runs from
    the walls that leave a passage ``gap`` wide in the middle."""
    if not gap:
        return [Object(f"cabinet_{k}", "cabinet", (1.2, 0.0, 0.2 + 0.4 * k), 0.0, (0.4, 0.9, 0.4)) for k in range(5)]
    run = (2.0 - gap) / 2
    return [Object("cabinet_0", "cabinet", (1.2, 0.0, run / 2), 0.0, (0.4, 0.9, run)),
            Object("cabinet_1", "cabinet", (1.2, 0.0, 2.0 - run / 2), 0.0, (0.4, 0.9, run))]


def _metrics(objects, openings=(), room=HALL):
    return compute_metrics(Scene("r", "livingroom", room, tuple(objects), tuple(openings)), manip="none",
                           accuracy=False, suite=("physcene", "sceneeval"))


def test_a_row_of_cabinets_splits_the_walkable_floor_and_the_largest_side_counts():
    m = _metrics(_row(), (DOOR,))
    # The robot's centre keeps 0.15 m from walls and parts: 0.7 × 1.7 m on the door's side,
    # 2.3 × 1.7 m beyond. PhyScene's code would take the first component (the small one, 0.23).
    assert m["physcene_r_walkable"] == pytest.approx(2.3 / 3.0, abs=0.01)
    assert m["physcene_r_walkable_door"] == pytest.approx(0.7 / 3.0, abs=0.01)
    assert m["physcene_r_reach"] == pytest.approx(1.0)  # every cabinet borders both sides
    assert (m["physcene_col_obj"], m["physcene_col_scene"], m["physcene_r_out"]) == (0.0, 0.0, 0.0)
    # A chair on the far side only: the door's side is touched by 5 of the 6 objects.
    chair = Object("chair", "chair", (3.0, 0.0, 1.0), 0.0, (0.45, 0.9, 0.5))
    assert _metrics(_row() + [chair])["physcene_r_reach"] == pytest.approx(5 / 6 * 0.7 / 3.0 + 2.3 / 3.0, abs=0.01)


def test_a_passage_wide_enough_for_one_robot_and_not_the_other():
    # 0.28 m between two cabinets: under PhyScene's 0.3 m robot, over SceneEval's 0.2 m one.
    m = _metrics(_row(gap=0.28))
    assert m["physcene_r_walkable"] < 0.85
    assert m["sceneeval_navigability"] == pytest.approx(1.0)


def test_collisions_and_objects_outside_the_floor():
    a = Object("a", "cabinet", (1.0, 0.0, 1.0), 0.0, (0.6, 0.9, 0.6))
    b = Object("b", "cabinet", (1.4, 0.0, 1.0), 0.0, (0.6, 0.9, 0.6))  # overlaps a
    c = Object("c", "cabinet", (3.0, 0.0, 1.0), 0.0, (0.6, 0.9, 0.6))
    m = _metrics([a, b, c])
    assert (m["physcene_col_obj"], m["physcene_col_scene"]) == (pytest.approx(2 / 3), 1.0)
    # 5% of one footprint through the wall x = 4: out for both; 0.5% only for PhyScene's any-area rule.
    through = Object("d", "cabinet", (4.0 - 0.3 + 0.03, 0.0, 1.0), 0.0, (0.6, 0.9, 0.6))
    grazing = Object("e", "cabinet", (0.3 - 0.003, 0.0, 1.0), 0.0, (0.6, 0.9, 0.6))
    m = _metrics([c, through, grazing])
    assert m["physcene_r_out"] == pytest.approx(2 / 3)
    assert m["sceneeval_out_of_bounds"] == pytest.approx(1 / 3)


def test_an_empty_room_and_the_suites_in_compute_metrics():
    m = _metrics([])
    assert m["physcene_r_walkable"] == 1.0 and m["sceneeval_navigability"] == 1.0
    assert m["physcene_r_reach"] is None and m["sceneeval_out_of_bounds"] is None
    assert m["physcene_r_walkable_door"] is None  # no door
    ours = compute_metrics(Scene("r", "livingroom", HALL, ()), manip="none", accuracy=False)
    assert "physcene_r_walkable" not in ours and "free_space" in ours
    with pytest.raises(Exception, match="unknown metric suite"):
        compute_metrics(Scene("r", "livingroom", HALL, ()), suite="scenebench")
