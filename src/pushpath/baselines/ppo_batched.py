"""PPO's learners of one condition trained as one batch: stable-baselines3's PPO, stacked.

:mod:`.ppo` trains one learner as SB3 does: its own ``PPO`` model, ``VecNormalize`` and
2,000 minibatch steps of a 64-64 network, so 60 learners pay SB3's per-step overhead 60
times. :func:`train_ppo_batch` runs the same algorithm for ``L`` seeds at once, each
learner's tensors a slice of a stacked one (as :mod:`pushpath.agents` batches REINFORCE
and NAC):

- **initial parameters and random streams are SB3's**: each learner's ``MlpPolicy`` is
  built by SB3 (:func:`~.ppo.make_ppo`, seeded); its parameters are stacked, and the
  global torch and numpy states right after that build become the learner's own
  generators: the action noise of every rollout step (torch) and the minibatch
  permutation of every epoch (numpy) are the draws SB3 would make;
- **VecNormalize** as SB3's: running mean and variance of the observations (updated with
  every step's observations, the automatic reset's included) and of the discounted
  return (``ppo.gamma``), rewards divided by its standard deviation, both clipped at 10;
- **the update** as SB3's ``PPO.train``: GAE(``gae_lambda``) with no bootstrap past H,
  ``n_epochs`` passes over minibatches of ``batch_size``, advantages normalised per
  minibatch, the clipped surrogate, ``vf_coef`` (0.5) times the value MSE,
  ``ent_coef`` times the entropy, the gradient norm clipped at ``max_grad_norm`` (0.5)
  per learner, Adam (eps 1e-5).

Stacked products round differently from one learner's (``baddbmm`` against ``addmm``),
and learning amplifies round-off: a batch equals SB3's learners to float32 round-off over
a few updates (tested) and statistically over a full run (the share learned and the
medians; measured in the step-06 record). The log, R_init and evaluations are those of
:func:`~.ppo.train_ppo_learner` (its module doc), row for row.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from torch import nn

from ..agents.evaluation import EVALUATION_COLUMNS, evaluation_episodes
from ..jobs import start_jobs
from ..metrics.optimum import single_thread
from ..progress import track
from ..surrogate import RBFNPushTask
from ..tasks import DTYPE, StudyReturn
from .ppo import AGENT, log_columns, make_ppo, make_vec_env, to_actions
from .ppo_stacked import RunningMeanStd, StackedActorCritic, gaussian_log_prob

ADAM_EPS = 1e-5  # SB3's ActorCriticPolicy gives Adam eps=1e-5
MAX_GRAD_NORM = 0.5  # SB3 PPO's default
VF_COEF = 0.5  # SB3 PPO's default
NORM_CLIP = 10.0  # VecNormalize's clip_obs and clip_reward


@dataclass
class Learners:
    """What SB3 gives each learner at its start: parameters and random streams."""

    policies: list[nn.Module]
    action_noise: list[torch.Generator]  # SB3's global torch stream after the build
    permutations: list[np.random.RandomState]  # SB3's global numpy stream after the build

    @classmethod
    def of_sb3(cls, task, study_return, ppo_cfg, seeds: Sequence[int]) -> Learners:
        policies, noise, permutations = [], [], []
        for seed in seeds:
            model = make_ppo(make_vec_env(task, study_return, ppo_cfg), ppo_cfg, int(seed))
            policies.append(model.policy)
            noise.append(torch.Generator().set_state(torch.get_rng_state()))
            state = np.random.RandomState()
            state.set_state(np.random.get_state())  # noqa: NPY002 (SB3 draws from the global)
            permutations.append(state)
        return cls(policies, noise, permutations)


class InitialStates:
    """Each learner's env copies' initial states, as :class:`SurrogatePushVecEnv` draws
    them: copy ``i`` of the learner seeded ``s`` is seeded ``s * n + i`` (module doc of
    :mod:`.ppo`), one ``standard_normal((1, S))`` per episode."""

    def __init__(self, task: RBFNPushTask, seeds: Sequence[int], copies: int) -> None:
        from gymnasium.utils import seeding

        self.task = task
        self.generators = [
            seeding.np_random(int(seed) * copies + i)[0] for seed in seeds for i in range(copies)
        ]

    def draw(self) -> torch.Tensor:
        """Initial states ``(L * n, S)`` of the next episode of every copy."""
        noise = np.concatenate(
            [g.standard_normal((1, self.task.state_dim)) for g in self.generators]
        )
        return self.task.reset(torch.as_tensor(noise, dtype=DTYPE))


class Batch:
    """``L`` PPO learners of one condition (module doc): :meth:`train` fills the rows."""

    def __init__(self, task, study_return, ppo_cfg, seeds, eval_every, eval_episodes, eval_seed):
        self.task, self.study_return, self.cfg = task, study_return, ppo_cfg
        self.seeds = [int(s) for s in seeds]
        self.n, self.L = ppo_cfg.rollout_episodes, len(self.seeds)
        learners = Learners.of_sb3(task, study_return, ppo_cfg, self.seeds)
        self.net = StackedActorCritic(learners.policies)
        self.noise, self.permutations = learners.action_noise, learners.permutations
        self.optimizer = torch.optim.Adam(
            self.net.parameters(), lr=ppo_cfg.learning_rate, eps=ADAM_EPS
        )
        self.obs_stats = RunningMeanStd(self.L, (task.state_dim,))
        self.return_stats = RunningMeanStd(self.L)
        self.starts = InitialStates(task, self.seeds, self.n)
        self.schedule = evaluation_episodes(eval_every, ppo_cfg.max_episodes)
        self.eval_episodes, self.eval_seed = eval_episodes, eval_seed
        self.nominal = task.reset(torch.zeros(1, task.state_dim, dtype=DTYPE))
        self.rows: list[list[dict]] = [[] for _ in self.seeds]
        self.evaluations: dict[int, torch.Tensor] = {}  # episode -> (L,) visual outcome
        self.r_init = torch.full((self.L,), float("nan"), dtype=DTYPE)

    # -- the policy as the learners act ------------------------------------------------------
    def normalise(self, states: torch.Tensor) -> torch.Tensor:
        """Observations ``(L, N, S)`` float32 of states ``(L, N, S)``, current statistics."""
        mean, scale = self.obs_stats.mean[:, None, :], self.obs_stats.scale()[:, None, :]
        return ((states - mean) / scale).clamp(-NORM_CLIP, NORM_CLIP).to(torch.float32)

    def mean_actions(self, states: torch.Tensor) -> torch.Tensor:
        """Noise-free actions ``(L, N, A)`` in rad at states ``(L, N, S)``."""
        with torch.no_grad():
            mean, _, _ = self.net(self.normalise(states))
        return to_actions(self.task, mean)

    def _evaluate(self, updates: int) -> None:
        due = [e for e in self.schedule if e // self.n == updates]
        if not due:
            return
        states = self.nominal.expand(self.L, -1)
        for _ in range(self.task.horizon):
            actions = self.mean_actions(states[:, None, :])[:, 0]
            states, reward = self.task.step(states, actions)
        self.evaluations.update(dict.fromkeys(due, reward[:, 0].clone()))

    def _expected_return(self) -> torch.Tensor:
        """R_init ``(L,)``: :func:`~.ppo.policy_expected_return`, one generator's draws
        (the same for every learner, as there)."""
        generator = torch.Generator().manual_seed(self.eval_seed)
        episodes, task = self.eval_episodes, self.task
        noise = torch.randn(episodes, task.state_dim, generator=generator, dtype=DTYPE)
        states = task.reset(noise).expand(self.L, -1, -1)
        rewards = []
        for _ in range(task.horizon):
            eps = torch.randn(episodes, task.action_dim, generator=generator, dtype=DTYPE)
            with torch.no_grad():
                mean, std, _ = self.net(self.normalise(states))
            actions = to_actions(task, mean.to(DTYPE) + std.to(DTYPE) * eps)
            flat, reward = task.step(
                states.reshape(-1, task.state_dim), actions.reshape(-1, task.action_dim)
            )
            states = flat.view(self.L, episodes, task.state_dim)
            rewards.append(reward.view(self.L, episodes, 2))
        return self.study_return.total(torch.stack(rewards, dim=2)).mean(1)

    # -- one rollout: every learner's n whole episodes ---------------------------------------
    def _rollout(self, states: torch.Tensor, returns: torch.Tensor, update: int):
        task, L, n, H = self.task, self.L, self.n, self.task.horizon
        S, A = task.state_dim, task.action_dim
        obs, actions, values, log_probs, rewards, steps = [], [], [], [], [], []
        for t in range(1, H + 1):
            observed = self.normalise(states)
            with torch.no_grad():
                mean, std, value = self.net(observed)
                eps = torch.stack([torch.randn(n, A, generator=g) for g in self.noise])
                action = mean + eps * std  # torch's Normal.rsample: loc + eps * scale
                log_prob = gaussian_log_prob(action, mean, std)
            flat, step_rewards = task.step(
                states.reshape(-1, S), to_actions(task, action).reshape(-1, A)
            )
            reward = self.study_return.step_reward(t, H, step_rewards).to(torch.float32).view(L, n)
            states = flat.view(L, n, S)
            steps.append(step_rewards.view(L, n, 2))
            if t == H:
                states = self.starts.draw().view(L, n, S)  # SB3's automatic reset
            self.obs_stats.update(states)  # the reset's states too, as VecNormalize does
            if t == H:  # the Recorder logs after the step: with the statistics just updated
                self._log_episodes(torch.stack(steps, dim=2), update)
            returns = returns * self.cfg.gamma + reward.to(DTYPE)
            self.return_stats.update(returns)
            scaled = (reward / self.return_stats.scale()[:, None]).clamp(-NORM_CLIP, NORM_CLIP)
            obs.append(observed), actions.append(action), values.append(value)
            log_probs.append(log_prob), rewards.append(scaled.to(torch.float32))
        stacked = [torch.stack(x, dim=2) for x in (obs, actions, values, log_probs, rewards)]
        return states, torch.zeros_like(returns), stacked  # returns reset: every copy is done

    def _log_episodes(self, step_rewards: torch.Tensor, update: int) -> None:
        """One row per finished episode ``step_rewards`` ``(L, n, H, 2)`` (Recorder's)."""
        totals = self.study_return.total(step_rewards)
        haptic = self.study_return.terms(step_rewards).haptic
        actions = self.mean_actions(self.nominal.expand(self.L, 1, -1))[:, 0]
        norms = self.net.norms()
        for learner, rows in enumerate(self.rows):
            for i in range(self.n):
                rows.append(
                    {
                        "update": update,
                        "return": float(totals[learner, i]),
                        "visual_outcome": float(step_rewards[learner, i, -1, 0]),
                        "haptic_outcome": float(step_rewards[learner, i, -1, 1]),
                        "haptic_term": float(haptic[learner, i]),
                        "baseline": np.nan,
                        "param_norm": float(norms[learner]),
                        **{f"mean_action_{a}": float(x) for a, x in enumerate(actions[learner])},
                    }
                )

    # -- one update: SB3's PPO.train -----------------------------------------------------------
    def _advantages(self, values: torch.Tensor, rewards: torch.Tensor) -> torch.Tensor:
        """GAE ``(L, n, H)``: the episode ends at H (no bootstrap), as SB3's buffer does."""
        cfg, H = self.cfg, values.shape[-1]
        advantages = torch.zeros_like(values)
        last = torch.zeros_like(values[..., 0])
        for t in reversed(range(H)):
            if t == H - 1:
                delta = rewards[..., t] - values[..., t]  # next_non_terminal = 0 at H
                last = delta
            else:
                delta = rewards[..., t] + cfg.gamma * values[..., t + 1] - values[..., t]
                last = delta + cfg.gamma * cfg.gae_lambda * last
            advantages[..., t] = last
        return advantages

    def _update(self, rollout) -> None:
        cfg, L = self.cfg, self.L
        obs, actions, values, old_log_probs, rewards = rollout
        advantages = self._advantages(values, rewards)
        targets = advantages + values
        # SB3's buffer order: copy-major, step-minor (swap_and_flatten of (H, n))
        flat = [
            x.reshape(L, -1, *x.shape[3:])
            for x in (obs, actions, old_log_probs, advantages, targets)
        ]
        size = flat[0].shape[1]
        rows = torch.arange(L)[:, None]
        for _ in range(cfg.n_epochs):
            order = torch.as_tensor(np.stack([p.permutation(size) for p in self.permutations]))
            for start in range(0, size, cfg.batch_size):
                index = order[:, start : start + cfg.batch_size]
                o, a, old, adv, target = (x[rows, index] for x in flat)
                mean, std, value = self.net(o)
                log_prob = gaussian_log_prob(a, mean, std)
                adv = (adv - adv.mean(1, keepdim=True)) / (adv.std(1, keepdim=True) + 1e-8)
                ratio = torch.exp(log_prob - old)
                clipped = ratio.clamp(1 - cfg.clip_range, 1 + cfg.clip_range)
                policy_loss = -torch.min(adv * ratio, adv * clipped).mean(1)
                value_loss = (target - value).square().mean(1)
                entropy = (0.5 + 0.5 * math.log(2 * math.pi) + std.log()).sum(-1)  # (L, 1)
                entropy_loss = -entropy.mean(1)
                loss = policy_loss + cfg.ent_coef * entropy_loss + VF_COEF * value_loss
                self.optimizer.zero_grad()
                loss.sum().backward()  # learners share no parameter: each gets its own gradient
                self.net.clip_grad_norms_(MAX_GRAD_NORM)
                self.optimizer.step()

    def train(self, desc: str = "PPO") -> None:
        """Every learner for exactly ``max_episodes`` episodes in whole rollouts (progress
        under ``desc``, :mod:`pushpath.progress`)."""
        L, n = self.L, self.n
        states = self.starts.draw().view(L, n, self.task.state_dim)
        self.obs_stats.update(states)  # VecNormalize.reset
        returns = torch.zeros(L, n, dtype=DTYPE)
        updates = self.cfg.max_episodes // n
        for update in track(range(updates), updates, desc, "updates", show=False):
            if update == 0:
                self.r_init = self._expected_return()
            self._evaluate(update)
            states, returns, rollout = self._rollout(states, returns, update + 1)
            self._update(rollout)
        self._evaluate(updates)

    def frames(self, condition: str) -> tuple[pd.DataFrame, list[dict], pd.DataFrame]:
        """The log, the R_init rows and the evaluations, seed by seed (as :mod:`.ppo`'s)."""
        logs, references, evaluations = [], [], []
        for learner, seed in enumerate(self.seeds):
            ids = {"agent": AGENT, "condition": condition, "seed": seed}
            rows = self.rows[learner]
            logs.append(
                pd.DataFrame(rows).assign(**ids, learner=0, episode=np.arange(1, len(rows) + 1))
            )
            references.append({**ids, "r_init": float(self.r_init[learner])})
            outcomes = [float(self.evaluations[e][learner]) for e in self.schedule]
            evaluations.append(
                pd.DataFrame(
                    {**ids, "episode": self.schedule, "visual_outcome": outcomes},
                    columns=EVALUATION_COLUMNS,
                ).astype({"episode": np.int64})
            )
        log = pd.concat(logs, ignore_index=True)[log_columns(self.task.action_dim)]
        return log, references, pd.concat(evaluations, ignore_index=True)


def train_ppo_batch(
    task: RBFNPushTask,
    reward,
    gamma: float,
    ppo_cfg,
    seeds: Sequence[int],
    eval_every: int = 0,
    eval_episodes: int = 1000,
    eval_seed: int = 0,
) -> tuple[pd.DataFrame, list[dict], pd.DataFrame]:
    """Train one PPO learner per seed of one condition as one batch (module doc); give the
    log, R_init rows and evaluations of :func:`~.ppo.train_ppo_learner`, seed after seed.

    ``reward``: a :class:`~pushpath.config.RewardConfig`; ``gamma``: the study's discount
    inside the return; ``ppo_cfg``: ``cfg.ppo``. Raises ValueError unless
    ``rollout_episodes`` divides ``max_episodes`` and ``batch_size`` divides a rollout.
    """
    if ppo_cfg.max_episodes % ppo_cfg.rollout_episodes:
        raise ValueError(
            f"ppo.rollout_episodes={ppo_cfg.rollout_episodes} must divide "
            f"ppo.max_episodes={ppo_cfg.max_episodes} (whole rollouts, exactly the budget)"
        )
    study_return = StudyReturn.of_reward(reward, gamma)
    with single_thread():
        batch = Batch(task, study_return, ppo_cfg, seeds, eval_every, eval_episodes, eval_seed)
        batch.train(f"PPO {reward.name} ({len(seeds)} learners)")
    return batch.frames(reward.name)


@dataclass
class PPORun:
    """PPO learners of several conditions and seeds, their frames concatenated."""

    log: pd.DataFrame  # log_columns(A), one row per condition, seed and episode
    references: pd.DataFrame  # agent, condition, seed, r_init
    evaluations: pd.DataFrame  # EVALUATION_COLUMNS


def _condition_frames(task, reward, gamma, ppo_cfg, metrics_cfg, seeds):
    return train_ppo_batch(
        task,
        reward,
        gamma,
        ppo_cfg,
        seeds,
        metrics_cfg.eval_every,
        metrics_cfg.eval_episodes,
        metrics_cfg.eval_seed,
    )


def ppo_jobs(
    task: RBFNPushTask,
    rewards: Mapping[str, object],
    gamma: float,
    ppo_cfg,
    metrics_cfg,
    seeds: Sequence[int],
) -> dict[str, object]:
    """One joblib ``delayed`` job per condition, its learners one batch
    (:func:`train_ppo_batch`): condition name -> job; :func:`ppo_run` joins their results.

    ``rewards``: condition name -> :class:`~pushpath.config.RewardConfig`; ``gamma``: the
    study's discount inside the return; ``ppo_cfg``: ``cfg.ppo``; ``metrics_cfg``:
    ``cfg.metrics`` (``eval_every``; ``eval_episodes`` and ``eval_seed`` for R_init).
    Every learner is seeded: the same numbers in any process.
    """
    from joblib import delayed

    seeds = [int(seed) for seed in seeds]
    return {
        name: delayed(_condition_frames)(task, reward, gamma, ppo_cfg, metrics_cfg, seeds)
        for name, reward in rewards.items()
    }


def ppo_run(results: Iterable[tuple[pd.DataFrame, list[dict], pd.DataFrame]]) -> PPORun:
    """The :class:`PPORun` of :func:`ppo_jobs`' results, in the order given."""
    logs, references, evaluations = zip(*results, strict=True)
    return PPORun(
        log=pd.concat(logs, ignore_index=True),
        references=pd.DataFrame([row for rows in references for row in rows]),
        evaluations=pd.concat(evaluations, ignore_index=True),
    )


def run_ppo_learners(
    task: RBFNPushTask,
    rewards: Mapping[str, object],
    gamma: float,
    ppo_cfg,
    metrics_cfg,
    seeds: Sequence[int],
    n_jobs: int = 1,
) -> PPORun:
    """:func:`ppo_jobs` run in ``n_jobs`` worker processes (joblib's: 1 in this process,
    -1 one per core) and joined: the :class:`PPORun`, condition by condition, seed by seed."""
    jobs = ppo_jobs(task, rewards, gamma, ppo_cfg, metrics_cfg, seeds)
    with start_jobs(jobs, n_jobs) as started:
        done = started()
    return ppo_run(done[name] for name in jobs)
