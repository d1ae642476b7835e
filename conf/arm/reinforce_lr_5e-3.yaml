# @package _global_
# Open choice of issue 11's sweep: reinforce, the study's table.
defaults:
  - override /agent: reinforce
agent:
  learning_rate: 0.005
