# PPO baseline (pushpath.baselines.ppo): stable-baselines3 2.9 defaults except n_steps.
defaults:
  - schema
  - _self_

max_episodes: 1000  # decided here: eNAC's budget, the smaller one (comparisons censor at it)
n_seeds: 5  # decided here: ~10 s per learner on one core; 5 x 2 conditions on 2 workers ~ 1 min
rollout_episodes: 160  # decided here: n_steps = 160 * 12 = 1920 ~ SB3's 2048, whole episodes, 30 x 64
batch_size: 64  # SB3 default
n_epochs: 10  # SB3 default
learning_rate: 3.0e-4  # SB3 default
gamma: 0.99  # SB3 default
gae_lambda: 0.95  # SB3 default
clip_range: 0.2  # SB3 default
ent_coef: 0.0  # SB3 default
