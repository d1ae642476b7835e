# pushpath: the composed config. Every value here and in the groups is the
# study's (DESIGN.md) unless a comment says where it was decided instead.
defaults:
  - pushpath_schema
  - _self_
  - scene/support: fixed_spring
  - scene/object: box
  - optional scene/physics: default
  - sensors: default
  - grid: study
  - rbfn: default
  - reward: visual
  - agent: reinforce
  - task: rbfn
  - train: default
  - metrics: default
  - evolution: default
  - ppo: default
  - profile: full  # last: a profile resizes what the groups above set

seed: 0
n_seeds: 30  # DESIGN.md: many seeds, 30 by default

# Training runs (pushpath train, multirun sweeps): one folder per agent and reward condition.
hydra:
  run:
    dir: results/train/${agent.name}_${reward.name}
  sweep:
    dir: results/train/sweep
    subdir: ${agent.name}_${reward.name}
