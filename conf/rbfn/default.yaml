defaults:
  - schema
  - _self_

# The slides' visual regression figure: d = 0..14 mm; 12 and 14 lie beyond the measured 10 mm.
surface_depths_mm: [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]
