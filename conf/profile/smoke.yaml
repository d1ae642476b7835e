# @package _global_
# Tiny sizes for tests and a quick look: every notebook runs in seconds.
profile:
  name: smoke
n_seeds: 2
grid:
  lengths_mm: [4.0, 8.0]
  theta_step_deg: 60.0
  alpha_step_deg: 60.0
agent:
  max_episodes: 20
metrics:
  eval_episodes: 100
  eval_every: 5
  outcome_horizon: 20
  cem_population: 64
  cem_iterations: 100
  straight_sweep_step_deg: 30.0
  straight_max_pushes: 20
ppo:
  n_seeds: 1
  max_episodes: 20
  rollout_episodes: 5  # 4 updates of 5 episodes (60 steps = one minibatch)
blackbox:
  max_episodes: 20  # the agents' smoke budget: one generation of 13 and a partial one
rbfn:
  centre_counts: [16, 32]
  betas: [1.0, 2.0]
  ridges: [1.0e-4, 1.0e-2]
  folds: 3
  interpolator_smoothings: [0.0, 1.0e-2]
evolution:
  thetas_deg: [-30.0, 30.0]
  alphas_deg: [0.0]
  lengths_mm: [4.0, 10.0]
  roll_alphas_deg: [-30.0, 0.0, 30.0]
  objects: [box, foam]
  tag_angles_deg: [5.0]
  tag_random_poses: 0
robustness:
  pusher_stiffnesses_n_per_m: [300.0, 4000.0]
  objects: [box, foam]
  n_seeds: 2
  offgrid_pushes: 5
  fine_step_deg: 30.0
