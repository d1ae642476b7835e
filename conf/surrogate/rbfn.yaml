# The study's simulator: the RBFN fitted and saved by notebook 03 (settings: the rbfn group).
defaults:
  - rbfn_schema
  - _self_

kind: rbfn
