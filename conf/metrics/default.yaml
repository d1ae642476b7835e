defaults:
  - schema
  - _self_

learned_threshold: 0.9  # DESIGN.md default
window: 20  # decided here (DESIGN.md leaves it to config): 20 episodes smooths sigma-noise, short vs 250-400
