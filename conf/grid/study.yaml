# The density push experiment: P_l = 2..10 mm, theta and alpha = -60..60 deg by 15 deg (405 pushes).
defaults:
  - schema
  - _self_

lengths_mm: [2.0, 4.0, 6.0, 8.0, 10.0]
theta_min_deg: -60.0
theta_max_deg: 60.0
theta_step_deg: 15.0
alpha_min_deg: -60.0
alpha_max_deg: 60.0
alpha_step_deg: 15.0
repeats: 1  # > 1 with sensors.haptic_noise_counts > 0 measures how sensor noise affects the fit
n_workers: 0  # one pybullet process per core; the data do not depend on it
