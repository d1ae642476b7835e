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
