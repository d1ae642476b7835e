defaults:
  - schema
  - _self_

name: bottle
