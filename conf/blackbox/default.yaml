# Black-box baseline (pushpath.baselines.blackbox): CMA-ES (cma 4.6) over the 12-direction
# open-loop sequence, 24 numbers in [-1, 1] mapped linearly onto the action box, x0 = 0
# (the straight push, as eNAC's W = 0). One learner per condition and seed (n_seeds, seed + i).
defaults:
  - schema
  - _self_

max_episodes: 1000  # decided here: eNAC's budget (as ppo.max_episodes); every candidate is an episode
# decided here: cma's guideline, sigma0 about a quarter of the search domain's width (2 here),
# which is also the CEM optimum's initial std (metrics.cem_init_std: +-30 deg on a +-60 deg box)
sigma0: 0.5
# cma's default 4 + floor(3 ln 24) = 13: no reason to depart from it; 1000 episodes give
# 76 generations and a partial 77th of 12 candidates (run, logged, not told)
popsize: 0
