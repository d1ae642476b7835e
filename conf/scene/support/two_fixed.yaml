# Two stiff supports (thumb and ring finger both held stiff), pinching the object across y.
# Preload 0.9 mm on s2: with two 3000 N/m mounts in series this gives the same ~1.4 N grip as
# the default spring support.
defaults:
  - fixed_spring
  - _self_

name: two_fixed
s2_kind: fixed
s2_preload_mm: 0.9
