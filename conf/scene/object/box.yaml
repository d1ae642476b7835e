# Default object: a small rigid box (e.g. a filled cardboard/plastic box), lying flat on the palm.
# Bullet multiplies the two surfaces' friction coefficients: object 0.8 x fingertip 1.0 = 0.8,
# object 0.8 x palm 0.8 = 0.64.
defaults:
  - schema
  - _self_

name: box
shape: box
size_mm: [60.0, 40.0, 30.0]   # x (push axis) x y (pinch axis) x z (height)
mass_g: 60.0
lateral_friction: 0.8
spinning_friction: 0.0
rolling_friction: 0.0
contact_stiffness_n_per_m: 0.0   # rigid
contact_damping_n_s_per_m: 0.0
grasp_height_mm: 15.0            # fingertips at mid-height
max_penetration_mm: 2.0          # rigid: a deeper finger penetration means the solver failed
tag_size_mm: 28.0
