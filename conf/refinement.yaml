# Issue 22: refine the learned simulator where the learners go. `settings`
# (src/pushpath/refinement/settings.py, one line per field); override with
# settings.<field>=... on the command line, pushpath config overrides (surrogate=gp) beside them.
defaults:
  - refinement_schema
  - _self_

settings:
  # the primary comparison's arms (robustness.reading_arms) under the visual reward
  arms: [nac_standard, reinforce_tuned]
  condition: visual
  # decided here: 5 learners per arm a round (10 learned paths), so that a round takes ~1 min
  n_seeds: 5
  # decided here: up to 4 refits after round 0 (the grid's simulator)
  max_rounds: 4
  # decided here: stop after a round in which no arm's median physics outcome beats that arm's
  # best earlier round by 0.05 deg (a quarter of the AprilTag's mean error, 0.20 deg); per arm,
  # since the arms end about 0.8 deg apart and a pooled median falls between them
  min_improvement_deg: 0.05
  # decided here: +-2.5 deg around the simulator's optimum at P_max (3 x 3 pushes): a sixth of
  # the grid's 15 deg, the scale of the learners' spread and of the optimum's miss (~2 deg)
  neighbourhood_deg: 2.5
  # the issue's target: learned policies within 0.1 deg of the best straight push in physics
  target_gap_deg: 0.1
  # decided here: the blind pushes at P_max (as the loop's neighbourhood), seed apart from the
  # off-grid pushes' 12 and the learners' 0..29
  blind_lengths: p_max
  blind_seed: 22
  # the reward landscape near the peak, at P_max
  landscape_theta_deg: [25.0, 60.0]
  landscape_alpha_deg: [-25.0, 15.0]
  landscape_step_deg: 1.0
  n_workers: 0
