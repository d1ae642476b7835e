# The PPO search app's primary config (python -m pushpath.baselines.ppo_search): the
# repo's config, with its own run folders under runs/ppo_search/ (one per job of a sweep).
defaults:
  - config
  - _self_

hydra:
  run:
    dir: ${runs_root:}/ppo_search/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
  sweep:
    dir: ${runs_root:}/ppo_search/sweep/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
    subdir: ${hydra.job.num}
