"""The HAISOR agent (paper §6): a dueling double DQN on the two-layer scene graph
(``qnet``), trained with prioritized replay (``replay``) and imitation of the heuristic,
acting by Monte Carlo Tree Search over its Q-values."""
