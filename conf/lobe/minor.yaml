# @package reward
# The other lobe: positive yaw (optimum ~1.25 deg in this scene). See main.yaml.
lobe: minor
desired_rotation: [0.0, 0.0, 1.0]
