"""``train haisor``: the recipe that makes the shipped HAISOR Q-networks (``dqn`` is the
algorithm). It picks the training and validation rooms (the ATISS and Sync2Gen generators'
rooms and the data's perturbed rooms, at the agents' room seed: never a held-out seed, never
a test split), the demonstrator and the reward's regressors, trains, saves and records."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

from haisor_bench.agents.haisor.agent import VARIANTS, qnet_checkpoint
from haisor_bench.agents.haisor.config import HaisorTrainConfig, QNetConfig
from haisor_bench.agents.haisor.dqn import DQNLearner
from haisor_bench.agents.haisor.qnet import save_qnet
from haisor_bench.agents.registry import load_agent
from haisor_bench.agents.settings import make_agent, parse_agent_args
from haisor_bench.env import EnvConfig
from haisor_bench.errors import InputError
from haisor_bench.generators.learned import generator_checkpoint
from haisor_bench.manifest import file_sha256
from haisor_bench.metrics import Rationality
from haisor_bench.metrics.rationality import checkpoint_path
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training import TrainContext, Trainer, TrainFiles, fit_configs, register_trainer
from haisor_bench.training.heldout import AGENT_ROOMS_SEED, refuse_held_out
from haisor_bench.typed import dataclass_from_mapping

GENERATORS = ("atiss", "sync2gen")
"""The generators whose rooms HAISOR trains on, beside the data's perturbed rooms."""
HEURISTIC_DEMONSTRATION = ("choice=deepest",)
"""The heuristic's settings as a demonstrator: its action a function of the state, so that
Eq. 12 can reach 0."""


def add_agent_training_options(parser, config: type, demonstrator: str) -> None:
    """The options every learned agent's recipe shares: its length, pool, demonstrator, the
    rooms' generators, the reward's regressors, and ``--set`` for any field of ``config``."""
    parser.add_argument("--env-steps", type=int, default=config.env_steps,
                        help="environment steps (default: %(default)s)")
    parser.add_argument("--pool", type=int, default=config.pool_rooms,
                        help="training rooms per source (default: %(default)s)")
    parser.add_argument("--demonstrator", default="heuristic", metavar="AGENT",
                        help=f"{demonstrator} (default: heuristic)")
    parser.add_argument("--demonstrator-arg", action="append", default=None, metavar="KEY=VALUE",
                        help=f"a setting of the demonstrator, repeatable (default for the heuristic: "
                             f"{' '.join(HEURISTIC_DEMONSTRATION)}, its state-determined choice)")
    parser.add_argument("--generators", type=Path, default=None, metavar="DIR",
                        help="folder of the atiss-ROOM.pt and sync2gen-ROOM.pt whose rooms it trains on, trained "
                             "on the same --data (default: the shipped ones)")
    parser.add_argument("--checkpoints", type=Path, default=None, metavar="DIR",
                        help="folder of the reward's rationality regressor A, trained on the same --data "
                             "(default: the shipped ones)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help=f"any other field of the training config ({config.__name__}), repeatable "
                             "(default: none)")


def make_demonstrator(args) -> tuple[object, list[str]]:
    """The demonstrator ``--demonstrator`` and ``--demonstrator-arg`` name, and its settings
    as given (the heuristic's state-determined choice by default)."""
    settings = args.demonstrator_arg
    if settings is None:
        settings = list(HEURISTIC_DEMONSTRATION) if args.demonstrator == "heuristic" else []
    return make_agent(load_agent(args.demonstrator), parse_agent_args(settings), "--demonstrator-arg"), settings


@register_trainer("haisor")
class HaisorTrainer(Trainer):
    """The HAISOR Q-network of one room type (or of an ablation's variant)."""

    description = "the HAISOR Q-network (GCN dueling double DQN, --agent haisor)"
    examples = ("train haisor --room bedroom --out assets/checkpoints",
                "train haisor --room livingroom --variant no-il --out assets/checkpoints")

    def add_arguments(self, parser) -> None:
        parser.description = ("Train the HAISOR Q-network of one room type on the rooms of the ATISS and Sync2Gen "
                              "generators and the perturbed rooms of --data (designer by default), with prioritized "
                              "replay and imitation of the heuristic.")
        parser.add_argument("--room", required=True, choices=ROOM_TYPES,
                            help="the room type the network acts in (one network per room type)")
        variants = sorted(v.variant.removeprefix("haisor-") for v in VARIANTS if v.variant != "haisor")
        parser.add_argument("--variant", default=None, choices=variants,
                            help="an ablation of Table 3 that trains differently (default: haisor itself)")
        add_agent_training_options(parser, HaisorTrainConfig, "the agent whose moves are imitated first")

    def run(self, args, ctx: TrainContext) -> Path:
        if ctx.data.procedural:
            refuse_held_out(args.seed, "train haisor")
        name = "haisor" if args.variant is None else f"haisor-{args.variant}"
        agent_cls = next(v for v in VARIANTS if v.variant == name and v.name == name)
        fields = {"env_steps": args.env_steps, "pool_rooms": args.pool, "seed": args.seed,
                  **({"imitation_steps": 0} if name == "haisor-no-il" else {}),
                  **parse_agent_args(args.set)}
        cfg = dataclass_from_mapping(HaisorTrainConfig, fields, "train haisor --set")
        if cfg.env_steps < cfg.steps_per_round or cfg.pool_rooms < 1 or cfg.n_step < 1:
            raise InputError(f"train haisor: --env-steps ≥ {cfg.steps_per_round}, --pool ≥ 1 and --set n_step ≥ 1")
        if name == "haisor-no-il" and cfg.imitation_steps:
            raise InputError("train haisor --variant no-il trains without imitation: leave out --set imitation_steps")
        net_cfg = QNetConfig(gcn=name != "haisor-no-gcn")
        out = qnet_checkpoint(name, args.room, ctx.out)
        pool, val, details = self.rooms(args, ctx, cfg)
        demonstrator, demonstrator_args = make_demonstrator(args)
        env_config = EnvConfig(manip="kinematic")
        ctx.data.require_same(checkpoint_path(args.room, "A", args.checkpoints), "regressor A")
        rationality = Rationality("A", args.checkpoints)
        files = TrainFiles(out)
        result = fit_configs(lambda: DQNLearner(pool, val, cfg, net_cfg, env_config, agent_cls.reward, demonstrator,
                                                ctx.library, rationality, ctx.executor),
                             net_cfg, cfg, files=files, progress=ctx.progress, log=ctx.log)
        save_qnet(out, result.model, args.room, name, {"train_config": asdict(cfg)})
        best = result.best
        data = ctx.data.entry(args.room, {"train": [s.id for s in pool], "val": [s.id for s in val]},
                              demonstrator={"agent": args.demonstrator, "settings": demonstrator_args}, **details)
        metrics = {k: best[k] for k in best if k.startswith("val_")}
        manifest = ctx.record(out, args.seed, data, {"network": asdict(net_cfg), "training": asdict(cfg),
                                                      "reward": asdict(agent_cls.reward), "variant": name},
                              result, metrics)
        files.state.unlink(missing_ok=True)
        print(f"{name} {args.room}s, kept round {result.best_epoch}: validation return {best['val_return']:.1f}, "
              f"collision {best['val_collision']:.2f}, free space {best['val_free_space']:.3f}, "
              f"manipulation {best['val_manipulation']:.3f}, accuracy {best['val_accuracy']:.1f}")
        print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB), {files.curves}, {files.history}; "
              f"recorded in {manifest}")
        return out

    @staticmethod
    def rooms(args, ctx: TrainContext, cfg: HaisorTrainConfig) -> tuple[list, list, dict]:
        """The training pool and the validation rooms, with what the manifest says of them:
        the generators' rooms (as the paper's) and the data's perturbed rooms, at the agents'
        room seed. Designer data: ATISS, Sync2Gen and perturbed designer rooms. A stored
        source: its generators' rooms on the floor plans of its train split (validation: of
        its val split) and its perturbed train (val) rooms; never its test split."""
        generators = {kind: generator_checkpoint(kind, args.room, args.generators) for kind in GENERATORS}
        for kind, path in generators.items():
            ctx.data.require_same(path, f"the {kind} generator")
        if ctx.data.procedural:
            specs = [f"{kind}:{args.generators}" if args.generators else kind for kind in GENERATORS]
            specs.append("perturbed:designer")
            n = cfg.pool_rooms + cfg.val_rooms
            rooms = [ctx.scenes(spec, args.room, AGENT_ROOMS_SEED, list(range(n)), f"{spec} {args.room}s")
                     for spec in specs]
            pool = [s for made in rooms for s in made[:cfg.pool_rooms]]
            val = [s for made in rooms for s in made[cfg.pool_rooms:]]
            described = f"indices 0..{cfg.pool_rooms - 1} of each source; validation indices {cfg.pool_rooms}..{n - 1}"
        else:
            pool, val = [], []
            for split, count, rooms in (("train", cfg.pool_rooms, pool), ("val", cfg.val_rooms, val)):
                for kind, path in generators.items():
                    spec = f"{kind}:{path}@{split}"
                    rooms += ctx.scenes(spec, args.room, AGENT_ROOMS_SEED, list(range(count)),
                                        f"{kind} {args.room}s ({split} floor plans)")
                indices = ctx.data.indices(args.room, split, what="train haisor")[:count]
                rooms += ctx.scenes(f"perturbed:{ctx.data.source_word}", args.room, AGENT_ROOMS_SEED, indices,
                                    f"perturbed {split} {args.room}s")
            specs = [*generators, f"perturbed:{ctx.data.source_word}"]
            described = (f"{cfg.pool_rooms} rooms of each generator on the train split's floor plans and the first "
                         f"{cfg.pool_rooms} train rooms perturbed; validation the same of the val split")
        return pool, val, {"sources": specs, "seed": AGENT_ROOMS_SEED, "description": described,
                           "generators": {kind: file_sha256(path) for kind, path in generators.items()}}

