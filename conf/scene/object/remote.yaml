defaults:
  - schema
  - _self_

name: remote
