# The sweep of issue 11's open choices (pushpath sweep; python -m pushpath.readings.app -m):
# every cell of this grid is one job (pushpath.readings.app), on any Hydra launcher.
# The criterion (task outcome or return) is read from every cell, so it is not a job axis.
# The return's visual unit is not an axis: for the visual reward it is a step size in disguise,
# so the REINFORCE arms carry three steps (the table's 0.005, /10, and the tuned 8.7e-5, the
# table read with returns in rad); `pushpath sensitivity` sweeps step sizes and the haptic
# weight in full.
defaults:
  - config
  - _self_

hydra:
  sweep:
    dir: ${runs_root:}/sweep/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
    subdir: ${hydra.job.num}
  sweeper:
    params:
      +arm: nac_standard,nac_scale_free,reinforce_lr_5e-3,reinforce_lr_5e-4,reinforce_tuned
      lobe: main,minor
