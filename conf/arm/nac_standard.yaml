# @package _global_
# Open choice of issue 11's sweep: nac, the slides' step, theta += alpha g_n (proportional to the return's unit).
defaults:
  - override /agent: nac
agent:
  update: standard
