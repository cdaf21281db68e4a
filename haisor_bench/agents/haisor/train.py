"""Training the HAISOR Q-network (paper §6.2) on the shared training loop.

Each round of the loop (an "epoch") first collects experience, then makes gradient updates:

- **Collection.** Several environments step together on rooms of the training pool (the
  ATISS and Sync2Gen generators' rooms and the data's perturbed rooms, at the agents' room
  seed: never a held-out seed, never a test split), with the kinematic proxy in the final
  reward. For the first ``imitation_steps`` steps
  the demonstrator (the heuristic, found like any agent) acts, and its transitions are
  marked as demonstrations; afterwards the network acts ε-greedily, ε falling linearly.
  A transition carries the discounted rewards of its next ``n_step`` steps (1: Eq. 11's
  one-step target).
  Every episode a round starts is finished in that round, so a round's end is a clean
  state to save and resume from.
- **Updates.** Batches from the prioritized replay (α, β annealed) are fitted to the
  double-DQN target (Eq. 11) with a Huber loss weighted by the importance weights; on
  demonstrations the large-margin loss (Eq. 12) is added. The target network is a hard
  copy every ``target_update`` updates; the priorities become |y − Q|.
- **Validation** every few rounds: the network acts greedily (no search) on a fixed set of
  rooms, and the return and the four metrics (collision, free space, kinematic
  manipulation, accuracy) go into the history; the weights of the best mean return are kept.
"""

from __future__ import annotations

import copy
from collections import deque
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import torch

from haisor_bench.agents.episode import run_episode
from haisor_bench.agents.haisor.agent import VARIANTS, qnet_checkpoint
from haisor_bench.agents.haisor.config import QNetConfig
from haisor_bench.agents.haisor.losses import double_dqn_target, large_margin_loss, td_loss
from haisor_bench.agents.haisor.qnet import QEvaluator, collate, make_qnet, observation_data, save_qnet
from haisor_bench.agents.haisor.replay import PrioritizedReplay
from haisor_bench.agents.registry import load_agent
from haisor_bench.agents.settings import make_agent, parse_agent_args
from haisor_bench.assets import AssetLibrary
from haisor_bench.env import EnvConfig, RewardConfig, SceneOptEnv
from haisor_bench.errors import InputError
from haisor_bench.generators.learned import generator_checkpoint
from haisor_bench.manifest import file_sha256
from haisor_bench.metrics import Rationality, compute_metrics, native_bfloat16
from haisor_bench.metrics.rationality import checkpoint_path
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training import Learner, TrainContext, Trainer, TrainFiles, fit_configs, register_trainer
from haisor_bench.training.heldout import AGENT_ROOMS_SEED, refuse_held_out
from haisor_bench.typed import dataclass_from_mapping

GENERATORS = ("atiss", "sync2gen")
"""The generators whose rooms HAISOR trains on, beside the data's perturbed rooms."""
HEURISTIC_DEMONSTRATION = ("choice=deepest",)
"""The heuristic's settings as a demonstrator: its action a function of the state, so that
Eq. 12 can reach 0. With the random choice its expected value is at least c wherever the
demonstrator draws among several pairs."""


@dataclass(frozen=True)
class HaisorTrainConfig:
    """The DQN's training (§6.2); the starting values of the paper's era of research code,
    tuned where recorded."""

    env_steps: int = 60_000
    """Environment steps of the whole training (rounds × steps_per_round, roughly); with the
    updates below, about an hour on 2 cores."""
    steps_per_round: int = 1000
    """Environment steps collected before each round's updates."""
    updates_per_round: int = 300
    batch_size: int = 32
    learning_rate: float = 3e-4
    """3 × the paper's era's 1e-4: at 1e-4 the large-margin loss had not moved after 1,600
    updates (the Q-values' spread grows too slowly to open a margin of 5)."""
    weight_decay: float = 1e-5
    gamma: float = 0.95
    """The Q-learning discount of Eq. 11's bootstrap."""
    n_step: int = 1
    r"""Steps of reward summed before the bootstrap (DQfD's n-step return): a transition's
    reward is :math:`\sum_{k<n} \gamma^k r_{t+k}` and Eq. 11 bootstraps with
    :math:`\gamma^n Q(s_{t+n}, \cdot)`, or ends at the episode's end. The final reward
    reaches a state n steps before the end in one update; n ≥ ``EnvConfig.steps`` is the
    Monte-Carlo return."""
    target_update: int = 100
    """Updates between hard copies of the online network into the target network."""
    replay_capacity: int = 20_000
    """The network's own transitions kept (the ring buffer's), beside the demonstrations."""
    keep_demonstrations: bool = True
    """Demonstrations stay in the replay for the whole training, as DQfD keeps its
    demonstration data, so the large-margin loss (Eq. 12) acts to the end. Overwritten by
    the ring (the first trainings here), they were gone after 30,000 steps, the margin loss
    fell to 0 and the greedy policy collapsed to stopping at once (validation moves 0)."""
    per_alpha: float = 0.4
    """α of prioritized replay."""
    per_beta_start: float = 0.2
    per_beta_end: float = 0.8
    """β of the importance weights, annealed linearly over the training."""
    epsilon_start: float = 0.7
    epsilon_end: float = 0.05
    epsilon_steps: int = 30_000
    """Environment steps over which ε falls from its start to its end."""
    explore_stop: bool = True
    """Whether an ε-random action may be a stop action. With it, a random action stops the
    episode with probability about 1/(n + 1): with the shipped bedroom network at ε = 0.7,
    episodes end after 9 steps on average (55 at ε = 0.05; 1,000 steps on 30 pool rooms).
    Without it, random actions only move furniture (59 steps at ε = 0.7) and an episode
    ends when the network stops it or at truncation."""
    imitation_steps: int = 20_000
    """The first environment steps, taken by the demonstrator (0: no imitation). At 10,000
    (3,000 updates) the margin loss had fallen only from 5.0 to about 4.3 when the network's
    own transitions began to fill the replay."""
    margin: float = 5.0
    """c of the large-margin loss (Eq. 12)."""
    margin_weight: float = 1.0
    """Weight of the large-margin loss beside the TD loss."""
    clip_grad_norm: float = 10.0
    parallel_envs: int = 8
    """Environments stepping together, so the network acts on a batch."""
    pool_rooms: int = 150
    """Training rooms per source (ATISS, Sync2Gen, perturbed designer)."""
    val_rooms: int = 4
    """Validation rooms per source."""
    val_every: int = 5
    """Rounds between validations."""
    seed: int = 0
    threads: int = 2


@dataclass
class Transition:
    state: object  # SceneGraphData
    action: int
    reward: float
    """The n-step return: the rewards of the ``n_step`` steps from ``state``, discounted."""
    next_state: object  # SceneGraphData (the state itself when done)
    done: bool
    demo: bool
    discount: float
    """γ^k for the k steps to ``next_state`` (Eq. 11's bootstrap factor)."""


@dataclass(frozen=True)
class RolloutSetup:
    """What a rollout worker builds its environments from (it travels to other processes)."""

    envs: int
    env_config: EnvConfig
    reward: RewardConfig
    demonstrator: object
    scene: object
    """A room to build the environments on before their first reset."""
    library_dir: str
    rationality: object
    """The reward's regressors (``Rationality``), loaded again where the worker runs."""


class RolloutWorker:
    """Environments of the collection that live in one worker, addressed by slot: they
    step there and send back what the learner stores (SB3's vectorized environment: one
    call per lockstep step for all of a worker's environments)."""

    def __init__(self, setup: RolloutSetup, library=None, rationality=None):
        library = AssetLibrary(Path(setup.library_dir)) if library is None else library
        rationality = setup.rationality if rationality is None else rationality
        self.envs = [SceneOptEnv(scene=setup.scene, library=library, config=setup.env_config, reward=setup.reward,
                                 rationality=rationality) for _ in range(setup.envs)]
        self.demonstrator = setup.demonstrator
        self.demonstrators: list = [None] * setup.envs  # kept across episodes, as the environments are

    def reset(self, jobs: list[tuple[int, tuple]]) -> list:
        """``(slot, (scene, seed, demonstrator seed or None))`` each: the first observations."""
        out = []
        for slot, (scene, seed, demo_seed) in jobs:
            env = self.envs[slot]
            obs, _ = env.reset(seed=seed, options={"scene": scene})
            out.append(observation_data(obs, env.action_mask()))
            if demo_seed is not None:
                self.demonstrators[slot] = copy.copy(self.demonstrator)
                self.demonstrators[slot].reset(env, demo_seed)
        return out

    def step(self, jobs: list[tuple[int, int | None]]) -> list:
        """``(slot, action, or None for the demonstrator's)`` each: ``(action, reward, done,
        next observation or None when done)``."""
        out = []
        for slot, action in jobs:
            env = self.envs[slot]
            action = int(self.demonstrators[slot].act(env)) if action is None else action
            obs, reward, terminated, truncated, _ = env.step(action)
            done = terminated or truncated
            nxt = None if done else observation_data(obs, env.action_mask())
            out.append((action, float(reward), done, nxt))
        return out


def _start_worker(setup: RolloutSetup) -> RolloutWorker:
    torch.set_num_threads(1)  # a worker is one core
    return RolloutWorker(setup)


def _reset(worker: RolloutWorker, jobs: list) -> list:
    return worker.reset(jobs)


def _step(worker: RolloutWorker, jobs: list) -> list:
    return worker.step(jobs)


class _InProcess:
    """One rollout worker in this process, as a group of one."""

    size = 1

    def __init__(self, worker: RolloutWorker):
        self.worker = worker

    def call(self, fn, args: list) -> list:
        return [fn(self.worker, args[0])]

    def close(self) -> None:
        pass


class _Envs:
    """The collection's environments over a group of rollout workers: environment ``i``
    is slot ``i // size`` of worker ``i % size``; a call goes to every worker at once."""

    def __init__(self, group, count: int):
        self.group, self.count = group, count

    def call(self, fn, jobs: dict[int, object]) -> dict[int, object]:
        """``jobs`` by environment index; the answers by environment index."""
        size = self.group.size
        indices = [[i for i in jobs if i % size == w] for w in range(size)]
        answers = self.group.call(fn, [[(i // size, jobs[i]) for i in worker] for worker in indices])
        return {i: answer for worker, worker_answers in zip(indices, answers) for i, answer in zip(worker, worker_answers)}


class DQNLearner(Learner):
    """A dueling double DQN with prioritized replay and imitation, as a ``Learner``.

    The collection's environments step in rollout workers: in this process with one worker,
    otherwise in the executor's actors (local processes or a Ray cluster). The learner
    draws every random number and takes every decision of the collection itself, so the
    training is the same whatever the number of workers."""

    monitor = "val_return"
    maximize = True

    def __init__(self, pool: list, val: list, cfg: HaisorTrainConfig, net_cfg: QNetConfig, env_config: EnvConfig,
                 reward: RewardConfig, demonstrator, library, rationality, executor=None):
        self.model = make_qnet(net_cfg, env_config.max_objects)
        self.target = copy.deepcopy(self.model)
        self.cfg, self.pool, self.val = cfg, pool, val
        self.epochs = max(1, cfg.env_steps // cfg.steps_per_round)
        self.steps_per_epoch, self.val_every = cfg.updates_per_round, cfg.val_every
        self.learning_rate, self.weight_decay, self.clip_grad_norm = cfg.learning_rate, cfg.weight_decay, \
            cfg.clip_grad_norm
        self.title = "haisor: DQN"
        demonstrations = cfg.imitation_steps + cfg.parallel_envs if cfg.keep_demonstrations else 0
        self.replay = PrioritizedReplay(cfg.replay_capacity + demonstrations, cfg.per_alpha)
        self.template = SceneOptEnv(scene=pool[0], library=library, config=env_config, reward=reward,
                                    rationality=rationality)
        self.rollout = RolloutSetup(cfg.parallel_envs, env_config, reward, demonstrator, pool[0],
                                    str(library.directory), rationality)
        self.executor = executor
        self.envs: _Envs | None = None
        self.library, self.rationality = library, rationality
        self.env_steps = self.updates = 0
        self.returns: list[float] = []
        self.td: list[float] = []

    def _workers(self) -> _Envs:
        """The rollout workers, started at the first collection (a resumed training starts
        them again)."""
        if self.envs is None:
            workers = min(self.executor.workers if self.executor else 1, self.cfg.parallel_envs)
            if workers == 1:
                group = _InProcess(RolloutWorker(self.rollout, self.library, self.rationality))
            else:
                slots = -(-self.cfg.parallel_envs // workers)
                group = self.executor.actors(workers, _start_worker, replace(self.rollout, envs=slots))
            self.envs = _Envs(group, self.cfg.parallel_envs)
        return self.envs

    def end(self) -> None:
        if self.envs is not None:
            self.envs.group.close()
            self.envs = None

    # -- collection ---------------------------------------------------------------------
    def epsilon(self) -> float:
        cfg = self.cfg
        progress = min(1.0, max(0, self.env_steps - cfg.imitation_steps) / max(1, cfg.epsilon_steps))
        return cfg.epsilon_start + (cfg.epsilon_end - cfg.epsilon_start) * progress

    def start_epoch(self, epoch: int, rng: np.random.Generator) -> None:
        """Collect a round of experience: episodes on random pool rooms, to their end."""
        envs = self._workers()
        target = self.env_steps + self.cfg.steps_per_round
        state = envs.call(_reset, {i: self._begin(rng) for i in range(envs.count)})
        returns = dict.fromkeys(state, 0.0)
        recent = {i: deque() for i in state}  # each environment's steps whose n-step return is not complete
        live = list(state)
        while live:
            demo = self.env_steps < self.cfg.imitation_steps
            actions = self._actions([state[i] for i in live], rng, demo)
            results = envs.call(_step, dict(zip(live, actions)))
            still, begins = [], {}
            for i in live:
                action, reward, done, nxt = results[i]
                returns[i] += reward
                nxt = state[i] if done else nxt
                recent[i].append((state[i], action, reward, demo))
                self._store(recent[i], nxt, done)
                self.env_steps += 1
                state[i] = nxt
                if not done:
                    still.append(i)
                else:
                    self.returns.append(returns[i])
                    if self.env_steps < target:
                        begins[i] = self._begin(rng)
                        returns[i] = 0.0
                        still.append(i)
            state.update(envs.call(_reset, begins) if begins else {})
            live = still
        self.model.train()

    def _store(self, recent: deque, nxt, done: bool) -> None:
        """Store the transitions of ``recent`` (an environment's latest steps, oldest first)
        whose n-step return is complete: the oldest once it has ``n_step`` steps, all of them
        when the episode has ended (each then its own state as the next)."""
        cfg = self.cfg
        while recent and (done or len(recent) == cfg.n_step):
            s, action, ret, demo = recent[0]
            discount = cfg.gamma
            for _, _, reward, _ in list(recent)[1:]:
                ret += discount * reward
                discount *= cfg.gamma
            self.replay.add(Transition(s, action, ret, s if done else nxt, done, demo, discount),
                            keep=demo and cfg.keep_demonstrations)
            recent.popleft()

    def _begin(self, rng: np.random.Generator) -> tuple:
        """An episode's start: a pool room, the episode's seed and, while imitating, the
        demonstrator's seed."""
        scene = self.pool[int(rng.integers(len(self.pool)))]
        seed = int(rng.integers(2**31))
        demo_seed = int(rng.integers(2**31)) if self.env_steps < self.cfg.imitation_steps else None
        return scene, seed, demo_seed

    def _actions(self, states: list, rng: np.random.Generator, demo: bool) -> list[int | None]:
        """The network's ε-greedy actions; ``None`` each (the demonstrator's) while imitating."""
        if demo:
            return [None] * len(states)
        self.model.eval()
        with torch.inference_mode():
            q = self.model(collate(states)).numpy()
        out = []
        for data, values in zip(states, q):
            if rng.random() < self.epsilon():
                legal = np.flatnonzero(data.mask[0].numpy())
                if not self.cfg.explore_stop:
                    moves = legal[legal < self.template.per_object * data.x_obj.size(0)]
                    legal = moves if len(moves) else legal
                out.append(int(rng.choice(legal)))
            else:
                out.append(int(np.argmax(values)))
        return out

    # -- updates --------------------------------------------------------------------------
    def training_step(self, epoch: int, step: int, rng: np.random.Generator):
        cfg = self.cfg
        progress = min(1.0, self.env_steps / max(1, cfg.env_steps))
        beta = cfg.per_beta_start + (cfg.per_beta_end - cfg.per_beta_start) * progress
        sample = self.replay.sample(cfg.batch_size, beta, rng)
        items = sample.items
        reward = torch.tensor([t.reward for t in items], dtype=torch.float32)
        done = torch.tensor([t.done for t in items])
        discount = torch.tensor([t.discount for t in items], dtype=torch.float32)
        action = torch.tensor([t.action for t in items])
        demo = torch.tensor([t.demo for t in items], dtype=torch.float32)
        q = self.model(collate([t.state for t in items]))
        q_taken = q.gather(1, action[:, None]).squeeze(1)
        with torch.no_grad():
            nxt = collate([t.next_state for t in items])
            target = double_dqn_target(reward, done, self.model(nxt), self.target(nxt), discount)
        loss_td = td_loss(q_taken, target, torch.from_numpy(sample.weights).float())
        loss_margin = (demo * large_margin_loss(q, action, cfg.margin)).sum() / demo.sum().clamp(min=1.0)
        self.replay.update_priorities(sample.indices, (target - q_taken).detach().numpy())
        self.updates += 1
        if self.updates % cfg.target_update == 0:
            self.target.load_state_dict(self.model.state_dict())
        loss = loss_td + cfg.margin_weight * loss_margin
        return loss, {"td_loss": loss_td.item(), "margin_loss": loss_margin.item()}

    # -- validation -----------------------------------------------------------------------
    def validate(self, epoch: int) -> dict[str, float]:
        greedy = _Greedy(QEvaluator(self.model))
        rows = []
        for k, scene in enumerate(self.val):
            env = replace_env(self.template, scene)
            episode = run_episode(env, greedy, seed=k)
            metrics = compute_metrics(env.scene, manip="kinematic", library=self.library)
            rows.append((episode.total_return, metrics["collision"], metrics["free_space"],
                         metrics["movable_manipulation"], metrics["accuracy"], episode.moves))
        self.model.train()
        ret, col, fs, manip, acc, moves = zip(*rows)
        recent = self.returns[-100:]
        return {"train_return": float(np.mean(recent)) if recent else float("nan"),
                "val_return": float(np.mean(ret)), "val_collision": float(np.mean(col)),
                "val_free_space": float(np.mean(fs)),
                "val_manipulation": float(np.mean([m for m in manip if m is not None] or [np.nan])),
                "val_accuracy": float(np.mean(acc)), "val_moves": float(np.mean(moves)),
                "epsilon": self.epsilon(), "env_steps": float(self.env_steps)}

    def extra_state(self) -> dict:
        return {"target": self.target.state_dict(), "replay": self.replay, "env_steps": self.env_steps,
                "updates": self.updates, "returns": self.returns}

    def load_extra_state(self, state: dict) -> None:
        self.target.load_state_dict(state["target"])
        self.replay, self.env_steps, self.updates = state["replay"], state["env_steps"], state["updates"]
        self.returns = state["returns"]


class _Greedy:
    """Acts on the network's best Q-value (validation)."""

    def __init__(self, q: QEvaluator):
        self.q = q

    def reset(self, env, seed: int) -> None:
        pass

    def act(self, env) -> int:
        return int(np.argmax(self.q([env])[0]))


def replace_env(template: SceneOptEnv, scene) -> SceneOptEnv:
    """A fresh environment on ``scene`` with ``template``'s configuration."""
    return SceneOptEnv(scene=scene, library=template.library, config=template.config, reward=template.reward_config,
                       rationality=template.rationality)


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
        parser.add_argument("--room", required=True, choices=ROOM_TYPES, help="the room type the network acts in (one network per room type)")
        variants = sorted(v.variant.removeprefix("haisor-") for v in VARIANTS if v.variant != "haisor")
        parser.add_argument("--variant", default=None, choices=variants,
                            help="an ablation of Table 3 that trains differently (default: haisor itself)")
        parser.add_argument("--env-steps", type=int, default=HaisorTrainConfig.env_steps,
                            help="environment steps (default: %(default)s)")
        parser.add_argument("--pool", type=int, default=HaisorTrainConfig.pool_rooms,
                            help="training rooms per source (default: %(default)s)")
        parser.add_argument("--demonstrator", default="heuristic", metavar="AGENT",
                            help="the agent whose moves are imitated first (default: heuristic)")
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
                            help="any other field of the training config (HaisorTrainConfig), repeatable (default: none)")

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
        demonstrator_args = args.demonstrator_arg
        if demonstrator_args is None:
            demonstrator_args = list(HEURISTIC_DEMONSTRATION) if args.demonstrator == "heuristic" else []
        demonstrator = make_agent(load_agent(args.demonstrator), parse_agent_args(demonstrator_args),
                                  "--demonstrator-arg")
        env_config = EnvConfig(manip="kinematic")
        ctx.data.require_same(checkpoint_path(args.room, "A", args.checkpoints), "regressor A")
        rationality = Rationality("A", args.checkpoints, bfloat16=native_bfloat16())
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

