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
