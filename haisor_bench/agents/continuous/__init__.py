"""The continuous agent (the paper's §8 (1)): a hybrid soft actor-critic on HAISOR's
scene-graph GCN, acting in the continuous task."""
