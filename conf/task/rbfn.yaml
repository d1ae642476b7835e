# The study's task: learn push paths on the RBFN simulator of notebook 03.
defaults:
  - rbfn_schema
  - _self_

name: rbfn
surrogate_dir: ""  # '' = results/surrogate (written by notebook 03)
