# One fixed support, the push-and-roll model: the stiff thumb (s1) sits on the +x face,
# opposite the pusher, so the object is pushed against it and rolls on the elastic palm;
# alpha trades off the downward against the forward push.
defaults:
  - fixed_spring
  - _self_

name: fixed
s1_face: "+x"
s2_kind: none
s1_preload_mm: 0.5   # the thumb presses the object onto the pusher: ~0.3 N of grip
