"""``optimize SCENE.json --agent NAME --out OUT.json``: one scene, with its action log."""

from __future__ import annotations

import json
from pathlib import Path

from haisor_bench.agents import load_agent
from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option, add_checkpoints_option
from haisor_bench.env import EnvConfig, SceneOptEnv
from haisor_bench.errors import InputError
from haisor_bench.metrics import MANIPULATION_LEVELS, Rationality, native_bfloat16
from haisor_bench.scene import load_scene, save_scene
from haisor_bench.scene.io import write_text_atomic


def configure(parser) -> None:
    parser.add_argument("scene", type=Path, metavar="SCENE.json")
    parser.add_argument("--agent", required=True, metavar="NAME")
    parser.add_argument("--out", type=Path, required=True, metavar="OUT.json",
                        help="the optimised scene; the action log goes to OUT.actions.json")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=80)
    parser.add_argument("--manip", choices=MANIPULATION_LEVELS, default="kinematic")
    add_assets_option(parser)
    add_checkpoints_option(parser)


def run(args) -> int:
    if args.out.suffix != ".json":
        raise InputError(f"{args.out}: the output must be a .json file")
    library = AssetLibrary(args.assets)
    scene = load_scene(args.scene, asset_ids=library.ids)
    env = SceneOptEnv(scene=scene, library=library,
                      config=EnvConfig(max_steps=args.steps, manipulation=args.manip),
                      rationality=Rationality("A", args.checkpoints, bfloat16=native_bfloat16()))
    env.reset(seed=args.seed)
    agent = load_agent(args.agent)()
    agent.reset(env, args.seed)
    ids = [o.id for o in scene.objects]
    log = []
    while True:
        action = int(agent.act(env))
        _, reward, terminated, truncated, info = env.step(action)
        i, d = divmod(action, 4)
        log.append({"step": env.steps, "action": action,
                    "object": ids[i] if i < len(ids) else "stop", "direction": ["+x", "-x", "+z", "-z"][d],
                    "reward": reward, "collision": info["collision"], "free_space": info["free_space"],
                    "illegal": info["illegal"]})
        if terminated or truncated:
            break
    save_scene(env.scene, args.out)
    write_text_atomic(args.out.with_suffix(".actions.json"), json.dumps(log, indent=1) + "\n")
    moves = sum(1 for e in log if e["object"] != "stop")
    print(f"{scene.id}: {moves} moves, collision {log[0]['collision'] if log else '-'} → "
          f"{log[-1]['collision']}; wrote {args.out}")
    return 0
