"""``study report``: Table 2 and its statistics against a hand computation, and answers that
cannot be counted, each left out with one line."""

import json

import cv2
import pytest

from haisor_bench.errors import InputError
from haisor_bench.study.answers import read_answers, read_key
from haisor_bench.study.make import KEY_FORMAT
from haisor_bench.study.protocol import CRITERIA, StudyConfig
from haisor_bench.study.report import study_tables, write_study_report
from haisor_bench.study.stats import signed_rank
from tests.conftest import cli
from tests.study.conftest import EXPECTED, RATERS, answers_file, displayed_ranks

ORDERS = [["heuristic", "input", "random"], ["random", "heuristic", "input"]]
"""The order the two sets show their results in (the key's ``order``)."""


@pytest.fixture
def study(tmp_path):
    """A key of two sets and the three raters' answer files."""
    from dataclasses import asdict

    key = {"format": KEY_FORMAT, "study": "0123456789abcdef",
           "config": {**asdict(StudyConfig()), "criteria": [asdict(c) for c in CRITERIA]},
           "groups": [{"generator": "atiss", "room_type": "bedroom", "methods": ["input", "random", "heuristic"],
                       "available": 2, "scenes": 2}],
           "sets": [{"id": f"s00{k + 1}", "set": f"{k + 1:016x}", "generator": "atiss", "room_type": "bedroom",
                     "scene_id": f"atiss-bedroom-0-0000{k}", "scene_index": k, "order": order,
                     "images": [f"images/s00{k + 1}-{c}.png" for c in "ABC"]} for k, order in enumerate(ORDERS)]}
    (tmp_path / "key.json").write_text(json.dumps(key))
    files = [answers_file(tmp_path / f"{rater}.json", key["study"], rater,
                          [{"set": s["set"], "id": s["id"], "rankings": displayed_ranks(rater, k, s["order"]),
                            "seconds": 10.0 * (k + 1)} for k, s in enumerate(key["sets"])])
             for rater in RATERS]
    return tmp_path / "key.json", files


def test_table_2_agreement_and_tests_are_the_hand_computed_ones(study):
    key_path, files = study
    key = read_key(key_path)
    answers = read_answers(files, key)
    assert answers.refused == [] and len(answers.trials) == 3 * 2 * 2 * 3
    tables = study_tables(answers, key, "heuristic")
    for criterion, expected in EXPECTED.items():
        scores = tables["scores"][tables["scores"]["criterion"] == criterion].set_index("method")
        for method, value in expected["scores"].items():
            s = scores.loc[method]
            assert s["mean"] == pytest.approx(value) and s["trials"] == 6
            assert 0.0 <= s["low"] <= s["mean"] <= s["high"] <= 2.0
        agreement = tables["agreement"].set_index("criterion").loc[criterion]
        assert agreement["kendalls_w"] == pytest.approx(expected["kendalls_w"]) and agreement["sets_shared"] == 2
        assert (agreement["friedman_chi2"], agreement["friedman_p"]) == pytest.approx(expected["friedman"])
        versus = tables["versus"][tables["versus"]["criterion"] == criterion].set_index("method")
        assert set(versus.index) == {"input", "random"}
        for method, (difference, p) in expected["versus"].items():
            assert versus.loc[method, "difference"] == pytest.approx(difference)
            assert versus.loc[method, "p"] == pytest.approx(p)


def test_the_report_says_its_raters_are_scripted_and_shows_the_hand_computed_numbers(study, tmp_path):
    key_path, files = study
    result = cli("study", "report", *files, "--key", key_path, "--out", tmp_path / "report",
                 "--reference", "heuristic")
    assert result.returncode == 0, result.stderr
    assert "6 trials counted, 0 left out" in result.stdout
    text = (tmp_path / "report" / "report.md").read_text()
    assert "**Scripted raters, not people.** 3 of the 3 participants" in text
    row = next(line for line in text.splitlines() if line.startswith("| atiss | Original (input) |"))
    assert row.startswith("| atiss | Original (input) | **1.67 [") and row.endswith("| 0.00 [0.00, 0.00] |")
    assert "| atiss | Bedroom | Rationality | 3 | 6 | 3 | 2 | 0.611 | 7.00 | 0.0302 |" in text
    assert "| atiss | Bedroom | Human Affordance | 3 | 6 | 3 | 2 | 1.000 | 9.00 | 0.0111 |" in text
    assert "| atiss | Bedroom | Rationality | random | -1.00 | 6 | 0.156 |" in text
    assert "A set took 15.0 s at the median" in text and "Nothing: every answer given was counted." in text
    assert "![Rank scores by generator, criterion and room type](figures/scores.png)" in text
    chart = cv2.imread(str(tmp_path / "report" / "figures" / "scores.png"))
    assert chart is not None and chart.shape[0] > 200 and chart.std() > 0
    trials = (tmp_path / "report" / "trials.csv").read_text().splitlines()
    assert len(trials) == 1 + 36 and trials[0].startswith("participant,rater,file,set,id,")


def test_answers_that_cannot_be_counted_are_left_out_one_line_each(study, tmp_path):
    key_path, files = study
    key = read_key(key_path)
    good = json.loads(files[0].read_text())
    other_set = answers_file(tmp_path / "other-set.json", key["study"], "rater-4",
                             [{**good["sets"][0], "set": "ffffffffffffffff"}, good["sets"][1]])
    incomplete = answers_file(tmp_path / "incomplete.json", key["study"], "rater-5",
                              [{**good["sets"][0], "rankings": {"rationality": [1, None, 2], "affordance": [1, 2, 3]}},
                               {**good["sets"][1], "rankings": {"rationality": [1, 2, 3]}}])
    twice = answers_file(tmp_path / "rater-1-again.json", key["study"], "rater-1", good["sets"])
    other_study = answers_file(tmp_path / "other-study.json", "fedcba9876543210", "rater-6", good["sets"])
    broken = tmp_path / "broken.json"
    broken.write_text("{\"format\": ")
    answers = read_answers([*files, other_set, incomplete, twice, other_study, broken], key)
    refused = answers.refused
    assert len(refused) == 6, refused
    assert any("other-set.json: set s001: answers for another set (hash 'ffffffffffffffff' is not in the key "
               "(the key's s001 is 0000000000000001)" in line for line in refused)
    assert any("incomplete.json: set s001: the rationality ranking [1, null, 2] is not an order" in line
               for line in refused)
    assert any("incomplete.json: set s002: no affordance ranking" in line for line in refused)
    assert any("participant 'rater-1' sent 2 answer files" in line for line in refused)
    assert any("other-study.json: answers for another study" in line for line in refused)
    assert any("broken.json: not a readable answers file" in line for line in refused)
    # Left out: rater-1 (both files); counted: rater-2, rater-3 and rater-4's second set.
    counted = answers.trials.drop_duplicates(["participant", "set"])
    assert sorted(zip(counted["participant"], counted["id"])) == [
        ("rater-2", "s001"), ("rater-2", "s002"), ("rater-3", "s001"), ("rater-3", "s002"), ("rater-4", "s002")]


def test_a_bad_key_a_reference_outside_the_study_or_nothing_countable_is_bad_input(study, tmp_path):
    key_path, files = study
    not_a_key = tmp_path / "not-a-key.json"
    not_a_key.write_text("{}")
    with pytest.raises(InputError, match="not a study key"):
        read_key(not_a_key)
    with pytest.raises(InputError, match="--reference haisor: not a method of the study"):
        write_study_report(files, key_path, tmp_path / "out", reference="haisor")
    stranger = answers_file(tmp_path / "stranger.json", "fedcba9876543210", "someone", [])
    result = cli("study", "report", stranger, "--key", key_path, "--out", tmp_path / "out")
    assert result.returncode == 2 and "no answer could be counted" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_the_signed_rank_test_is_exact_with_ties_and_normal_beyond_its_limit(monkeypatch):
    from scipy import stats

    import haisor_bench.study.stats as study_stats

    assert signed_rank([0, 0]) is None
    assert signed_rank([3, 1, 2]) == pytest.approx(2 / 8)  # only "all positive" reaches W⁻ = 0
    differences = [-2, 1, 3, -1, 2, 2, 1, 4, -3, 1, 2, 0, 1]
    monkeypatch.setattr(study_stats, "EXACT_PAIRS", 5)
    assert signed_rank(differences) == pytest.approx(stats.wilcoxon(differences, method="approx").pvalue)
