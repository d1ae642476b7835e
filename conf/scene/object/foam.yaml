defaults:
  - schema
  - _self_

name: foam
