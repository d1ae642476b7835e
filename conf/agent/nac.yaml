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
update: standard  # docs/design.md: the slide's literal update is dimensionally odd; kept as 'literal'
# Decided here (not in the slides):
# m = 25 episodes per batch: the compatible-function regression R ~ psi^T w + b has
# 2 x 10 + 1 = 21 unknowns, so m must exceed 21 for a well-posed fit without leaning on the
# ridge; 25 is the smallest round number above it and gives 40 updates in 1000 episodes.
batch_size: 25
# lambda added to the mean Fisher <psi psi^T>. The Fisher eigenvalue of feature j's weights is
# about sum_k phi_j(x_k)^2 / sigma^2 over an episode; lambda = 0.01 damps only the weights of
# features an episode barely visits (sum_k phi_j^2 < lambda sigma^2 = 4e-4), whose natural
# gradient is otherwise noise over a near-zero eigenvalue (it made ||W|| random-walk on the
# LQR), and keeps the solves positive definite in a partial batch (m <= 21).
ridge: 0.01
# the divergence bound: W maps features that sum to 1 to angles in rad; 1e3 is far past sane.
max_param_norm: 1000.0
# Notebook 05's curve window and sensitivity runs are the report group's (conf/report).
