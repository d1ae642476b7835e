# Williams' episodic REINFORCE: the study's parameter table, exactly.
defaults:
  - reinforce_schema
  - _self_

name: reinforce
state_dim: 3
action_dim: 2
hidden_units: 8
learning_rate: 0.005
gamma: 0.8
sigma: 0.4
horizon: 12
max_episodes: 2000
# Decided here (not in the slides): the divergence bound. The MLP's weights act on inputs
# in [-1, 1] and produce angles in rad; a norm of 1e3 is far past any meaningful policy.
max_param_norm: 1000.0
# Notebook 04's curve window and sensitivity runs are the report group's (conf/report).
