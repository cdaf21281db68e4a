"""Every constant of the HAISOR agent (paper §6), with the equation it belongs to; the
defaults are the shipped networks' and searches'. Ablations switch fields; they do not fork
code. The reward's constants are ``haisor_bench.env.RewardConfig``'s; why a value is what it
is, and what was measured against it, is in ``docs/haisor.md``."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class QNetConfig:
    """The Q-network of §6.1 (Fig. 6); the defaults are the shipped networks'."""

    hidden: int = 128
    """Width of the object graph's layers and of the heads."""
    part_hidden: int = 32
    """Width of the part graph's layers (Eq. 6), narrower: that graph has ~10× the edges."""
    part_rounds: int = 2
    """Message-passing rounds on the part graph (Eq. 6)."""
    object_rounds: int = 2
    """Message-passing rounds on the object graph after the part features are pooled in (Eq. 7)."""
    gcn: bool = True
    """False: the ablation of §7.4, a plain MLP over the padded, concatenated object features."""


@dataclass(frozen=True)
class SearchConfig:
    """Monte Carlo Tree Search over the learned Q-values (§6.3)."""

    iterations: int = 20
    """Selection–expansion–simulation–back-propagation rounds per action."""
    rollout: int = 20
    """S: steps each simulation runs from the expanded node."""
    exploration: float = 1.4
    """C of the UCT rule R + C·sqrt(ln N / n) (Eq. 13), on rewards normalised per search."""
    widening: float = 1.0
    """w of progressive widening: a node of n visits may have 1 + ⌊n^w⌋ children (1: a new
    action at every visit, as MCTS without widening)."""
    wave: int = 10
    """Simulations stepped together, the Q-network valuing a wave's states in one batch."""
    use_q: bool = True
    """False: pure MCTS (the Table 3 ablation), uniform expansion and random rollouts."""
    search: bool = True
    """False: act greedily on the Q-values (no MCTS; the Table 3 ablation)."""


@dataclass(frozen=True)
class OffPolicyConfig:
    """What every off-policy agent's training reads (``offpolicy.OffPolicyLearner``):
    collection, replay, updates, validation; the defaults are HAISOR's DQN's."""

    env_steps: int = 60_000
    """Environment steps of the whole training (rounds × ``steps_per_round``)."""
    steps_per_round: int = 1000
    """Environment steps collected before each round's updates."""
    updates_per_round: int = 300
    """Gradient updates per round."""
    batch_size: int = 32
    learning_rate: float = 3e-4
    """Adam's step size (3× the paper's era's 1e-4)."""
    weight_decay: float = 1e-5
    gamma: float = 0.95
    """γ of Eq. 11's bootstrap."""
    n_step: int = 1
    r"""n of the n-step return :math:`\sum_{k<n} \gamma^k r_{t+k} + \gamma^n \max Q(s_{t+n})`
    (1: Eq. 11's one-step target; ≥ ``EnvConfig.steps``: the Monte-Carlo return)."""
    replay_capacity: int = 20_000
    """The network's own transitions kept (the ring buffer's), beside the demonstrations."""
    keep_demonstrations: bool = True
    """Demonstrations stay in the replay to the end (DQfD), so Eq. 12 acts to the end."""
    per_alpha: float = 0.4
    """α of prioritized replay (priority |y − Q|^α)."""
    per_beta_start: float = 0.2
    per_beta_end: float = 0.8
    """β of the importance weights, annealed linearly over the training."""
    imitation_steps: int = 20_000
    """The first environment steps, taken by the demonstrator (0: no imitation, Table 3)."""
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
    """torch threads of the learner."""


@dataclass(frozen=True)
class HaisorTrainConfig(OffPolicyConfig):
    """The DQN's training (§6.2): collection, updates (Eq. 11, 12), validation."""

    target_update: int = 100
    """Updates between hard copies of the online network into the target network (Eq. 11)."""
    epsilon_start: float = 0.7
    epsilon_end: float = 0.05
    epsilon_steps: int = 30_000
    """Environment steps over which ε falls from its start to its end, after the imitation."""
    explore_stop: bool = True
    """Whether an ε-random action may be a stop action."""
    margin: float = 5.0
    """c of the large-margin loss (Eq. 12)."""
    margin_weight: float = 1.0
    """λ: weight of Eq. 12's loss beside the TD loss."""
