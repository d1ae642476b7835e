"""A modern baseline: PPO (stable-baselines3) on ``pushpath/SurrogatePush-v0``.

One learner is SB3's PPO on ``ppo.rollout_episodes`` copies of
:class:`~pushpath.surrogate.SurrogatePushEnv`, stepped as one batch
(:class:`~pushpath.surrogate.vec_env.SurrogatePushVecEnv`; the RBFN simulator, normalised actions
in [-1, 1], per-step rewards whose sum is the study's return in the reward's unit,
:meth:`~pushpath.tasks.StudyReturn.of_reward`), wrapped in SB3's ``VecNormalize``
(observations and rewards, its discount = ``ppo.gamma``). ``n_steps = H`` per copy:
one rollout is ``rollout_episodes`` whole episodes that all start together and all end
at H, where the env *terminates* (no bootstrap past the horizon: PPO optimises the
finite-horizon return). Training runs ``max_episodes / rollout_episodes`` rollouts,
each followed by one PPO update, so the budget is exactly ``max_episodes`` episodes.

Seeds: SB3's ``seed`` seeds torch, numpy, random; env copy ``i`` of the learner with
seed ``s`` is seeded ``s * rollout_episodes + i`` at its first reset and then draws
its initial-state noise from its own generator (SB3's default ``s + i`` would share
streams between the learners ``s`` and ``s + 1``).

Per learner, :func:`train_ppo_learner` returns

- the tidy log (:data:`pushpath.agents.LOG_COLUMNS`, ``agent = "ppo"``): ``return`` is
  the study's return of the episode's raw step rewards (not ``VecNormalize``'s
  normalised ones), ``visual_outcome`` / ``haptic_outcome`` are ``r_stepV(x_H)`` (deg)
  / ``r_stepH(x_H)``, ``haptic_term`` the haptic part of the return, ``update`` the
  1-based rollout the episode fed, ``baseline`` NaN, ``param_norm`` the norm of all
  policy (actor and critic) parameters it ran with, ``mean_action_<i>`` the
  deterministic action at the nominal start (rad; observation normalised as the policy
  sees it);
- its evaluations (:data:`pushpath.agents.evaluation.EVALUATION_COLUMNS`): after every
  ``eval_every`` training episodes and at 0, the noise-free policy (its mean action,
  observations normalised with the ``VecNormalize`` statistics in force) from the
  nominal start ``x_0 = task.reset(0)`` on the batched task, ``visual_outcome`` =
  ``r_stepV(x_H)`` in deg. The evaluation at episode ``e`` uses the policy in force
  after ``e`` training episodes: the one after ``floor(e / rollout_episodes)``
  updates, with the statistics at the end of that update's rollout;
- its R_init: the Monte Carlo expected study return of the initial stochastic policy
  (:func:`policy_expected_return`, statistics as at the start of the first rollout).

Evaluations and R_init read the policy and the statistics and draw their noise from
their own ``torch.Generator``: they change nothing training does (tested).
:mod:`.ppo_batched` trains many learners of this algorithm as one batch (what the
comparison runs); this module's single learner is the reference it is tested against.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import VecNormalize

from ..agents import LOG_COLUMNS
from ..agents.evaluation import EVALUATION_COLUMNS, evaluation_episodes
from ..metrics.optimum import single_thread
from ..surrogate import RBFNPushTask
from ..surrogate.vec_env import SurrogatePushVecEnv
from ..tasks import DTYPE, StudyReturn

AGENT = "ppo"


def log_columns(action_dim: int) -> list[str]:
    """:data:`LOG_COLUMNS` with ``mean_action_<i>`` spelled out for ``action_dim`` actions."""
    columns = [c for c in LOG_COLUMNS if c != "mean_action_<i>"]
    return columns + [f"mean_action_{i}" for i in range(action_dim)]


def make_vec_env(task: RBFNPushTask, study_return: StudyReturn, ppo_cfg) -> VecNormalize:
    """``rollout_episodes`` env copies stepped as one batch
    (:class:`~pushpath.surrogate.vec_env.SurrogatePushVecEnv`: the episodes of a
    ``DummyVecEnv`` of ``SurrogatePushEnv`` copies, ~20x faster), normalised (obs, reward)."""
    copies = SurrogatePushVecEnv(task, study_return, ppo_cfg.rollout_episodes)
    return VecNormalize(copies, norm_obs=True, norm_reward=True, gamma=ppo_cfg.gamma)


def make_ppo(env: VecNormalize, ppo_cfg, seed: int) -> PPO:
    """SB3 PPO with the config's hyper-parameters, ``n_steps = H`` per env copy.

    Raises ValueError unless ``batch_size`` divides the rollout's ``rollout_episodes * H``
    timesteps (SB3 would otherwise train on a truncated last minibatch).
    """
    horizon = env.get_attr("task", [0])[0].horizon
    rollout = env.num_envs * horizon
    if rollout % ppo_cfg.batch_size:
        raise ValueError(
            f"ppo.batch_size={ppo_cfg.batch_size} must divide a rollout's "
            f"rollout_episodes * H = {rollout} timesteps"
        )
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=horizon,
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
    # SB3's default logger makes an empty folder in the temp directory at every learn()
    model.set_logger(Logger(folder=None, output_formats=[]))
    env.seed(seed * env.num_envs)  # copy i: seed * n + i at the first reset (module doc)
    return model


def policy_actions(
    model: PPO,
    env: VecNormalize,
    task: RBFNPushTask,
    states: torch.Tensor,
    eps: torch.Tensor | None = None,
) -> torch.Tensor:
    """Actions ``(B, A)`` in rad of the policy at ``states`` ``(B, S)``, as SB3 acts.

    Observations are normalised with ``env``'s current statistics (no update); the
    normalised action is the policy mean (``eps`` None: noise-free) or ``mean + std *
    eps`` (``eps`` ``(B, A)`` standard normal), clipped to [-1, 1] and mapped onto the
    task's box.
    """
    obs = torch.as_tensor(env.normalize_obs(states.numpy()), dtype=torch.float32)
    with torch.no_grad():
        distribution = model.policy.get_distribution(obs).distribution
    unit = distribution.mean.to(DTYPE)
    if eps is not None:
        unit = unit + distribution.stddev.to(DTYPE) * eps
    return to_actions(task, unit)


def to_actions(task: RBFNPushTask, unit: torch.Tensor) -> torch.Tensor:
    """Normalised actions ``(..., A)`` in [-1, 1] (clipped) -> rad on the task's box."""
    low, high = task.action_low, task.action_high
    return low + (unit.to(DTYPE).clamp(-1.0, 1.0) + 1.0) * 0.5 * (high - low)


def noise_free_outcome(model: PPO, env: VecNormalize, task: RBFNPushTask) -> float:
    """``r_stepV(x_H)`` (deg) of the policy's mean from the nominal start ``reset(0)``."""
    state = task.reset(torch.zeros(1, task.state_dim, dtype=DTYPE))
    for _ in range(task.horizon):
        state, reward = task.step(state, policy_actions(model, env, task, state))
    return float(reward[0, 0])


def policy_expected_return(
    model: PPO,
    env: VecNormalize,
    task: RBFNPushTask,
    study_return: StudyReturn,
    episodes: int,
    seed: int,
) -> float:
    """Monte Carlo mean study return of the stochastic policy (as it explores), batched:
    initial-state and action noise from one ``torch.Generator(seed)``."""
    generator = torch.Generator().manual_seed(seed)
    state = task.reset(torch.randn(episodes, task.state_dim, generator=generator, dtype=DTYPE))
    rewards = []
    for _ in range(task.horizon):
        eps = torch.randn(episodes, task.action_dim, generator=generator, dtype=DTYPE)
        state, reward = task.step(state, policy_actions(model, env, task, state, eps))
        rewards.append(reward)
    return float(study_return.total(torch.stack(rewards, dim=1)).mean())


class Recorder(BaseCallback):
    """Logs every training episode and evaluates the noise-free policy on the schedule.

    ``_on_rollout_start`` of rollout ``u + 1`` sees the policy after ``u`` updates and the
    statistics at the end of rollout ``u``: there the schedule's episodes ``e`` with
    ``e // rollout_episodes == u`` are evaluated (and, at ``u = 0``, R_init is taken);
    :meth:`finish` evaluates the final policy after ``learn``.
    """

    def __init__(
        self,
        task: RBFNPushTask,
        study_return: StudyReturn,
        schedule: Sequence[int],
        r_init_episodes: int,
        r_init_seed: int,
    ):
        super().__init__()
        self.task, self.study_return = task, study_return
        self.schedule, self.r_init_episodes, self.r_init_seed = (
            schedule,
            r_init_episodes,
            r_init_seed,
        )
        self.nominal_start = task.reset(torch.zeros(1, task.state_dim, dtype=DTYPE))
        self.rows: list[dict] = []
        self.evaluations: dict[int, float] = {}  # episode -> visual outcome
        self.r_init = float("nan")
        self.updates = 0
        self._step_rewards: list[np.ndarray] = []  # per step, (n_envs, 2) [r_stepV, r_stepH]

    def _evaluate(self) -> None:
        env, n = self.model.get_env(), self.model.get_env().num_envs
        due = [e for e in self.schedule if e // n == self.updates]
        if due:
            outcome = noise_free_outcome(self.model, env, self.task)
            self.evaluations.update(dict.fromkeys(due, outcome))

    def _on_rollout_start(self) -> None:
        if self.updates == 0:
            self.r_init = policy_expected_return(
                self.model,
                self.model.get_env(),
                self.task,
                self.study_return,
                self.r_init_episodes,
                self.r_init_seed,
            )
        self._evaluate()

    def _on_rollout_end(self) -> None:
        self.updates += 1  # the update that follows feeds on this rollout

    def finish(self) -> None:
        self._evaluate()

    def _on_step(self) -> bool:
        infos, dones = self.locals["infos"], self.locals["dones"]
        self._step_rewards.append(np.array([[i["r_stepV"], i["r_stepH"]] for i in infos]))
        if not dones.any():
            return True
        if not dones.all():
            raise RuntimeError("the env copies must end their episodes together, at H")
        step_rewards = torch.as_tensor(np.stack(self._step_rewards, axis=1))  # (n, H, 2)
        self._step_rewards = []
        returns = self.study_return.total(step_rewards)
        haptic = self.study_return.terms(step_rewards).haptic
        actions = policy_actions(self.model, self.model.get_env(), self.task, self.nominal_start)
        norm = torch.linalg.vector_norm(
            torch.cat([p.detach().flatten() for p in self.model.policy.parameters()])
        )
        for i in range(len(infos)):
            self.rows.append(
                {
                    "update": self.updates + 1,
                    "return": float(returns[i]),
                    "visual_outcome": float(step_rewards[i, -1, 0]),
                    "haptic_outcome": float(step_rewards[i, -1, 1]),
                    "haptic_term": float(haptic[i]),
                    "baseline": np.nan,
                    "param_norm": float(norm),
                    **{f"mean_action_{a}": float(actions[0, a]) for a in range(actions.shape[1])},
                }
            )
        return True


@dataclass
class PPOLearner:
    """One trained PPO learner: its log, R_init row, evaluations and the model."""

    log: pd.DataFrame  # log_columns(A), agent = 'ppo'
    reference: dict  # agent, condition, seed, r_init
    evaluations: pd.DataFrame  # EVALUATION_COLUMNS
    model: PPO  # its env (model.get_env()) is the VecNormalize with the final statistics


def train_ppo_learner(
    task: RBFNPushTask,
    reward,
    gamma: float,
    ppo_cfg,
    seed: int,
    eval_every: int = 0,
    eval_episodes: int = 1000,
    eval_seed: int = 0,
) -> PPOLearner:
    """Train one PPO learner for exactly ``ppo_cfg.max_episodes`` episodes (module doc).

    ``reward``: a :class:`~pushpath.config.RewardConfig`; ``gamma``: the study's discount
    inside the return (the agents'), not PPO's; ``ppo_cfg``: a
    :class:`~pushpath.config.comparison.PPOConfig`; ``eval_every``: the evaluation
    schedule's step (0: none); R_init uses ``eval_episodes`` episodes, ``eval_seed``.
    Raises ValueError unless ``rollout_episodes`` divides ``max_episodes``.
    """
    budget, per_rollout = ppo_cfg.max_episodes, ppo_cfg.rollout_episodes
    if budget % per_rollout:
        raise ValueError(
            f"ppo.rollout_episodes={per_rollout} must divide ppo.max_episodes={budget} "
            "(whole rollouts, exactly the budget)"
        )
    study_return = StudyReturn.of_reward(reward, gamma)
    schedule = evaluation_episodes(eval_every, budget)
    with single_thread():
        env = make_vec_env(task, study_return, ppo_cfg)
        model = make_ppo(env, ppo_cfg, int(seed))
        recorder = Recorder(task, study_return, schedule, eval_episodes, eval_seed)
        model.learn(total_timesteps=budget * task.horizon, callback=recorder)
        recorder.finish()
    ids = {"agent": AGENT, "condition": reward.name, "seed": int(seed)}
    log = pd.DataFrame(recorder.rows).assign(
        **ids, learner=0, episode=np.arange(1, len(recorder.rows) + 1)
    )
    evaluations = pd.DataFrame(
        {**ids, "episode": schedule, "visual_outcome": [recorder.evaluations[e] for e in schedule]},
        columns=EVALUATION_COLUMNS,
    )
    return PPOLearner(
        log=log[log_columns(task.action_dim)],
        reference={**ids, "r_init": recorder.r_init},
        evaluations=evaluations.astype({"episode": np.int64}),
        model=model,
    )
