defaults:
  - schema
  - _self_

name: hybrid
