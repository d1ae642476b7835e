# pushpath sensitivity (issue 20): the step-size and haptic-weight sweeps. `settings` says
# what they span (src/pushpath/sensitivity/plan.py, Settings: one line per field); override
# with settings.<field>=... on the command line. The job app (python -m
# pushpath.sensitivity.app) runs entry `index` of a round's `plan` file, which the command
# writes; a round is a multirun over the indices, on any Hydra launcher.
defaults:
  - sensitivity_schema
  - _self_
  - override hydra/job_logging: stdout

settings:
  learners: [reinforce, nac_standard, nac_scale_free, nac_literal]
  # alpha = table alpha x (180/pi)^(step/2): 0 is the table's value, -2 and +2 its images
  # (x 1/57.3 and x 57.3) under a change of the return's unit; 7 steps span 5.3 decades.
  steps: [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]
  # deg: the unit of the data and of the AprilTag. On the visual reward, returns in rad train
  # exactly as steps -2 away (REINFORCE, eNAC alpha g_n), so one unit and a wide grid cover
  # both readings; on the visual-haptic one the unit also moves w (the haptic rounds' axis).
  visual_unit: deg
  tuning_seed: 1000  # tuning seeds 1000..1029, apart from the evaluation seeds 0..29
  haptic_learners: [reinforce, nac_standard]  # the slides' two update rules
  # w = k_H / k_V (r_stepV in deg) = 0.01 x (180/pi)^(s/2): the slides' 1/100 read with returns
  # in deg (s = 0, w = 0.01) and in rad (s = 2, w = 0.573), between them and past them.
  haptic_weight_steps: [0.0, 1.0, 2.0, 3.0]
  haptic_zero: true
  haptic_references: [initial, optimum]
  retune_offsets: [-1.0, 0.0, 1.0]  # steps tried per haptic weight around the visual best

plan: ""  # a round's plan file (plan.json, written by pushpath sensitivity)
index: 0  # the job's entry in it

hydra:
  output_subdir: null
  run:
    dir: ${runs_root:}/sensitivity/single/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
  sweep:
    dir: ${runs_root:}/sensitivity/sweep/${now:%Y-%m-%d_%H-%M-%S}-${pid:}
    subdir: ${index}  # the job's folder is its plan entry, whichever jobs a launch runs
