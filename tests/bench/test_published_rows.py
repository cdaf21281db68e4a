"""The published Table 1 is what today's code makes: its first two ATISS bedrooms, run again
for every agent of the suite, give the rows of ``reports/table1/results.csv``."""

import csv
import json
import math

import pytest

from tests.conftest import REPO, cli

PUBLISHED = REPO / "reports" / "table1" / "results.csv"
COMPARED = ("accuracy", "collision", "n_wall", "n_obj", "free_space", "movable_manipulation", "steps", "return")
SUITE_AGENTS = ("random", "heuristic", "sync2gen-opt", "sa", "haisor")


def published_rows() -> dict:
    with PUBLISHED.open() as f:
        return {(r["agent"], int(r["scene_index"])): r for r in csv.DictReader(f)
                if r["task"] == "atiss-bedroom" and int(r["scene_index"]) < 2}


def same(published: str, value) -> bool:
    if published == "":
        return value is None
    return math.isclose(float(published), float(value), rel_tol=1e-9, abs_tol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("agent", SUITE_AGENTS)
def test_the_first_two_atiss_bedrooms_give_the_published_rows(agent, tmp_path):
    out = tmp_path / agent
    result = cli("run", "--agent", agent, "--task", "atiss-bedroom", "--scenes", "2", "--no-images", "--out", out)
    assert result.returncode == 0, result.stderr
    published = published_rows()
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert {(r["agent"], r["scene_index"]) for r in rows} == {(a, i) for a in ("input", agent) for i in (0, 1)}
    for row in rows:
        expected = published[row["agent"], row["scene_index"]]
        assert row["scene_id"] == expected["scene_id"] and str(row["seed"]) == expected["seed"]
        differing = {k: (expected[k], row.get(k)) for k in COMPARED if k in expected and not same(expected[k], row.get(k))}
        assert differing == {}, (row["agent"], row["scene_index"])


@pytest.mark.slow
def test_the_readme_first_command_gives_the_published_table(tmp_path):
    out = tmp_path / "run"
    result = cli("run", "--agent", "haisor", "--gen", "atiss", "--no-images", "--out", out)
    assert result.returncode == 0, result.stderr
    table = lambda text: [line for line in text.splitlines() if line.startswith("| ")]  # noqa: E731
    published = (REPO / "reports" / "haisor-atiss" / "report.md").read_text()
    assert table((out / "report.md").read_text()) == table(published)
