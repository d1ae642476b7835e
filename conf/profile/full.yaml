# @package _global_
# The study's sizes: nothing is shrunk.
profile:
  name: full
