"""Every constant of the HAISOR agent (paper §5.2, §6), with the equation it belongs to.
Ablations and tuning switch fields; they do not fork code. The reward's constants are
``haisor_bench.env.RewardConfig``'s."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class QNetConfig:
    """The Q-network of §6.1 (Fig. 6); the defaults are the shipped networks'."""

    hidden: int = 128
    """Width of the object graph's layers and of the heads."""
    part_hidden: int = 32
    """Width of the part graph's layers: it has about five times the object graph's nodes and
    ten times its edges, and per-edge work is what a forward pass spends its time on."""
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
    """w of progressive widening: a node of n visits may have 1 + ⌊n^w⌋ children. At 1 a node
    tries a new action at every visit, as MCTS without widening does: 20 iterations value the
    Q-network's 20 best moves, each by its own rollout. At 0.5 the root gets about 5 children
    and the tree goes deeper; on 20 rooms per cell of a development seed (2718) that had
    lower accuracy in every cell (−4.0 to −10.1, all p < 0.05; ``reports/haisor-widening``)."""
    wave: int = 10
    """Simulations stepped together, so that the Q-network values a wave's states in one
    batch; the selections of a wave are made before any of them is valued."""
    use_q: bool = True
    """False: pure MCTS (the Table 3 ablation), uniform expansion and random rollouts."""
    search: bool = True
    """False: act greedily on the Q-values (no MCTS; the Table 3 ablation)."""
