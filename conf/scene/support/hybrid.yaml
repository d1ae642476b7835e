# The study's enhanced model for yaw: as fixed_spring, but the spring finger's set-point moves
# with minus the object's velocity at its contact (P2 = -S_O2). Only the tangential part of
# that velocity is followed (the normal part is left to the preload, so the grip is kept).
defaults:
  - fixed_spring
  - _self_

name: hybrid
s2_kind: hybrid
hybrid_gain: 1.0
