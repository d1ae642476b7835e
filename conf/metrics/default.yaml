defaults:
  - schema
  - _self_

learned_threshold: 0.9  # DESIGN.md default
window: 20  # decided here (DESIGN.md leaves it to config): 20 episodes smooths sigma-noise, short vs 250-400
eval_episodes: 1000  # decided here: Monte Carlo error of R_init ~ std/32
eval_seed: 0
cem_population: 256  # decided here: batched on the task, ~10x the 24 dimensions
cem_elite_fraction: 0.1  # decided here: 26 elites, a common CEM choice
cem_iterations: 60  # decided here: converged on the LQR and synthetic surrogate (tests/metrics)
cem_init_std: 0.5  # decided here: +-30 deg at the start on a +-60 deg box
cem_seed: 0
