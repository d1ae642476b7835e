# pushpath paths (issue 21): does the push path matter in physics? Learning in the pybullet
# scene, a path search there, the path-dependence map and the time-step study. `settings`
# (src/pushpath/pathstudy/settings.py, one line per field); override with
# settings.<field>=... on the command line, pushpath config overrides beside them.
defaults:
  - pathstudy_schema
  - _self_

settings:
  # the tuned comparison's arms (robustness.reading_arms) and the CMA-ES baseline
  arms: [nac_standard, reinforce_tuned, cmaes]
  conditions: [visual, visual_haptic]
  # decided here: the issue's "at least 10 seeds per arm"; ~30 s of physics per 1000 episodes
  n_seeds: 10
  # decided here: CMA-ES's R_init (the return criterion's reference, not reported here) from
  # two generations instead of metrics.eval_episodes' 1000 physics episodes
  reference_episodes: 26
  # decided here: 300 episodes a run (23 CMA-ES generations of 13 in 24-D), 3 starts per family
  search_episodes: 300
  search_random_starts: 2
  search_sigma0: 0.15
  search_seed: 0
  dependence_paths: 500
  dependence_spread_deg: 30.0
  dependence_seed: 0
  # the scene's 2 ms, one coarser and two finer
  timesteps_s: [0.004, 0.002, 0.001, 0.0005]
  timestep_pushes: 30
  timestep_seed: 0
  n_workers: 0
