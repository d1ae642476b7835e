"""Baselines of the comparison: PPO (stable-baselines3) and CMA-ES (cma) on the RBFN simulator."""

from .blackbox import BlackboxRun, train_cmaes
from .ppo import PPOResult, policy_expected_return, train_ppo

__all__ = ["BlackboxRun", "PPOResult", "policy_expected_return", "train_cmaes", "train_ppo"]
