# Peters' episodic Natural Actor-Critic: the study's parameter table, exactly.
defaults:
  - nac_schema
  - _self_

name: nac
state_dim: 3
feature_dim: 10
action_dim: 2
learning_rate: 0.5
gamma: 0.8
sigma: 0.2
horizon: 12
max_episodes: 1000
update: standard  # DESIGN.md: the slide's literal update is dimensionally odd; kept as 'literal'
# Decided here (not in the slides):
# m = 25 episodes per batch: the compatible-function regression R ~ psi^T w + b has
# 2 x 10 + 1 = 21 unknowns, so m must exceed 21 for a well-posed fit without leaning on the
# ridge; 25 is the smallest round number above it and gives 40 updates in 1000 episodes.
batch_size: 25
# lambda added to the mean Fisher <psi psi^T> (whose diagonal is ~ H E[phi^2] / sigma^2, of
# order 1-30 here): negligible against it, but keeps the solves positive definite.
ridge: 1.0e-6
# the divergence bound: W maps features that sum to 1 to angles in rad; 1e3 is far past sane.
max_param_norm: 1000.0
