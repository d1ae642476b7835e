# Model evolution (notebook 01): every support model gets the same straight pushes, the product
# of thetas x alphas x lengths. The default push set is the density grid's directions (-60..60 deg
# by 15) at three lengths: 243 pushes per model, ~10 ms each on this machine.
defaults:
  - schema
  - _self_

supports: [fixed, fixed_spring, two_fixed, hybrid]
thetas_deg: [-60.0, -45.0, -30.0, -15.0, 0.0, 15.0, 30.0, 45.0, 60.0]
alphas_deg: [-60.0, -45.0, -30.0, -15.0, 0.0, 15.0, 30.0, 45.0, 60.0]
lengths_mm: [2.0, 6.0, 10.0]
# push-and-roll: the single thumb opposite the pusher; a straight push (theta 0) over a fine alpha
# sweep shows the down-vs-forward trade-off
roll_support: fixed
roll_theta_deg: 0.0
roll_alphas_deg: [-60.0, -50.0, -40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0,
                  60.0]
hybrid_reference: fixed_spring
trace_push: [0.0, 0.0, 10.0]   # the straight push where the literal hybrid model halves the yaw
objects: [box, bottle, remote, coffee_pack, foam]
object_supports: [hybrid, fixed_spring]
tag_angles_deg: [-10.0, -5.0, 5.0, 10.0]
tag_random_poses: 8
tag_random_max_deg: 10.0
tag_seed: 0
n_workers: 0  # one per core: each push set (support model, object) is a job
