defaults:
  - schema
  - _self_

name: coffee_pack
