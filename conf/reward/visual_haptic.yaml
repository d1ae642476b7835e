# Visual-haptic: k = [1, 1/100].
defaults:
  - schema
  - _self_

name: visual_haptic
k: [1.0, 0.01]
end_factor: 10.0  # r_end = 10 r_stepV(x_H)
# The task's lobe (issue 11): the scene's main lobe, negative yaw. This scene rotates the box
# most about -z (best straight push of the density grid -6.2 deg at 10 mm; +z reaches only
# +1.2 deg: the stiff thumb against the soft spring finger), and the slides' visual-regression
# curve (seed 000, "Approximate visual result with RBFNs") is mostly of one sign, its
# rotation's main lobe. DESIGN.md's "positive yaw" is this scene's minor lobe: set
# reward.desired_rotation=[0,0,1] for it (the sweep reports both). tests/config checks that
# the default is the lobe of the data's largest rotation.
desired_rotation: [0.0, 0.0, -1.0]
# r_stepV enters the return in rad: the slides' visual-regression axis runs from -0.04 to
# 0.12 for P_l = 4, 6, 10 mm, rotations of order 0.1 -- radians (0.12 rad = 6.9 deg, what
# this scene reaches at 10 mm), not degrees. 'deg' is the other reading (the sweep runs both).
# Tables and logs report r_stepV in deg either way; only the return's scale changes.
visual_unit: rad
