# @package reward
# The task's lobe (issue 11): the scene's main lobe, negative yaw, the default. This scene
# rotates the box most about -z (best straight push of the density grid -6.2 deg at 10 mm;
# +z reaches only +1.2 deg: the stiff thumb against the soft spring finger), and the slides'
# visual-regression curve (seed 000, "Approximate visual result with RBFNs") is mostly of one
# sign: the study's desired rotation was its scene's main lobe. We set the desired rotation's
# sign (not mirror the support fingers) so the scene stays the one notebooks 01-03 measured.
# Positive yaw is this scene's minor lobe: lobe=minor.
# tests/test_config.py checks that this is the lobe of the committed data's largest rotation.
lobe: main
desired_rotation: [0.0, 0.0, -1.0]
