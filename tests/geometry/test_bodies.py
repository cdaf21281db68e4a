"""Free space and reach for the three bodies on hand-made rooms: a gap narrower than the
wheelchair's 0.8 m passage splits the room for it and not for the adult, a corridor without
room to turn is no free space for the wheelchair, a high shelf blocks the adult and not the
child, low drawers are out of the wheelchair's reach and a wardrobe's handles out of the
child's, a niche the adult fits in sideways is too narrow for the wheelchair, and the
adult's numbers are the paper's."""

import json

import numpy as np
import pytest

from haisor_bench.errors import InputError
from haisor_bench.geometry import ADULT, BODIES, Layout, SceneGeometry, body_named, kinematic_trials
from haisor_bench.metrics import compute_metrics
from tests.conftest import make_scene

ROOM = [(0.0, 0.0), (6.0, 0.0), (6.0, 4.0), (0.0, 4.0)]


def barrier(gap: float):
    """A 0.4 m thick barrier across the room at x = 3 with a ``gap`` in it, centred at z = 2."""
    low, high = 2.0 - gap / 2, 2.0 + gap / 2
    return make_scene(ROOM, [("cabinet", None, (3.0, low / 2), 0.0, (0.4, 1.0, low)),
                             ("cabinet", None, (3.0, (4.0 + high) / 2), 0.0, (0.4, 1.0, 4.0 - high))])


def geometry(scene, body, sampling="center"):
    from haisor_bench.assets import AssetLibrary

    return SceneGeometry.from_scene(scene, AssetLibrary.bundled().parts, sampling, 0, body=BODIES[body])


def sides_connected(geo) -> bool:
    """Whether the free region (largest component) has cells on both sides of the barrier."""
    from scipy import ndimage

    valid = geo.valid_cells()[0]
    labels, _ = ndimage.label(valid, structure=np.ones((3, 3), int))
    largest = np.argmax(np.bincount(labels.ravel())[1:]) + 1
    xs = geo.grid.points[0, ..., 0][labels == largest]
    return xs.min() < 2.5 and xs.max() > 3.5


def test_a_gap_narrower_than_the_wheelchairs_passage_blocks_it_and_not_the_adult():
    narrow = barrier(0.70)
    adult, wheelchair, child = (geometry(narrow, b) for b in ("adult", "wheelchair", "child"))
    assert sides_connected(adult) and sides_connected(child) and not sides_connected(wheelchair)
    # The wheelchair keeps one side: at most half of what it has in the empty room.
    assert wheelchair.free_area < 0.5 * geometry(make_scene(ROOM, []), "wheelchair").free_area
    wide = geometry(barrier(1.00), "wheelchair")
    assert sides_connected(wide) and wide.free_area > 1.8 * wheelchair.free_area


def test_a_corridor_without_room_to_turn_is_no_free_space_for_the_wheelchair():
    corridor = make_scene([(0.0, 0.0), (6.0, 0.0), (6.0, 0.9), (0.0, 0.9)], [])
    assert geometry(corridor, "adult").free_space > 0.3
    assert geometry(corridor, "wheelchair").free_space == 0.0
    square = make_scene([(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)], [])
    assert geometry(square, "wheelchair").free_space > 0.2  # a 1.5 m circle fits in a 2 m room


def test_an_empty_room_by_hand():
    """6 × 4 m, the cell centres of 30 × 30 cells of 0.2 × 0.133 m: a cell counts where the
    footprint centred there stays inside the floor. Adult: 0.375 × 0.275 m half-axes, 26 × 26
    cells square on and 28 × 24 turned, 724 in all; wheelchair: a 0.4 m radius, 26 × 24 = 624,
    and its 1.5 m circle fits; child: 0.225 × 0.165 m, 28 × 28 = 784."""
    room = make_scene(ROOM, [])
    cell = 24.0 / 900
    for body, cells in (("adult", 724), ("wheelchair", 624), ("child", 784)):
        assert geometry(room, body).free_area == pytest.approx(cells * cell), body


def test_a_high_shelf_blocks_the_adult_and_not_the_child():
    # A shelf across the room, its bottom 1.5 m above the floor: under the adult's 1.80 m, over the child's 1.25 m.
    shelf = make_scene(ROOM, [("shelf", None, (3.0, 2.0), 0.0, (0.4, 0.3, 4.0), 1.5)])
    assert not sides_connected(geometry(shelf, "adult")) and sides_connected(geometry(shelf, "child"))


def test_the_adult_is_the_papers_ellipse_and_the_default():
    assert (ADULT.width, ADULT.depth, ADULT.height, ADULT.turning_diameter) == (0.75, 0.55, 1.80, None)
    scene = barrier(0.7)
    from haisor_bench.assets import AssetLibrary

    default = SceneGeometry.from_scene(scene, AssetLibrary.bundled().parts, "random")
    assert default.free_area == SceneGeometry.from_scene(scene, AssetLibrary.bundled().parts, "random",
                                                         body=ADULT).free_area
    assert compute_metrics(scene, manip="none", accuracy=False)["free_space"] == default.free_space
    moved = default.copy()
    moved.move(0, 0.0, -0.3)
    assert moved.free_area != default.free_area  # the body's stamps follow the moves


def test_bodies_by_name_and_bad_names():
    assert body_named("wheelchair").turning_diameter == 1.5
    with pytest.raises(InputError, match="unknown body 'giant' \\(one of adult, wheelchair, child\\)"):
        body_named("giant")


def trials(objects, body):
    from haisor_bench.assets import AssetLibrary

    layout = Layout(make_scene(ROOM, objects), AssetLibrary.bundled().parts)
    return [(round(t.p, 3), t.reason) for t in kinematic_trials(layout, body=BODIES[body])]


def test_handles_outside_a_bodys_reach_score_zero():
    # nightstand-03's drawers: handles 0.15, 0.33 and 0.51 m high; the wheelchair reaches 0.38–1.22 m.
    nightstand = [("nightstand", "nightstand-03", (3.0, 0.3), 0.0, (0.42, 0.62, 0.44))]
    out_of_reach = (0.0, "the handle is out of the wheelchair's reach")
    assert trials(nightstand, "wheelchair") == [out_of_reach, out_of_reach, (1.0, "opened")]
    assert trials(nightstand, "adult") == trials(nightstand, "child") == [(1.0, "opened")] * 3
    # wardrobe-02's doors: handles 1.08 m high, above the child's 1.02 m.
    wardrobe = [("wardrobe", "wardrobe-02", (3.0, 0.4), 0.0, (1.5, 2.1, 0.66))]
    assert trials(wardrobe, "child") == [(0.0, "the handle is out of the child's reach")] * 3
    assert [p for p, _ in trials(wardrobe, "wheelchair")] == [1.0, 0.7, 1.0]


def test_a_niche_the_adult_fits_in_sideways_is_too_narrow_for_the_wheelchair():
    """A nightstand in a 0.7 m niche between two tall boxes: the adult stands turned (0.55 m
    deep), the child square on, the wheelchair's 0.8 m disc fits neither way."""
    niche = [("nightstand", "nightstand-02", (3.0, 0.3), 0.0, (0.5, 0.6, 0.48)),
             ("wardrobe", None, (2.35, 1.0), 0.0, (0.6, 2.0, 2.0)),
             ("wardrobe", None, (3.65, 1.0), 0.0, (0.6, 2.0, 2.0))]
    assert trials(niche, "adult") == trials(niche, "child") == [(1.0, "opened")]
    assert trials(niche, "wheelchair") == [(0.0, "cannot stand in front of the part")]


def test_another_body_measures_physics_with_the_kinematic_trial():
    from haisor_bench.geometry import measured_manipulation

    assert measured_manipulation(ADULT, "physics") == "physics"
    assert measured_manipulation(BODIES["child"], "physics") == "kinematic"
    assert measured_manipulation(BODIES["child"], "none") == "none"
    scene = make_scene(ROOM, [("nightstand", "nightstand-03", (3.0, 0.3), 0.0, (0.42, 0.62, 0.44))])
    physics = compute_metrics(scene, manip="physics", accuracy=False, body=BODIES["wheelchair"])
    kinematic = compute_metrics(scene, manip="kinematic", accuracy=False, body=BODIES["wheelchair"])
    assert physics["parts"] == kinematic["parts"] and physics["movable_manipulation"] == pytest.approx(1 / 3)


def test_metrics_for_a_body_on_the_command_line(tmp_path):
    from haisor_bench.scene import save_scene
    from tests.conftest import cli

    path = tmp_path / "barrier.json"
    save_scene(barrier(0.7), path)
    ok = cli("metrics", path, "--body", "wheelchair", "--manip", "none", "--no-accuracy", "--json")
    assert ok.returncode == 0, ok.stderr
    assert 0 < json.loads(ok.stdout)["free_space"] < 0.5
    told = cli("metrics", path, "--body", "child", "--no-accuracy")  # physics asked for, by default
    assert told.returncode == 0 and "kinematic, the child's reach: the physics humanoid is an adult" in told.stdout
    bad = cli("metrics", path, "--no-accuracy", "--body", "giant")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "invalid choice" in bad.stderr


def test_the_env_and_a_run_measure_the_body(tmp_path):
    from haisor_bench.env import EnvConfig, SceneOptEnv
    from tests.conftest import cli

    env = SceneOptEnv(scene=barrier(0.7), body="wheelchair", manip="none", rationality=lambda layout, room: 0.0)
    env.reset(seed=0)
    assert env.geometry.grid.body.name == "wheelchair" and env.geometry.free_space < 0.5
    with pytest.raises(InputError, match="unknown body"):
        EnvConfig(body="giant", manip="none")
    runs = {}
    for body in ("adult", "wheelchair"):
        runs[body] = tmp_path / body
        ran = cli("run", "--agent", "heuristic", "--gen", "designer", "--room", "bedroom", "--scenes", "2",
                      "--manip", "none", "--body", body, "--no-images", "--out", runs[body])
        assert ran.returncode == 0, ran.stderr
    rows = [json.loads(line) for line in (runs["wheelchair"] / "results.jsonl").read_text().splitlines()]
    assert {r["body"] for r in rows} == {"wheelchair"}
    adult = [json.loads(line) for line in (runs["adult"] / "results.jsonl").read_text().splitlines()]
    assert sum(r["free_space"] for r in rows) < sum(r["free_space"] for r in adult)
    child = cli("run", "--agent", "heuristic", "--gen", "designer", "--room", "bedroom", "--scenes", "1",
                    "--body", "child", "--no-images", "--out", tmp_path / "child")  # physics asked for, by default
    assert child.returncode == 0, child.stderr
    child_rows = [json.loads(line) for line in (tmp_path / "child" / "results.jsonl").read_text().splitlines()]
    assert {r["manip"] for r in child_rows} == {"kinematic"}
    assert all(r["movable_manipulation"] is not None for r in child_rows)
    mixed = cli("report", runs["adult"], runs["wheelchair"], "--out", tmp_path / "report")
    assert mixed.returncode == 2 and "different bodies (adult, wheelchair)" in mixed.stderr
    side_by_side = cli("report", runs["adult"], runs["wheelchair"], "--metrics", "accessibility",
                           "--out", tmp_path / "report")
    assert side_by_side.returncode == 0, side_by_side.stderr
    report = (tmp_path / "report" / "report.md").read_text()
    section = report[report.index("## Accessibility: every body side by side"):]
    free = section[section.index("Free Space (↑):"):].split("\n\n")[1].splitlines()
    assert free[0] == "| Agent | adult | wheelchair |"
    heuristic = next(line for line in free if line.startswith("| heuristic |"))
    means = [float(cell.strip(" *").split(" ")[0]) for cell in heuristic.split("|")[2:4]]
    expected = [np.mean([r["free_space"] for r in by if r["agent"] == "heuristic"]) for by in (adult, rows)]
    assert means == pytest.approx(expected, abs=0.006)
    main = report[:report.index("## Accessibility")]  # the main table is the adult's alone
    head = next(line for line in main.splitlines() if line.startswith("| Agent |")).split("|")
    line = next(line for line in main.splitlines() if line.startswith("| heuristic |")).split("|")
    assert float(line[head.index(" Bedroom: Free Space (↑) ")].strip(" *").split(" ")[0]) == pytest.approx(
        expected[0], abs=0.006)
