# @package _global_
# Open choice of issue 11's sweep: nac, theta += alpha g_n / ||g_n||, a step of length alpha at any return scale.
defaults:
  - override /agent: nac
agent:
  update: scale_free
