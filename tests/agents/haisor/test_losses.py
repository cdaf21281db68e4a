"""Eq. 11 and Eq. 12 on hand-made numbers."""

import math

import torch

from haisor_bench.agents.haisor.losses import double_dqn_target, large_margin_loss

NEG = -math.inf


def test_double_dqn_target_lets_the_online_network_choose_and_the_target_network_value():
    reward = torch.tensor([1.0, 2.0, 3.0])
    done = torch.tensor([False, False, True])
    online = torch.tensor([[0.0, 5.0, 1.0], [NEG, 2.0, 3.0], [9.0, 9.0, 9.0]])
    target = torch.tensor([[7.0, -1.0, 10.0], [NEG, 4.0, 0.5], [100.0, 100.0, 100.0]])
    y = double_dqn_target(reward, done, online, target, gamma=0.5)
    # Online picks action 1 (value 5), the target values it −1: 1 + 0.5·(−1). Not the target's own max 10.
    assert y.tolist() == [0.5, 2.0 + 0.5 * 0.5, 3.0]


def test_large_margin_loss_is_zero_once_the_demonstration_leads_by_the_margin():
    q = torch.tensor([[1.0, 3.0, 2.0, NEG], [10.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    demo = torch.tensor([1, 0, 2])
    loss = large_margin_loss(q, demo, margin=5.0)
    # Row 0: max(1 + 5, 3 + 0, 2 + 5) − 3 = 4. Row 1: the demo leads by 10 ≥ 5: max(10, 5, 5, 5) − 10 = 0.
    # Row 2: all equal: 0 + 5 − 0 = 5.
    assert loss.tolist() == [4.0, 0.0, 5.0]
