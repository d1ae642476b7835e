# Visual-haptic: k = [1, 1/100].
defaults:
  - schema
  - _self_

name: visual_haptic
k: [1.0, 0.01]
end_factor: 10.0  # r_end = 10 r_stepV(x_H)
desired_rotation: [0.0, 0.0, 1.0]  # DESIGN.md default: positive yaw
