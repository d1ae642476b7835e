# The sweep of issue 11's open choices (pushpath sweep; python -m pushpath.readings.app -m):
# every cell of this grid is one job (pushpath.readings.app), on any Hydra launcher.
# The criterion (task outcome or return) is read from every cell, so it is not a job axis.
defaults:
  - config
  - _self_

hydra:
  sweep:
    dir: ${runs_root:}/sweep/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
    subdir: ${hydra.job.num}
  sweeper:
    params:
      +arm: nac_standard,nac_scale_free,reinforce_lr_5e-3,reinforce_lr_5e-4
      reward.visual_unit: rad,deg
      lobe: main,minor
