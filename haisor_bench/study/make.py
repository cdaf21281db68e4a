"""``study make``: the rating sets of a perceptual study from benchmark runs.

A set is one room: its input and every agent's result, drawn alike from above
(``raster.plain_png``: no agent name, no metric, one scale for the whole study), shown in
an order drawn for that room, labelled A, B, C, … The key (``key.json``) says which result
each letter is; the page (``index.html``, ``survey.js``, ``survey.css``) never reads it.
"""

from __future__ import annotations

import hashlib
import json
import string
import zlib
from dataclasses import asdict
from datetime import datetime, timezone
from importlib import resources
from pathlib import Path

import numpy as np
from tqdm import tqdm

from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.results import load_results
from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.paths import write_bytes_atomic, write_text_atomic
from haisor_bench.raster import plain_png, scene_extent
from haisor_bench.scene import load_scene
from haisor_bench.study.protocol import StudyConfig

KEY_FORMAT = "haisor-study-key/1"
PAGE_FORMAT = "haisor-study-page/1"
PAGE_FILES = ("index.html", "survey.js", "survey.css")
STUDY_PLACEHOLDER = "/*STUDY*/null"
INPUT = "input"


def make_study(runs: list[Path], out: Path, config: StudyConfig = StudyConfig(), library: AssetLibrary | None = None,
               command: list[str] | None = None, show_progress: bool = True) -> dict:
    """Write the study of ``runs`` (run or suite folders) into ``out`` and return its key.

    Per generator and room type, ``config.scenes`` rooms are drawn among those that every
    given run of that generator and room type finished; fewer when fewer are (the key's
    ``groups`` says how many). A folder that holds a study already is refused; one left by
    an interrupted ``make`` is completed, its finished pictures kept."""
    out = Path(out)
    if (out / "key.json").exists():
        raise InputError(f"{out}: holds a study already (key.json); choose another --out")
    if config.scenes < 1 or config.seed < 0:
        raise InputError("study make: --scenes must be at least 1 and --seed at least 0")
    library = library or AssetLibrary.bundled()
    df = load_results(*runs)
    ok = df[df["status"] == "ok"]
    seeds = {run: json.loads((Path(run) / "config.json").read_text(encoding="utf-8"))["task"]["seed"]
             for run in set(df["run"])}
    groups, chosen = [], []
    for (generator, room), group in ok.groupby(["generator", "room_type"], sort=False):
        methods = [INPUT] + [a for a in dict.fromkeys(df[(df["generator"] == generator)
                                                       & (df["room_type"] == room)]["agent"]) if a != INPUT]
        if not 2 <= len(methods) <= len(string.ascii_uppercase):
            raise InputError(f"{generator} {room}: {len(methods)} results a set (the input and the runs' agents); "
                             f"a set shows 2 to {len(string.ascii_uppercase)} (A–Z)")
        rows = {(agent, scene): row for agent, scene, row in
                zip(group["agent"], group["scene_id"], group.to_dict("records"))}
        scenes = [scene for scene in dict.fromkeys(group["scene_id"])
                  if all((m, scene) in rows for m in methods)
                  and all((Path(rows[m, scene]["run"]) / "scenes" / f"{scene}.json").is_file() for m in methods[1:])]
        if not scenes:
            raise InputError(f"{generator} {room}: no room that every run given finished")
        rng = np.random.default_rng([config.seed, zlib.crc32(f"{generator}/{room}".encode())])
        drawn = sorted(rng.choice(len(scenes), size=min(config.scenes, len(scenes)), replace=False))
        groups.append({"generator": generator, "room_type": room, "methods": methods, "available": len(scenes),
                       "scenes": len(drawn)})
        for k in drawn:
            scene = scenes[k]
            order = np.random.default_rng([config.seed, zlib.crc32(f"{generator}/{room}/{scene}".encode())]
                                          ).permutation(len(methods))
            chosen.append({"generator": generator, "room_type": room, "scene_id": scene,
                           "scene_index": int(rows[INPUT, scene]["scene_index"]),
                           "order": [methods[i] for i in order], "rows": rows})
    # Set numbers in one order drawn over the whole study: a set's number tells nothing of its room.
    shuffled = np.random.default_rng([config.seed, len(chosen)]).permutation(len(chosen))
    sources: dict[str, object] = {}
    sets = []
    for number, k in enumerate(tqdm(shuffled, desc="study sets", unit="set", disable=not show_progress), start=1):
        entry = chosen[k]
        set_id = f"s{number:03d}"
        scenes = [_result_scene(entry, method, library, sources, seeds) for method in entry["order"]]
        corners = np.array([c for s in scenes for c in scene_extent(s, library.parts)])
        lo, hi = corners.min(axis=0) - config.margin, corners.max(axis=0) + config.margin
        images, digests = [], []
        for letter, scene in zip(string.ascii_uppercase, scenes):
            name = f"images/{set_id}-{letter}.png"
            path = out / name
            if path.is_file():  # a make interrupted before: drawing is deterministic
                data = path.read_bytes()
            else:
                data = plain_png(scene, library.parts, lo, hi, config.pixels_per_metre)
                write_bytes_atomic(path, data)
            images.append(name)
            digests.append(hashlib.sha256(data).digest())
        sets.append({"id": set_id, "set": hashlib.sha256(b"".join(digests)).hexdigest()[:16],
                     **{key: entry[key] for key in ("generator", "room_type", "scene_id", "scene_index", "order")},
                     "images": images})
    study = hashlib.sha256(json.dumps({"criteria": [c.name for c in config.criteria],
                                       "sets": [s["set"] for s in sets]}).encode()).hexdigest()[:16]
    key = {"format": KEY_FORMAT, "study": study, "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
           "command": command, "runs": [str(r) for r in runs],
           "config": {**asdict(config), "criteria": [asdict(c) for c in config.criteria]},
           "groups": groups, "sets": sets}
    _write_page(out, study, config, sets)
    write_text_atomic(out / "key.json", json.dumps(key, indent=2) + "\n")
    return key


def _result_scene(entry: dict, method: str, library: AssetLibrary, sources: dict, seeds: dict):
    """The input scene made again by its source, or an agent's result from its run."""
    row = entry["rows"][method, entry["scene_id"]]
    if method != INPUT:
        return load_scene(Path(row["run"]) / "scenes" / f"{entry['scene_id']}.json", asset_ids=library.ids)
    generator = entry["generator"]
    if generator not in sources:
        sources[generator] = make_source(generator, library)
    scene = sources[generator].scene(entry["room_type"], seeds[row["run"]], int(row["scene_index"]))
    if scene.id != entry["scene_id"]:
        raise InputError(f"{generator} makes {scene.id} where the runs' input was {entry['scene_id']}: "
                         "the source is not the one the runs used")
    return scene


def _write_page(out: Path, study: str, config: StudyConfig, sets: list[dict]) -> None:
    """The page's files with the sets it shows: pictures and hashes, no key."""
    page = {"format": PAGE_FORMAT, "study": study, "criteria": [asdict(c) for c in config.criteria],
            "sets": [{"id": s["id"], "set": s["set"], "images": s["images"]} for s in sets]}
    folder = resources.files("haisor_bench.study") / "page"
    for name in PAGE_FILES:
        text = (folder / name).read_text(encoding="utf-8")
        if name == "index.html":
            text = text.replace(STUDY_PLACEHOLDER, json.dumps(page).replace("</", "<\\/"))
        write_text_atomic(out / name, text)
