defaults:
  - schema
  - _self_

name: fixed
