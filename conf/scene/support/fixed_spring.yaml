# Default support model: the object is pinched between a stiff thumb (s1, -y face) and a
# spring ring finger (s2, +y face); the index finger pushes the -x face.
# Ks = the pusher's stiffness (docs/design.md: comparable, so the spring carries load); the thumb is
# 10x stiffer ("held stiff"), the most the explicit mount spring allows at the 2 ms step.
# Preload: the ring finger's set-point 5 mm inside its face -> about 1.4 N of grip.
defaults:
  - schema
  - _self_

name: fixed_spring
s1_face: "-y"
s1_offset_mm: 0.0
s1_stiffness_n_per_m: 3000.0
s1_preload_mm: 0.0
s2_kind: spring
s2_face: "+y"
s2_offset_mm: 0.0
spring_stiffness_n_per_m: 300.0
s2_preload_mm: 5.0
damping_ratio: 0.7
hybrid_gain: 1.0
