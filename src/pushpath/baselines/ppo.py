"""A modern baseline: PPO (stable-baselines3) on ``pushpath/SurrogatePush-v0``.

One PPO learner per seed, each on its own :class:`~pushpath.surrogate.SurrogatePushEnv`
(the RBFN simulator, normalised actions in [-1, 1], per-step rewards that sum
to the study's return), with the agents' episode budget: ``max_episodes``
episodes of H steps. Hyper-parameters are SB3's defaults (``conf/ppo/default.yaml``)
except ``n_steps = rollout_episodes * H``: whole episodes per rollout (160 x 12
= 1920 steps, near SB3's 2048 and 30 minibatches of 64), so no episode
straddles an update. Training stops once the budget's episodes are logged.

The log has the agents' tidy format (:data:`pushpath.agents.LOG_COLUMNS`,
``agent = "ppo"``), so :mod:`pushpath.metrics.learned` applies unchanged:
``return`` is the study's return of the episode's step rewards (= its summed
reward up to round-off; the env terminates at H, so SB3 does not bootstrap
its value past the horizon and PPO optimises this finite-horizon return),
``visual_outcome`` / ``haptic_outcome`` are ``r_stepV(x_H)`` / ``r_stepH(x_H)``,
``haptic_term`` the haptic part of the return, ``update`` the 1-based rollout
(PPO update) the episode fed, ``baseline`` NaN, ``param_norm`` the norm of all
policy (actor and critic) parameters, ``mean_action_<i>`` the deterministic
action at the nominal start, in rad. R_init of each learner is the Monte Carlo
expected return of its initial stochastic policy on the batched task
(:func:`initial_returns`).

Deterministic in one process: SB3's ``seed`` seeds torch, numpy, random and
the env; torch runs on one thread during training (restored after).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

from ..agents import LOG_COLUMNS
from ..metrics.optimum import single_thread
from ..surrogate import RBFNPushTask, SurrogatePushEnv
from ..tasks import StudyReturn

DTYPE = torch.float64


@dataclass
class PPOResult:
    """The PPO learners' tidy log, their R_init, and the trained models (one per seed)."""

    log: pd.DataFrame  # LOG_COLUMNS, agent = 'ppo'
    initial_returns: pd.DataFrame  # agent, condition, seed, r_init
    models: list[PPO]


class EpisodeRecorder(BaseCallback):
    """Records every finished episode of a single-env PPO run; stops at ``max_episodes``."""

    def __init__(
        self, task: RBFNPushTask, study_return: StudyReturn, max_episodes: int, n_steps: int
    ):
        super().__init__()
        self.task, self.study_return = task, study_return
        self.max_episodes, self.n_steps = max_episodes, n_steps
        self.nominal_start = np.zeros((1, task.state_dim))
        self.rows: list[dict] = []
        self._step_rewards: list[list[float]] = []  # [r_stepV, r_stepH] of this episode's steps

    def _on_step(self) -> bool:
        info = self.locals["infos"][0]
        self._step_rewards.append([info["r_stepV"], info["r_stepH"]])
        if not self.locals["dones"][0]:
            return True
        step_rewards = torch.tensor(self._step_rewards, dtype=DTYPE)  # (H, 2)
        self._step_rewards = []
        policy = self.model.policy
        unit, _ = self.model.predict(self.nominal_start, deterministic=True)
        low, high = self.task.action_low.numpy(), self.task.action_high.numpy()
        norm = torch.linalg.vector_norm(
            torch.cat([p.detach().flatten() for p in policy.parameters()])
        )
        self.rows.append(
            {
                "update": (self.num_timesteps - 1) // self.n_steps + 1,
                "return": float(self.study_return.total(step_rewards)),
                "visual_outcome": info["r_stepV"],
                "haptic_outcome": info["r_stepH"],
                "haptic_term": float(self.study_return.terms(step_rewards).haptic),
                "baseline": np.nan,
                "param_norm": float(norm),
                **{
                    f"mean_action_{i}": float(
                        low[i] + (unit[0, i] + 1.0) * 0.5 * (high[i] - low[i])
                    )
                    for i in range(len(low))
                },
            }
        )
        return len(self.rows) < self.max_episodes


def make_ppo(env: SurrogatePushEnv, ppo_cfg, seed: int) -> PPO:
    """SB3 PPO with the config's hyper-parameters; ``n_steps = rollout_episodes * H``."""
    return PPO(
        "MlpPolicy",
        env,
        n_steps=ppo_cfg.rollout_episodes * env.task.horizon,
        batch_size=ppo_cfg.batch_size,
        n_epochs=ppo_cfg.n_epochs,
        learning_rate=ppo_cfg.learning_rate,
        gamma=ppo_cfg.gamma,
        gae_lambda=ppo_cfg.gae_lambda,
        clip_range=ppo_cfg.clip_range,
        ent_coef=ppo_cfg.ent_coef,
        seed=seed,
        device="cpu",
        verbose=0,
    )


def policy_expected_return(
    model: PPO, task: RBFNPushTask, study_return: StudyReturn, episodes: int, seed: int
) -> float:
    """Monte Carlo mean study return of a PPO policy (stochastic, as it explores), batched.

    Actions are sampled ``mean + std * eps`` in the normalised space, clipped to
    [-1, 1] as SB3 does before ``env.step``, and mapped onto the task's box (rad).
    """
    generator = torch.Generator().manual_seed(seed)
    state = task.reset(torch.randn(episodes, task.state_dim, generator=generator, dtype=DTYPE))
    low, high = task.action_low, task.action_high
    rewards = []
    for _ in range(task.horizon):
        with torch.no_grad():
            dist = model.policy.get_distribution(state.to(torch.float32)).distribution
        eps = torch.randn(episodes, task.action_dim, generator=generator, dtype=DTYPE)
        unit = (dist.mean.to(DTYPE) + dist.stddev.to(DTYPE) * eps).clamp(-1.0, 1.0)
        state, reward = task.step(state, low + (unit + 1.0) * 0.5 * (high - low))
        rewards.append(reward)
    return float(study_return.total(torch.stack(rewards, dim=1)).mean())


def train_ppo(
    task: RBFNPushTask,
    reward,
    gamma: float,
    ppo_cfg,
    seeds: Sequence[int],
    eval_episodes: int = 1000,
    eval_seed: int = 0,
) -> PPOResult:
    """Train one PPO learner per seed for ``ppo_cfg.max_episodes`` episodes on ``task``.

    ``reward``: a :class:`~pushpath.config.RewardConfig` (name, k, end_factor, visual_unit);
    ``gamma``: the study's discount inside the return (the agents' 0.8), not PPO's;
    ``ppo_cfg``: a :class:`~pushpath.config.comparison.PPOConfig`. Learner ``i`` has
    seed ``seeds[i]``. R_init uses ``eval_episodes`` episodes with ``eval_seed``.
    """
    study_return = StudyReturn.of_reward(reward, gamma)
    logs, references, models = [], [], []
    with single_thread():
        for learner, seed in enumerate(seeds):
            env = SurrogatePushEnv(task, study_return)
            model = make_ppo(env, ppo_cfg, int(seed))
            r_init = policy_expected_return(model, task, study_return, eval_episodes, eval_seed)
            recorder = EpisodeRecorder(task, study_return, ppo_cfg.max_episodes, model.n_steps)
            model.learn(total_timesteps=ppo_cfg.max_episodes * task.horizon, callback=recorder)
            frame = pd.DataFrame(recorder.rows)
            frame.insert(0, "episode", np.arange(1, len(frame) + 1))
            frame.insert(0, "learner", learner)
            frame.insert(0, "seed", int(seed))
            frame.insert(0, "condition", reward.name)
            frame.insert(0, "agent", "ppo")
            logs.append(frame)
            references.append(
                {"agent": "ppo", "condition": reward.name, "seed": int(seed), "r_init": r_init}
            )
            models.append(model)
    log = pd.concat(logs, ignore_index=True)
    columns = [c for c in LOG_COLUMNS if c != "mean_action_<i>"]
    columns += [f"mean_action_{i}" for i in range(task.action_dim)]
    return PPOResult(log=log[columns], initial_returns=pd.DataFrame(references), models=models)
