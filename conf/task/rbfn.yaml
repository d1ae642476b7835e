# The study's task: learn push paths on the RBFN simulator of notebook 03.
defaults:
  - rbfn_schema
  - _self_

name: rbfn
surrogate_dir: ""  # '' = results/surrogate (written by notebook 03)
data_dir: ""  # '' = results/data (written by notebook 02): surrogate=gp|thin_plate fit on it
