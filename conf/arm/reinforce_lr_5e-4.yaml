# @package _global_
# Open choice of issue 11's sweep: reinforce, the table's rate / 10.
defaults:
  - override /agent: reinforce
agent:
  learning_rate: 0.0005
