# The push animation of notebook 06 (results/figures/push_animation.gif): an outside view of
# the hand, chosen to show the pusher, both supports and the object's yaw.
defaults:
  - schema
  - _self_

width_px: 320
height_px: 240
distance_mm: 190.0
yaw_deg: 50.0
pitch_deg: -45.0
fov_deg: 45.0
frames: 40
hold_frames: 10
frame_ms: 80
