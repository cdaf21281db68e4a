"""``optimize SCENE.json --agent NAME --out OUT.json``: one scene, with its action log."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from haisor_bench.agents import agent_name, load_agent, make_agent, make_env, parse_agent_args, prepare, run_episode
from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_agent_options, add_assets_option, add_checkpoints_option, add_env_options
from haisor_bench.env import EnvConfig
from haisor_bench.errors import InputError
from haisor_bench.metrics import Rationality
from haisor_bench.scene import load_scene, save_scene
from haisor_bench.paths import write_text_atomic


def configure(parser) -> None:
    parser.add_argument("scene", type=Path, metavar="SCENE.json", help="the haisor-scene/1 file to optimise")
    add_agent_options(parser)
    parser.add_argument("--out", type=Path, required=True, metavar="OUT.json",
                        help="the optimised scene; the action log goes to OUT.actions.json")
    parser.add_argument("--seed", type=int, default=0, help="seed of the episode (default: 0)")
    add_env_options(parser)
    add_assets_option(parser)
    add_checkpoints_option(parser)


def run(args) -> int:
    if args.out.suffix != ".json":
        raise InputError(f"{args.out}: the output must be a .json file")
    library = AssetLibrary(args.assets)
    scene = load_scene(args.scene, asset_ids=library.ids)
    cls = load_agent(args.agent)
    name = agent_name(cls, args.agent)
    agent = make_agent(cls, parse_agent_args(args.agent_arg), name)
    config = replace(EnvConfig(), steps=args.steps, manip=args.manip, free_space_sampling=args.free_space_sampling,
                     body=args.body)
    env = make_env(agent, scene=scene, library=library, config=prepare(agent, (scene.room_type,), config),
                   rationality=Rationality("A", args.checkpoints))
    episode = run_episode(env, agent, args.seed)
    save_scene(env.scene, args.out)
    write_text_atomic(args.out.with_suffix(".actions.json"), json.dumps(episode.log(), indent=1) + "\n")
    before, after = episode.initial, episode.steps[-1]
    print(f"{scene.id}: {name} made {episode.moves} moves ({episode.stop_reason}), return {episode.total_return:.1f}; "
          f"collision {before['collision']} → {after.collision}, free space {before['free_space']:.3f} → "
          f"{after.free_space:.3f}; wrote {args.out}")
    return 0
