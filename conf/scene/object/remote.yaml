# A TV remote control: long thin box, long axis along the push (x), pinched across its width.
defaults:
  - schema
  - _self_

name: remote
shape: box
size_mm: [150.0, 45.0, 20.0]
mass_g: 100.0                    # with batteries
lateral_friction: 0.7
spinning_friction: 0.0
rolling_friction: 0.0
contact_stiffness_n_per_m: 0.0
contact_damping_n_s_per_m: 0.0
grasp_height_mm: 10.0
max_penetration_mm: 2.0
tag_size_mm: 30.0
