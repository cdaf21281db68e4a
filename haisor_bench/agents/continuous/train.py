"""``train continuous``: the recipe that makes the shipped continuous agents (``sac`` is the
algorithm). It trains on HAISOR's rooms (the ATISS and Sync2Gen generators' rooms and the
data's perturbed rooms, at the agents' room seed) with HAISOR's demonstrator, the heuristic,
whose 0.1 m moves it takes as continuous actions."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

from haisor_bench.agents.continuous.agent import DiscreteDemonstrator, continuous_checkpoint
from haisor_bench.agents.continuous.config import ActorCriticConfig, SACTrainConfig
from haisor_bench.agents.continuous.networks import save_actor_critic
from haisor_bench.agents.continuous.sac import SACLearner
from haisor_bench.agents.haisor.train import HaisorTrainer, add_agent_training_options, make_demonstrator
from haisor_bench.agents.settings import parse_agent_args
from haisor_bench.env import EnvConfig, RewardConfig
from haisor_bench.errors import InputError
from haisor_bench.metrics import Rationality
from haisor_bench.metrics.rationality import checkpoint_path
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training import TrainContext, Trainer, TrainFiles, fit_configs, register_trainer
from haisor_bench.training.heldout import refuse_held_out
from haisor_bench.typed import dataclass_from_mapping


@register_trainer("continuous")
class ContinuousTrainer(Trainer):
    """The continuous agent's actor-critic of one room type."""

    description = "the continuous agent (hybrid soft actor-critic on HAISOR's GCN, --agent continuous)"
    examples = ("train continuous --room bedroom --out assets/checkpoints",
                "train continuous --room livingroom --set imitation_steps=0 --out DIR")

    def add_arguments(self, parser) -> None:
        parser.description = ("Train the continuous agent's actor-critic of one room type on HAISOR's rooms (the "
                              "ATISS and Sync2Gen generators' and the perturbed rooms of --data), the heuristic's "
                              "moves as demonstrations first.")
        parser.add_argument("--room", required=True, choices=ROOM_TYPES,
                            help="the room type the agent acts in (one network per room type)")
        add_agent_training_options(parser, SACTrainConfig,
                                   "the discrete-task agent whose moves are the first steps")

    def run(self, args, ctx: TrainContext) -> Path:
        if ctx.data.procedural:
            refuse_held_out(args.seed, "train continuous")
        fields = {"env_steps": args.env_steps, "pool_rooms": args.pool, "seed": args.seed,
                  **parse_agent_args(args.set)}
        cfg = dataclass_from_mapping(SACTrainConfig, fields, "train continuous --set")
        if cfg.env_steps < cfg.steps_per_round or cfg.pool_rooms < 1 or cfg.n_step < 1 or cfg.initial_alpha <= 0:
            raise InputError(f"train continuous: --env-steps ≥ {cfg.steps_per_round}, --pool ≥ 1, --set n_step ≥ 1 "
                             "and --set initial_alpha > 0")
        net_cfg = ActorCriticConfig()
        out = continuous_checkpoint(args.room, ctx.out)
        pool, val, details = HaisorTrainer.rooms(args, ctx, cfg)
        discrete, demonstrator_args = make_demonstrator(args)
        demonstrator = DiscreteDemonstrator(discrete)
        env_config, reward = EnvConfig(manip="kinematic"), RewardConfig()
        ctx.data.require_same(checkpoint_path(args.room, "A", args.checkpoints), "regressor A")
        rationality = Rationality("A", args.checkpoints)
        files = TrainFiles(out)
        result = fit_configs(lambda: SACLearner(pool, val, cfg, net_cfg, env_config, reward, demonstrator,
                                                ctx.library, rationality, ctx.executor),
                             net_cfg, cfg, files=files, progress=ctx.progress, log=ctx.log)
        save_actor_critic(out, result.model, args.room, {"train_config": asdict(cfg)})
        best = result.best
        data = ctx.data.entry(args.room, {"train": [s.id for s in pool], "val": [s.id for s in val]},
                              demonstrator={"agent": args.demonstrator, "settings": demonstrator_args}, **details)
        metrics = {k: best[k] for k in best if k.startswith("val_")}
        manifest = ctx.record(out, args.seed, data, {"network": asdict(net_cfg), "training": asdict(cfg),
                                                      "reward": asdict(reward)}, result, metrics)
        files.state.unlink(missing_ok=True)
        print(f"continuous {args.room}s, kept round {result.best_epoch}: validation return {best['val_return']:.1f}, "
              f"collision {best['val_collision']:.2f}, free space {best['val_free_space']:.3f}, "
              f"manipulation {best['val_manipulation']:.3f}, accuracy {best['val_accuracy']:.1f}, "
              f"{best['val_moves']:.1f} moves over {best['val_distance']:.2f} m")
        print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB), {files.curves}, {files.history}; "
              f"recorded in {manifest}")
        return out
