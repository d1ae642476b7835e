defaults:
  - schema
  - _self_

name: box
