defaults:
  - schema
  - _self_

# Hyper-parameters are chosen by grouped k-fold cross-validation over these candidates
# (decided here; the slides give none). Inputs are normalised to [-1, 1] per dimension.
centre_counts: [32, 64, 128, 256]
betas: [0.5, 1.0, 2.0, 4.0]
ridges: [1.0e-8, 1.0e-6, 1.0e-4, 1.0e-2]
folds: 5
fit_seed: 0
finetune_epochs: 0  # the closed form is the default fit; > 0 adds gradient fine-tuning
interpolator_smoothings: [0.0, 1.0e-3, 1.0e-2, 1.0e-1, 1.0]
# docs/design.md: initial state = contact at zero push, with small configured noise.
initial_noise_deg: 2.0
initial_noise_mm: 0.1
# The slides' visual regression figure: d = 0..14 mm; 12 and 14 lie beyond the measured 10 mm.
surface_depths_mm: [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]
# Notebook 03's report: the grid of its surfaces and landscape, the goal against the standard
# regressors, and the random-policy check of the reward weights' scales.
surface_step_deg: 5.0
rmse_ratio_goal: 1.10  # within 10% of the best standard regressor
term_episodes: 4096
term_scale_range: [0.1, 10.0]  # within a factor 10: comparable scales
