"""The losses of HAISOR's training (paper §6.2): the double-DQN target (Eq. 11) and the
imitation's large-margin loss (Eq. 12). Pure functions of Q-value tensors."""

from __future__ import annotations

import torch
from torch.nn import functional as F


def double_dqn_target(reward: torch.Tensor, done: torch.Tensor, q_next_online: torch.Tensor,
                      q_next_target: torch.Tensor, gamma: float | torch.Tensor) -> torch.Tensor:
    r"""Eq. 11, the double-DQN target (van Hasselt et al. 2016): the online network picks
    the next action, the target network values it,

    .. math::
        y = r + \gamma\, Q_{target}\big(s', \arg\max_{a'} Q_{online}(s', a')\big)

    and :math:`y = r` where the episode ended (``done``). Masked actions are −∞ in both.
    With n-step returns, ``reward`` is the n steps' discounted sum and ``gamma`` is
    :math:`\gamma^n` per transition.

    Shapes:
        - reward, done: (B,); gamma: a float or (B,); q_next_online, q_next_target: (B, A)
        - output: (B,)
    """
    best = q_next_online.argmax(dim=1, keepdim=True)
    bootstrap = q_next_target.gather(1, best).squeeze(1)
    return reward + gamma * torch.where(done, torch.zeros_like(bootstrap), bootstrap)


def td_loss(q_taken: torch.Tensor, target: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
    """Huber loss of Q(s, a) against the target, weighted by the replay's importance
    weights. Shapes: (B,) each; output a scalar."""
    return (weights * F.smooth_l1_loss(q_taken, target, reduction="none")).mean()


def large_margin_loss(q: torch.Tensor, demo_action: torch.Tensor, margin: float) -> torch.Tensor:
    r"""Eq. 12 (Hester et al. 2018), per demonstrated state:

    .. math::
        L_d = \max_{a'} \big(Q(s, a') + l(a', a_d)\big) - Q(s, a_d), \qquad
        l(a', a_d) = 0 \text{ if } a' = a_d \text{ else } c

    which is 0 once the demonstrated action's value leads every other by the margin ``c``.
    Masked actions (−∞) never count.

    Shapes:
        - q: (B, A); demo_action: (B,)
        - output: (B,)
    """
    bonus = torch.full_like(q, margin).scatter(1, demo_action[:, None], 0.0)
    taken = q.gather(1, demo_action[:, None]).squeeze(1)
    return (q + bonus).max(dim=1).values - taken
