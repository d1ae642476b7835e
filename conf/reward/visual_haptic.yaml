# Visual-haptic: k = [1, 1/100].
defaults:
  - schema
  - _self_

name: visual_haptic
k: [1.0, 0.01]
end_factor: 10.0  # r_end = 10 r_stepV(x_H)
# desired_rotation: set by the lobe group (conf/lobe), after this one in conf/config.yaml
# r_stepV enters the return in rad: the slides' visual-regression axis runs from -0.04 to
# 0.12 for P_l = 4, 6, 10 mm, rotations of order 0.1 -- radians (0.12 rad = 6.9 deg, what
# this scene reaches at 10 mm), not degrees. 'deg' is the other reading (the sweep runs both).
# Tables and logs report r_stepV in deg either way; only the return's scale changes.
visual_unit: rad
