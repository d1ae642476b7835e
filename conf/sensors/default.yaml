defaults:
  - schema
  - _self_

visual_source: ground_truth
