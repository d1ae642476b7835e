# A 250 g vacuum-packed coffee brick: a box whose surface gives a little (softer contact).
defaults:
  - schema
  - _self_

name: coffee_pack
shape: box
size_mm: [135.0, 80.0, 50.0]
mass_g: 250.0
lateral_friction: 0.8
spinning_friction: 0.0
rolling_friction: 0.0
contact_stiffness_n_per_m: 3000.0   # about 1 mm of give per 3 N
contact_damping_n_s_per_m: 30.0
grasp_height_mm: 25.0
max_penetration_mm: 4.0             # includes the elastic give of the pack
tag_size_mm: 40.0
