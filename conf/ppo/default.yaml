# PPO baseline (pushpath.baselines.ppo): stable-baselines3 2.9 with VecNormalize (obs, reward).
defaults:
  - schema
  - _self_

max_episodes: 1000  # decided here: eNAC's budget, the smaller one (comparisons censor at it)
n_seeds: 30  # issue 11: as many seeds per condition as the agents (DESIGN.md's 30)
search_seeds: [1000, 1001, 1002]  # decided here: 3 seeds apart from the comparison's 0..29 (search within ~5 min)
rollout_episodes: 20  # issue 11: >= 50 updates in the budget; 20 x 12 = 240 steps, 50 updates
batch_size: 60  # decided here: 5 episodes' steps, divides the 240 (and 120) of a rollout
n_epochs: 10  # SB3 default
learning_rate: 3.0e-4  # SB3 default
gamma: 1.0  # decided here: the env's rewards already carry the study's discount; their sum is the return
gae_lambda: 0.95  # SB3 default
clip_range: 0.2  # SB3 default
ent_coef: 0.0  # SB3 default
