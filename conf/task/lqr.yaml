# A linear-quadratic test task with known gradients (pushpath.tasks.lqr): checks the learners.
defaults:
  - lqr_schema
  - _self_

name: lqr
initial_std: 0.05
