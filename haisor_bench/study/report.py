"""``study report``: the paper's Table 2 from a study's answers, with its statistics.

A trial is one participant's rankings of one set. Per generator, room type and criterion:
every method's mean rank score over the trials with a bootstrap interval over them,
Kendall's W of the participants who ranked the same set (averaged over such sets), a
Friedman test over the trials, and a paired Wilcoxon signed-rank test of every method
against a reference, trial by trial.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd

from haisor_bench.bench.report import ROOM_TITLES, bootstrap_ci
from haisor_bench.errors import InputError
from haisor_bench.paths import write_text_atomic
from haisor_bench.study.answers import Answers, read_answers, read_key
from haisor_bench.study.make import INPUT
from haisor_bench.study.stats import friedman, kendalls_w, signed_rank

TRIAL = ["participant", "set"]


def default_reference(key: dict) -> str:
    """HAISOR where the study has it, else the last method of the first generator's rooms."""
    methods = [m for g in key["groups"] for m in g["methods"]]
    return "haisor" if "haisor" in methods else key["groups"][0]["methods"][-1]


def study_tables(answers: Answers, key: dict, reference: str) -> dict[str, pd.DataFrame]:
    """``scores`` (mean, interval, trials per generator, method, room and criterion),
    ``agreement`` (Kendall's W and Friedman's test per generator, room and criterion) and
    ``versus`` (each method against ``reference``)."""
    scores, agreement, versus = [], [], []
    trials = answers.trials
    for group in key["groups"]:
        generator, room, methods = group["generator"], group["room_type"], group["methods"]
        for criterion in [c["name"] for c in key["config"]["criteria"]]:
            cell = trials[(trials["generator"] == generator) & (trials["room_type"] == room)
                          & (trials["criterion"] == criterion)]
            where = {"generator": generator, "room_type": room, "criterion": criterion}
            score = cell.pivot_table(index=TRIAL, columns="method", values="score").reindex(columns=methods)
            rank = cell.pivot_table(index=TRIAL, columns="method", values="rank").reindex(columns=methods)
            for method in methods:
                mean, lo, hi, n = bootstrap_ci(score[method].tolist())
                scores.append({**where, "method": method, "mean": mean, "low": lo, "high": hi, "trials": n})
            agreement.append({**where, "results": len(methods), "trials": len(rank),
                              "participants": cell["participant"].nunique(), **_agreement(rank)})
            if reference in methods:
                for method in methods:
                    if method != reference:
                        d = (score[method] - score[reference]).to_numpy(dtype=float)
                        p = signed_rank(d) if len(d) >= 2 else None
                        versus.append({**where, "method": method, "reference": reference,
                                       "difference": float(d.mean()) if len(d) else math.nan, "trials": len(d),
                                       "p": p})
    return {"scores": pd.DataFrame(scores), "agreement": pd.DataFrame(agreement), "versus": pd.DataFrame(versus)}


def _agreement(rank: pd.DataFrame) -> dict:
    """Kendall's W over the sets two or more participants ranked (their mean), and Friedman's
    test over every trial of the cell."""
    sets = rank.groupby(level="set")
    ws = [kendalls_w(g.to_numpy(dtype=int)) for _, g in sets if len(g) >= 2]
    chi2, p = friedman(rank.to_numpy(dtype=int)) if len(rank) >= 2 else (math.nan, math.nan)
    return {"sets_shared": len(ws), "kendalls_w": float(np.mean(ws)) if ws else math.nan, "friedman_chi2": chi2,
            "friedman_p": p}


def write_study_report(answer_paths: list[Path], key_path: Path, out: Path, reference: str | None = None) -> Answers:
    """Write ``report.md``, ``figures/scores.png`` (its table as bars) and ``trials.csv``
    (every counted ranking) into ``out``; return
    the answers, whose ``refused`` lines say what was left out."""
    key = read_key(key_path)
    methods = {m for g in key["groups"] for m in g["methods"]}
    reference = reference or default_reference(key)
    if reference not in methods:
        raise InputError(f"--reference {reference}: not a method of the study ({', '.join(sorted(methods))})")
    answers = read_answers(answer_paths, key)
    if answers.trials.empty:
        raise InputError("no answer could be counted: " + ("; ".join(answers.refused) or "no answer files given"))
    tables = study_tables(answers, key, reference)
    out = Path(out)
    _chart(tables["scores"], key, out / "figures" / "scores.png")
    write_text_atomic(out / "report.md", _markdown(answers, key, key_path, tables, reference))
    write_text_atomic(out / "trials.csv", answers.trials.to_csv(index=False))
    return answers


def _chart(scores: pd.DataFrame, key: dict, path: Path) -> None:
    """Table 2 as bars: a panel per generator and criterion, the methods side by side in each
    room type, with their intervals."""
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    criteria = [(c["name"], c["title"]) for c in key["config"]["criteria"]]
    generators = list(dict.fromkeys(g["generator"] for g in key["groups"]))
    rooms = list(dict.fromkeys(g["room_type"] for g in key["groups"]))
    fig, axes = plt.subplots(len(generators), len(criteria), figsize=(1.2 + 2.2 * len(rooms) * len(criteria),
                                                                      0.6 + 2.8 * len(generators)), squeeze=False)
    for row, generator in zip(axes, generators):
        mine = scores[scores["generator"] == generator]
        methods = list(dict.fromkeys(mine["method"]))
        width = 0.8 / len(methods)
        for ax, (criterion, title) in zip(row, criteria):
            for k, method in enumerate(methods):
                cell = mine[(mine["method"] == method) & (mine["criterion"] == criterion)].set_index("room_type")
                means, lo, hi = (np.array([cell[c].get(r, np.nan) for r in rooms], dtype=float)
                                 for c in ("mean", "low", "high"))
                x = np.arange(len(rooms)) + (k - (len(methods) - 1) / 2) * width
                ax.bar(x, means, width, yerr=np.nan_to_num(np.vstack([means - lo, hi - means])), capsize=2,
                       label="input" if method == INPUT else method)
            ax.set_xticks(np.arange(len(rooms)), [ROOM_TITLES.get(r, r) for r in rooms], fontsize=8)
            ax.set_title(f"{generator}: {title}", fontsize=9)
            ax.set_ylabel("rank score (↑)", fontsize=8)
            ax.set_ylim(0, max(len(g["methods"]) for g in key["groups"]) - 1)
        row[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _markdown(answers: Answers, key: dict, key_path: Path, tables: dict, reference: str) -> str:
    trials = answers.trials
    criteria = {c["name"]: c["title"] for c in key["config"]["criteria"]}
    rooms = list(dict.fromkeys(g["room_type"] for g in key["groups"]))
    generators = list(dict.fromkeys(g["generator"] for g in key["groups"]))
    counted = trials.drop_duplicates(TRIAL)
    lines = ["# Perceptual study: rank scores in Table 2's layout", ""]
    scripted = counted[counted["rater"] == "scripted"]["participant"].nunique()
    if scripted:
        lines += [f"> **Scripted raters, not people.** {scripted} of the {counted['participant'].nunique()} "
                  'participants counted are scripted raters (their answer files say `"rater": "scripted"`, as the '
                  "page writes when a test opens it with `?rater=scripted`): "
                  "this report checks the kit; it is not a study and must not be published as one.", ""]
    sizes = sorted({len(g["methods"]) for g in key["groups"]})
    lines += [f"Study `{key['study']}` (key `{key_path}`): {len(key['sets'])} sets. Counted: "
              f"{counted['participant'].nunique()} participants, {len(counted)} trials (a participant's rankings "
              f"of one set) from {answers.files} answer files; {len(answers.refused)} left out (listed at the end).",
              "",
              "Rank score: m − rank among the m results of a set (m = "
              f"{' or '.join(map(str, sizes))}), from m − 1 (the best) to 0 (the worst). Mean [95% bootstrap interval "
              "over the trials]. **Bold**: the best of a column.", ""]
    scores = tables["scores"].set_index(["generator", "room_type", "criterion", "method"])
    columns = [(room, c) for room in rooms for c in criteria]
    lines += ["| Gen. | Method | " + " | ".join(f"{ROOM_TITLES.get(r, r)}: {criteria[c]} (↑)" for r, c in columns)
              + " |", "|---|---|" + "---|" * len(columns)]
    for generator in generators:
        methods = list(dict.fromkeys(m for g in key["groups"] if g["generator"] == generator for m in g["methods"]))
        present = [(generator, *col, m) for col in columns for m in methods]
        present = [at for at in present if at in scores.index and scores.loc[at, "trials"] > 0]
        best = {col: max((scores.loc[at, "mean"] for at in present if at[1:3] == col), default=None)
                for col in columns}
        for method in methods:
            cells = []
            for room, c in columns:
                at = (generator, room, c, method)
                if at not in present:
                    cells.append("n/a")
                    continue
                s = scores.loc[at]
                text = f"{s['mean']:.2f}" + (f" [{s['low']:.2f}, {s['high']:.2f}]" if s["trials"] > 1 else "")
                cells.append(f"**{text}**" if s["mean"] == best[room, c] else text)
            name = "Original (input)" if method == INPUT else method
            lines.append(f"| {generator} | {name} | " + " | ".join(cells) + " |")
    lines += ["", "![Rank scores by generator, criterion and room type](figures/scores.png)",
              "", "## Agreement between participants and the Friedman test", "",
              "Kendall's W (1: every participant ranked alike, 0: no agreement) of the participants who ranked the "
              "same set, averaged over the sets two or more ranked; Friedman's χ² (m − 1 degrees of freedom) that "
              "the results of a cell are ranked alike, over its trials.", "",
              "| Gen. | Room | Criterion | Results | Trials | Participants | Sets ranked by ≥ 2 | Kendall's W | "
              "Friedman χ² | p |", "|---|---|---|---|---|---|---|---|---|---|"]
    for a in tables["agreement"].to_dict("records"):
        lines.append(f"| {a['generator']} | {ROOM_TITLES.get(a['room_type'], a['room_type'])} | "
                     f"{criteria[a['criterion']]} | {a['results']} | {a['trials']} | {a['participants']} | "
                     f"{a['sets_shared']} | {_number(a['kendalls_w'], 3)} | {_number(a['friedman_chi2'], 2)} | "
                     f"{_p(a['friedman_p'])} |")
    versus = tables["versus"]
    if len(versus):
        lines += ["", f"## Against {reference}, trial by trial", "",
                  f"Mean difference of the rank score (method − {reference}) over the trials, and the two-sided "
                  "Wilcoxon signed-rank test of it (— where every difference is 0 or there are fewer than 2 trials).",
                  "", "| Gen. | Room | Criterion | Method | Difference | Trials | p |", "|---|---|---|---|---|---|---|"]
        for v in versus.to_dict("records"):
            name = "Original (input)" if v["method"] == INPUT else v["method"]
            lines.append(f"| {v['generator']} | {ROOM_TITLES.get(v['room_type'], v['room_type'])} | "
                         f"{criteria[v['criterion']]} | {name} | {v['difference']:+.2f} | {v['trials']} | "
                         f"{_p(v['p'])} |")
    seconds = counted["seconds"].dropna()
    if len(seconds):
        q1, median, q3 = np.percentile(seconds, [25, 50, 75])
        lines += ["", "## Time", "", f"A set took {median:.1f} s at the median (quartiles {q1:.1f}–{q3:.1f} s) "
                  f"over the {len(seconds)} trials that recorded it."]
    lines += ["", "## Left out", ""]
    lines += [f"- {line}" for line in answers.refused] or ["Nothing: every answer given was counted."]
    return "\n".join(lines) + "\n"


def _number(value: float, digits: int) -> str:
    return "—" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"


def _p(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    return f"{value:.3g}"
