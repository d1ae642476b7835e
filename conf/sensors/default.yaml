# Sensors. Camera: 640x480 pinhole, f = 600 px, 110 mm from the tag, tilted 40 deg: an oblique
# view avoids the pose ambiguity of a fronto-parallel planar tag (straight down gave errors up to
# 4 deg); measured tag rotation error on the box: mean 0.2, max 0.34 deg over 26 known poses.
# Haptics: BioTac PDC-like counts. Baseline 2000 and a 12-bit saturation 4095 are BioTac-like;
# the gain 100 counts/N is this project's calibration choice (documented, not the study's).
defaults:
  - schema
  - _self_

visual_source: ground_truth
image_width_px: 640
image_height_px: 480
fx_px: 600.0
fy_px: 600.0
cx_px: 319.5
cy_px: 239.5
camera_distance_mm: 110.0
camera_tilt_deg: 40.0
supersample: 1   # 2 halves the error once more at 4x the render time
near_mm: 10.0
far_mm: 1000.0
tag_id: 0
tag_texture_px: 400
haptic_baseline_counts: 2000.0
haptic_gain_counts_per_n: 100.0
haptic_noise_counts: 0.0
haptic_saturation_counts: 4095.0
noise_seed: 0
