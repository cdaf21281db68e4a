"""House runs: every furnished room of a house optimised in walking order, each an episode
that sees its doors; room rows and a house row per house and agent; a run killed inside a
house runs that house again to the same rows; the report's houses table."""

import json

from haisor_bench.bench import RunSpec, Task, run_benchmark
from haisor_bench.bench.tasks import override
from haisor_bench.generators import make_source
from haisor_bench.scene.house import load_house
from tests.conftest import cli

SEEN: list[tuple[str, tuple[str, ...]]] = []


class DoorWatcher:
    """Stops at once, noting the room it was given and the doors it sees."""

    name = "door-watcher"

    def reset(self, env, seed: int) -> None:
        SEEN.append((env.scene.id, tuple(sorted(o.id for o in env.scene.openings if o.kind == "door"))))

    def act(self, env) -> int:
        return env.stop_actions[0]


def rows_of(out):
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


def timeless(rows):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


def task(scenes=2):
    return override(Task(), name="houses", generator="designer-house", scenes=scenes, seed=0, manip="kinematic",
                    rooms=("bedroom", "livingroom"))


def test_every_room_is_an_episode_in_walking_order_that_sees_its_doors(tmp_path):
    SEEN.clear()
    out = run_benchmark(RunSpec(task=task(), agent="tests.bench.test_house_runs:DoorWatcher", out=tmp_path / "w",
                                images=False), show_progress=False)
    source = make_source("designer-house")
    expected = []
    for index in range(2):
        house = source.house(0, index)
        for room_id in house.walking_order():
            if house.room(room_id).objects:
                expected.append((room_id, tuple(sorted(d.id for d in house.doors_of(room_id)))))
    assert sorted(SEEN) == sorted(expected) and all(doors for _, doors in SEEN)
    rows = rows_of(out)
    assert [r["room_type"] for r in rows if r["agent"] == "input"][-1] == "house"


def test_a_house_run_writes_room_rows_and_a_house_row_and_resumes_by_house(tmp_path):
    out = run_benchmark(RunSpec(task=task(), agent="random", out=tmp_path / "r"), show_progress=False)
    rows = rows_of(out)
    for index in range(2):
        house = make_source("designer-house").house(0, index)
        furnished = [r.id for r in house.rooms if r.objects]
        for agent in ("input", "random"):
            mine = [r for r in rows if r["scene_index"] == index and r["agent"] == agent]
            assert [r["scene_id"] for r in mine] == furnished + [house.id]  # the house row last
            assert mine[-1]["room_type"] == "house" and 0 <= mine[-1]["house_entrance_reach"] <= 1
            assert all(r["house"] == house.id and r["free_space"] is not None for r in mine[:-1])
        after = load_house(out / "scenes" / f"{house.id}.json")
        assert [r.id for r in after.rooms] == [r.id for r in house.rooms] and after.doors == house.doors
        assert (out / "images" / f"{house.id}.png").stat().st_size > 10_000
    # Killed inside the second house: its agent's house row and one room row are gone.
    cut = out / "results.jsonl"
    lines = cut.read_text().splitlines()
    cut.write_text("\n".join(lines[:-2]) + "\n")
    run_benchmark(RunSpec(task=task(), agent="random", out=out), resume=True, show_progress=False)
    assert timeless(rows_of(out)) == timeless(rows)
    report = (out / "report.md").read_text()
    assert "Houses: 2" in report and "| Original (input) |" in report.split("Houses: 2")[1]


def test_house_runs_on_the_command_line_and_in_a_report(tmp_path):
    bad = cli("run", "--agent", "random", "--gen", "designer-house", "--room", "bedroom", "--out", tmp_path / "x")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "leave out --room" in bad.stderr
    ran = cli("run", "--agent", "heuristic", "--gen", "designer-house", "--scenes", "1", "--manip", "kinematic",
                  "--no-images", "--out", tmp_path / "h")
    assert ran.returncode == 0, ran.stderr
    report = cli("report", tmp_path / "h", "--out", tmp_path / "report")
    assert report.returncode == 0, report.stderr
    text = (tmp_path / "report" / "report.md").read_text()
    assert "## Houses" in text and "### designer-house: 1 houses" in text and "Entrance reach (↑)" in text
