# A square piece of packaging foam: very light and soft (low contact stiffness).
defaults:
  - schema
  - _self_

name: foam
shape: box
size_mm: [50.0, 50.0, 30.0]
mass_g: 4.0                         # about 30 kg/m^3
lateral_friction: 1.0
spinning_friction: 0.0
rolling_friction: 0.0
contact_stiffness_n_per_m: 400.0    # a few mm of compression per newton
contact_damping_n_s_per_m: 2.0
grasp_height_mm: 15.0
max_penetration_mm: 12.0            # includes the elastic compression of the foam
tag_size_mm: 30.0
