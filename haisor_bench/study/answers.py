"""Reading a study's key and its participants' answer files, and checking them.

An answer that cannot be counted (a file of another study, a set the key does not hold, a
ranking that is not a permutation, a participant who sent two files) is left out and
reported in one line; nothing is merged or repaired.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from haisor_bench.errors import InputError
from haisor_bench.study.make import KEY_FORMAT
from haisor_bench.study.stats import rank_scores

ANSWERS_FORMAT = "haisor-study-answers/1"
TRIAL_COLUMNS = ["participant", "rater", "file", "set", "id", "generator", "room_type", "scene_id", "criterion",
                 "method", "rank", "score", "seconds"]


@dataclass
class Answers:
    """The counted answers, one row per participant, set, criterion and method, and the
    lines saying what was left out."""

    trials: pd.DataFrame
    refused: list[str] = field(default_factory=list)
    files: int = 0


def read_key(path: Path) -> dict:
    """The key ``study make`` wrote; anything else is bad input."""
    path = Path(path)
    try:
        key = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: not a readable study key ({exc})") from None
    if not isinstance(key, dict) or key.get("format") != KEY_FORMAT:
        raise InputError(f"{path}: not a study key (format {KEY_FORMAT})")
    return key


def read_answers(paths: list[Path], key: dict) -> Answers:
    """Every answer of ``paths`` that can be counted against ``key``."""
    criteria = [c["name"] for c in key["config"]["criteria"]]
    sets = {s["set"]: s for s in key["sets"]}
    ids = {s["id"]: s for s in key["sets"]}
    refused: list[str] = []
    files: dict[str, list[tuple[Path, dict]]] = {}
    for path in map(Path, paths):
        answers = _answers_file(path, key, refused)
        if answers is not None:
            files.setdefault(answers["participant"], []).append((path, answers))
    rows = []
    for participant, given in files.items():
        if len(given) > 1:
            refused.append(f"participant {participant!r} sent {len(given)} answer files "
                           f"({', '.join(str(p) for p, _ in given)}): all left out, as one person's answers "
                           "must not count twice")
            continue
        path, answers = given[0]
        counts = Counter(a.get("set") for a in answers["sets"] if isinstance(a, dict))
        for answer in answers["sets"]:
            where = f"{path}: set {answer.get('id', '?') if isinstance(answer, dict) else '?'}"
            if not isinstance(answer, dict) or answer.get("set") not in sets:
                known = ids.get(answer.get("id")) if isinstance(answer, dict) else None
                hint = f" (the key's {known['id']} is {known['set']})" if known else ""
                given = answer.get("set") if isinstance(answer, dict) else answer
                refused.append(f"{where}: answers for another set (hash {given!r} is not in the key{hint}); left out")
                continue
            if counts[answer["set"]] > 1:
                refused.append(f"{where}: answered {counts[answer['set']]} times in one file; every one left out")
                continue
            entry = sets[answer["set"]]
            ranks = _rankings(answer, criteria, len(entry["order"]), where, refused)
            if ranks is None:
                continue
            seconds = answer.get("seconds")
            for criterion, given_ranks in zip(criteria, ranks):
                for method, rank, score in zip(entry["order"], given_ranks, rank_scores([given_ranks])[0]):
                    rows.append([participant, answers.get("rater", "person"), str(path), entry["set"], entry["id"],
                                 entry["generator"], entry["room_type"], entry["scene_id"], criterion, method,
                                 int(rank), int(score),
                                 float(seconds) if isinstance(seconds, (int, float)) else np.nan])
    return Answers(pd.DataFrame(rows, columns=TRIAL_COLUMNS), refused, len(paths))


def _answers_file(path: Path, key: dict, refused: list[str]) -> dict | None:
    try:
        answers = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        refused.append(f"{path}: not a readable answers file ({type(exc).__name__}); left out")
        return None
    if not isinstance(answers, dict) or answers.get("format") != ANSWERS_FORMAT or not isinstance(
            answers.get("sets"), list):
        refused.append(f"{path}: not an answers file of a study page (format {ANSWERS_FORMAT}); left out")
        return None
    if answers.get("study") != key["study"]:
        refused.append(f"{path}: answers for another study (study {answers.get('study')!r}, the key's is "
                       f"{key['study']!r}); left out")
        return None
    if not isinstance(answers.get("participant"), str) or not answers["participant"].strip():
        refused.append(f"{path}: no participant id; left out")
        return None
    return answers


def _rankings(answer: dict, criteria: list[str], m: int, where: str, refused: list[str]) -> list[list[int]] | None:
    """The set's ranking per criterion, each a permutation of 1 … m, or None (said why)."""
    given = answer.get("rankings")
    out = []
    for criterion in criteria:
        ranks = given.get(criterion) if isinstance(given, dict) else None
        if ranks is None:
            refused.append(f"{where}: no {criterion} ranking; left out")
            return None
        if (not isinstance(ranks, list) or len(ranks) != m or not all(isinstance(r, int) and not isinstance(r, bool)
                                                                      for r in ranks)
                or sorted(ranks) != list(range(1, m + 1))):
            refused.append(f"{where}: the {criterion} ranking {json.dumps(ranks)} is not an order of the {m} "
                           f"results (1 … {m}, each once); left out")
            return None
        out.append(ranks)
    return out
