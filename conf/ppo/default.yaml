# PPO baseline (pushpath.baselines.ppo): stable-baselines3 2.9 with VecNormalize (obs, reward).
defaults:
  - schema
  - _self_

max_episodes: 1000  # decided here: eNAC's budget, the smaller one (comparisons censor at it)
n_seeds: 30  # issue 11: as many seeds per condition as the agents (docs/design.md's 30)
search_seeds: [1000, 1001, 1002]  # decided here: 3 seeds apart from the comparison's 0..29 (search within ~5 min)
# rollout_episodes and learning_rate: the best of the search (results/ppo_search/tables/ppo_search.csv, from
# python -m pushpath.baselines.ppo_search -m ppo.learning_rate=3e-4,1e-3,3e-3,1e-2
# ppo.rollout_episodes=10,20 on search_seeds, both conditions): score 0.62 (next 0.54).
rollout_episodes: 20  # searched {10, 20} (>= 50 updates): 20 x 12 = 240 steps, 50 updates
batch_size: 60  # decided here: 5 episodes' steps, divides the 240 (and 120) of a rollout
n_epochs: 10  # SB3 default
learning_rate: 3.0e-3  # searched {3e-4 (SB3 default), 1e-3, 3e-3, 1e-2}
gamma: 1.0  # decided here: the env's rewards already carry the study's discount; their sum is the return
gae_lambda: 0.95  # SB3 default
clip_range: 0.2  # SB3 default
ent_coef: 0.0  # SB3 default
