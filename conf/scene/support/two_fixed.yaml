defaults:
  - schema
  - _self_

name: two_fixed
