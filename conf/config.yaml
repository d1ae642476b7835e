# pushpath: the composed config. Every value here and in the groups is the
# study's (docs/design.md) unless a comment says where it was decided instead.
defaults:
  - pushpath_schema
  - _self_
  - scene/support: fixed_spring
  - scene/object: box
  - optional scene/physics: default
  - sensors: default
  - grid: study
  - rbfn: default
  - surrogate: rbfn  # the simulator the learners train on: rbfn | gp | thin_plate
  - reward: visual
  - lobe: main  # after reward: sets reward.desired_rotation for every condition
  - agent: reinforce
  - task: rbfn
  - train: default
  - metrics: default
  - evolution: default
  - ppo: default
  - blackbox: default
  - animation: default
  - robustness: default
  - report: default  # notebooks 04 and 05: curve window, sensitivity runs
  - profile: full  # last: a profile resizes what the groups above set
  - override hydra/job_logging: stdout  # no log file: a run folder holds only finished results

seed: 0
n_seeds: 30  # docs/design.md: many seeds, 30 by default

# Training runs (pushpath train): each run its own folder (time and process id) under runs/
# (ignored by git), whatever the current directory. Hydra writes no .hydra/ provenance at
# the start (a failed run would leave it beside nothing); the app writes config.yaml,
# overrides.yaml and run.json only with a finished log.
hydra:
  output_subdir: null
  run:
    dir: ${runs_root:}/train/${train_name:${agent.name},${reward.name},${task.name}}/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
  sweep:
    dir: ${runs_root:}/train/sweep/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
    subdir: ${hydra.job.num}_${train_name:${agent.name},${reward.name},${task.name}}
