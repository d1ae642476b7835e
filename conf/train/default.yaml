defaults:
  - schema
  - _self_

output_dir: ""  # '' = Hydra's run or sweep job dir
progress: true
