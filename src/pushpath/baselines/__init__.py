"""Baselines of the comparison: PPO (stable-baselines3) on the RBFN simulator."""

from .ppo import PPOResult, policy_expected_return, train_ppo

__all__ = ["PPOResult", "policy_expected_return", "train_ppo"]
