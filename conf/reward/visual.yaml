# Visual only: k = [1, 0].
defaults:
  - schema
  - _self_

name: visual
k: [1.0, 0.0]
end_factor: 10.0  # r_end = 10 r_stepV(x_H)
# desired_rotation: set by the lobe group (conf/lobe), after this one in conf/config.yaml
# r_stepV enters the return in deg, the unit of the data and of the AprilTag. The slides do
# not say which unit, and for the visual reward it is a step size in disguise: REINFORCE's and
# eNAC's alpha g_n updates are linear in the return, so returns in rad train exactly as returns
# in deg with the step size / 57.3 (tests/agents/test_step_size_equivalence.py). For the visual-haptic reward
# the unit also sets the haptic term's weight against the visual one (w = k_H / k_V: 0.01 in
# deg, 0.573 in rad). 'rad' is the other reading; `pushpath sensitivity` tunes each learner's
# step and sweeps the haptic weight instead. Tables and logs report r_stepV in deg either way.
visual_unit: deg
