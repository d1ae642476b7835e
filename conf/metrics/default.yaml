defaults:
  - schema
  - _self_

learned_threshold: 0.9  # docs/design.md default
window: 20  # decided here (docs/design.md leaves it to config): 20 episodes smooths sigma-noise, short vs 250-400
eval_episodes: 1000  # decided here: Monte Carlo error of R_init ~ std/32
eval_seed: 0
# The primary criterion (issue 11): the task outcome r_stepV(x_H) of the noise-free policy
# mean, evaluated on a fixed schedule (evaluations are not training episodes).
eval_every: 25  # decided here: eNAC's batch m, so every evaluation sees a fresh policy; 40 in 1000
eval_keep: 2  # decided here: learned = at the threshold and for the next 2 evaluations (50 episodes)
outcome_horizon: 1000  # eNAC's, PPO's and CMA-ES's budget (REINFORCE has 2000): one horizon for all
cem_population: 256  # decided here: batched on the task, ~10x the 24 dimensions
cem_elite_fraction: 0.1  # decided here: 26 elites, a common CEM choice
cem_iterations: 200  # decided here: within 0.5% of the LQR optimum's range (tests/metrics); < 1 s
cem_init_std: 0.5  # decided here: +-30 deg at the start on a +-60 deg box
cem_smoothing: 0.3  # decided here: plain CEM (1.0) stalls on the badly conditioned return
cem_seed: 0
# Notebook 06's sensitivity grid (decided here): the default 0.9 / 20 and a step either side.
sensitivity_thresholds: [0.8, 0.9, 0.95]
sensitivity_windows: [10, 20, 50]
n_transfer: 5  # decided here: pybullet runs about a second a path; 5 seeds x 4 conditions
# The best continuous straight push at P_max in physics (issue 11, metrics/transfer.py), decided
# here: pushes cost ~0.02 s, so a whole-box sweep 3x finer than the grid (625 pushes, ~13 s)
# brackets every basin, then Nelder-Mead refines from the grid's and the sweep's best node
# (on the minor lobe the grid's node sits on the theta = -60 edge and stalls at 1.41 deg; from
# the sweep's node it reaches 1.54 deg).
straight_sweep_step_deg: 5.0
straight_initial_step_deg: 7.5  # half the grid's 15 deg: the simplex spans a grid cell's basin
straight_max_pushes: 150  # 3x what it needed from (45, 0) on the main lobe (~45 pushes)
straight_xatol_deg: 0.05  # a fifth of the AprilTag error's 0.23 deg
straight_fatol_deg: 0.001  # far below every difference the transfer table reports (0.01 deg)
# The claims' statistics (metrics/stats.py, survival.py, paired.py, aggregate.py):
test_alpha: 0.05  # decided here: the conventional level, family-wise by Holm's correction
confidence: 0.95  # decided here: 95% bootstrap CIs and Kaplan-Meier bands
bootstrap_resamples: 9999  # decided here: scipy's default; ~3 s per reading of 4 agents x 30 seeds (benchmarks)
