# Scene-wide physics. Time step 2 ms: the explicit mount springs need dt*sqrt(k/m) <= 1
# (stiffest mount 3000 N/m on a 25 g fingertip: 0.69). Push speed 50 mm/s, quasi-static
# for these masses (the finger mount's natural period is ~60 ms).
defaults:
  - schema
  - _self_

timestep_s: 0.002
solver_iterations: 50
gravity_m_s2: 9.81
settle_s: 1.0
push_speed_mm_s: 50.0
push_settle_s: 0.1
palm_size_mm: [200.0, 160.0, 10.0]
palm_friction: 0.8
palm_contact_stiffness_n_per_m: 2000.0   # a soft palm: ~0.3 mm sink under the 60 g box
palm_contact_damping_n_s_per_m: 20.0     # about critical for the box on the palm
finger_radius_mm: 7.0                    # BioTac-sized
finger_length_mm: 15.0
finger_mass_g: 25.0                      # fingertip + distal phalanx
slider_mass_g: 5.0
finger_friction: 1.0                     # silicone skin
pusher_stiffness_n_per_m: 300.0
pusher_damping_ratio: 0.7
pusher_preload_mm: 0.5
pusher_offset_mm: 0.0
theta_range_deg: [-60.0, 60.0]
alpha_range_deg: [-60.0, 60.0]
max_length_mm: 20.0
max_displacement_mm: 15.0
max_rotation_deg: 60.0
max_speed_m_s: 1.0
min_support_force_n: 0.01
