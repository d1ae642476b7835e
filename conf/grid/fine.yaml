# A finer density grid: theta and alpha by 7.5 deg (17 x 17 directions x 5 lengths = 1445 pushes).
# Decided here (issue 12): half the study's 15 deg, since the main peak of r_stepV lies between
# the 15 deg nodes; notebook 07 fits a simulator on it (robustness.fine_step_deg) and reports
# whether it finds the peak. Use it for the whole pipeline with `grid=fine`.
defaults:
  - study
  - _self_

theta_step_deg: 7.5
alpha_step_deg: 7.5
