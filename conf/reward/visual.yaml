# Visual only: k = [1, 0].
defaults:
  - schema
  - _self_

name: visual
k: [1.0, 0.0]
end_factor: 10.0  # r_end = 10 r_stepV(x_H)
desired_rotation: [0.0, 0.0, 1.0]  # DESIGN.md default: positive yaw
