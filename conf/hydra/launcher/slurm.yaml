# @package hydra.launcher
# Sweep on a SLURM cluster: pushpath train -m hydra/launcher=slurm agent=reinforce,nac ...
defaults:
  - submitit_slurm
name: pushpath-train
timeout_min: 60
nodes: 1
tasks_per_node: 1
cpus_per_task: 1
mem_gb: 4
partition: null        # your partition
array_parallelism: 64
setup: []              # e.g. ["source /path/to/pushpath/.venv/bin/activate"]
