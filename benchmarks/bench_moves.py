"""How agents moved the furniture, from runs' action logs: per agent and cell, the mean moves
per episode, the distance the moved objects travelled (the sum of every move's length), the
turning (the sum of every turn's |angle|), the objects moved and the longest single move.

A discrete move travels the run's step size (0.1 m), a ``rotate`` extension turns π/2; a
continuous move travels and turns what its log's ``shift`` and ``turn`` say it made.

    python -m benchmarks.bench_moves runs/table1 runs/continuous --out reports/continuous/moves.md
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from haisor_bench.bench.results import run_folders


def episode_moves(steps: list[dict], step_size: float) -> dict[str, float]:
    """One episode's moves, distance (m), turning (rad), objects moved and longest move (m)."""
    distance = turning = longest = 0.0
    moves, objects = 0, set()
    for s in steps:
        if s["object"] in (None, "stop") or s.get("illegal"):
            continue
        moves += 1
        objects.add(s["object"])
        if "shift" in s:
            length = math.hypot(*s["shift"]) if s["shift"] is not None else 0.0
            turning += abs(s["turn"] or 0.0)
        elif s["direction"] == "rotate":
            length, turning = 0.0, turning + math.pi / 2
        elif s["direction"] == "remove":
            length = 0.0
        else:
            length = step_size
        distance += length
        longest = max(longest, length)
    return {"moves": moves, "distance": distance, "turning": turning, "objects": len(objects), "longest": longest}


def summarize(run: Path) -> list[dict]:
    """One row per agent and cell of a run folder; an agent run with settings is labelled
    with them, as reports label it (``haisor[iterations=40]``)."""
    config = json.loads((run / "config.json").read_text(encoding="utf-8"))
    step_size = config["task"]["env"]["step_size"]
    settings = config["task"].get("agent") or {}
    rows = [json.loads(line) for line in (run / "results.jsonl").read_text(encoding="utf-8").splitlines()]
    episodes: dict[tuple, list[dict]] = {}
    for row in rows:
        if row["agent"] == "input" or row["status"] != "ok":
            continue
        label = row["agent"] + (f"[{','.join(f'{k}={v}' for k, v in sorted(settings.items()))}]" if settings else "")
        log = run / "actions" / f"{row['scene_id']}.json"
        steps = json.loads(log.read_text(encoding="utf-8"))
        key = (label, row["generator"], row["room_type"])
        episodes.setdefault(key, []).append(episode_moves(steps, step_size))
    out = []
    for (agent, generator, room), eps in episodes.items():
        mean = {k: float(np.mean([e[k] for e in eps])) for k in eps[0]}
        out.append({"agent": agent, "generator": generator, "room_type": room, "episodes": len(eps), **mean,
                    "longest": float(np.max([e["longest"] for e in eps]))})
    return out


def table(rows: list[dict]) -> str:
    lines = ["| agent | generator | room | episodes | moves | distance (m) | turning (°) | objects moved | "
             "longest move (m) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (r["generator"], r["room_type"], r["agent"])):
        lines.append(f"| {r['agent']} | {r['generator']} | {r['room_type']} | {r['episodes']} | {r['moves']:.1f} | "
                     f"{r['distance']:.2f} | {math.degrees(r['turning']):.0f} | {r['objects']:.1f} | "
                     f"{r['longest']:.2f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders or suite folders")
    parser.add_argument("--out", type=Path, default=None, help="write the table there as well (Markdown)")
    args = parser.parse_args()
    rows = [row for run in run_folders(args.runs) for row in summarize(run)]
    text = ("Means per episode over each cell's rooms; distance is the sum of every move's length, turning "
            "of every turn's angle; longest move is the cell's largest.\n\n" + table(rows) + "\n")
    print(text)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(f"# How far the agents moved the furniture\n\n"
                            f"`python -m benchmarks.bench_moves {' '.join(map(str, args.runs))}`\n\n{text}",
                            encoding="utf-8")


if __name__ == "__main__":
    main()
