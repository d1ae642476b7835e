"""Baselines of the comparison: PPO (stable-baselines3) and CMA-ES (cma) on the RBFN simulator."""

from .blackbox import BlackboxRun, train_cmaes
from .ppo import policy_expected_return
from .ppo_batched import PPORun, run_ppo_learners

__all__ = ["BlackboxRun", "PPORun", "policy_expected_return", "run_ppo_learners", "train_cmaes"]
