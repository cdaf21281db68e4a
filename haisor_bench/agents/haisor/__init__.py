"""The HAISOR agent (paper §6): a dueling double DQN on the two-layer scene graph, acting by
Monte Carlo Tree Search over its Q-values. ``config`` holds its constants, ``qnet`` the
network and its scene-graph encoder, ``dqn`` the training algorithm (on ``offpolicy``, the
collection, replay and validation it shares with the continuous agent, with ``replay``,
``losses`` and the ``rollout`` workers), ``mcts`` the search, ``agent`` the agents,
``train`` the ``train haisor`` recipe."""
