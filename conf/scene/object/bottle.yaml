# A small plastic bottle standing upright (cylinder), lightly filled. The tag is on the cap face.
defaults:
  - schema
  - _self_

name: bottle
shape: cylinder
size_mm: [60.0, 60.0, 110.0]
mass_g: 60.0
lateral_friction: 0.6            # smooth PET
spinning_friction: 0.0
rolling_friction: 0.0
contact_stiffness_n_per_m: 0.0
contact_damping_n_s_per_m: 0.0
grasp_height_mm: 30.0            # low on the bottle, below its centre of mass
max_penetration_mm: 2.0
tag_size_mm: 28.0
