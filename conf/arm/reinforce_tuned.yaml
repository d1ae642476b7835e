# @package _global_
# reinforce at its tuned step: `pushpath sensitivity`'s best step for REINFORCE on both rewards
# with returns in deg (results/sensitivity/tables/sensitivity_best.csv, chosen on the tuning
# seeds 1000-1029 from 7 steps over 5.3 decades; tests/sensitivity/test_tuned_arms.py checks the
# two agree). It is the table's 0.005 x pi/180: the table's rate read with returns in rad.
defaults:
  - override /agent: reinforce
agent:
  learning_rate: 8.726646259971648e-05
