"""Williams' episodic REINFORCE (the slides' Algorithm 1), batched over learners.

For each episode j = 1, 2, ... and every learner at once:

    run one episode with pi_theta, return r
    e     = sum_k grad_theta log pi(u_k | x_k)     (the slide writes grad pi; log is meant)
    b     = b + (r - b) / j                        running mean of the returns, incl. this one
    theta = theta + alpha (r - b) e

with the table's alpha = 0.005, sigma = 0.4 and the tanh MLP 3-8-2 mean
(:class:`MLPGaussianPolicy`). Shapes: ``L`` learners, ``P`` parameters.

The baseline and its bias. ``(r - b) e`` estimates grad J without bias only
for a baseline that does not depend on the episode it multiplies (then
``E[b e] = b E[e] = 0``). The slides' running mean includes the current
episode, ``b_j = (1/j) sum_{i<=j} r_i``, so ``(r_j - b_j) e_j = ((1 - 1/j) r_j
- (1/j) sum_{i<j} r_i) e_j`` has expectation ``(1 - 1/j) grad J``: the first
step is exactly zero, and over episodes 1..N the expected steps sum to ``(N -
H_N) grad J``, a shrink of ``(1 - H_N / N)`` on their mean (``H_N`` the
harmonic number; 0.71 for N = 10, 0.996 for N = 2000). This is Algorithm 1 as
the slides write it, kept as such; tests/agents/test_exact_gradients.py
measures the shrink on the linear-quadratic task against its exact gradient.
"""

from __future__ import annotations

import torch

from ..config import AgentConfig, ReinforceConfig
from ..progress import track
from ..tasks import BatchedTask
from .evaluation import Snapshots, snapshot_fields
from .learners import Learners, TrainingResult, check_divergence
from .policies import DTYPE, GaussianPolicy, MLPGaussianPolicy
from .rollout import rollout
from .start import TrainingStart


def reinforce_policy(task: BatchedTask, cfg: ReinforceConfig) -> MLPGaussianPolicy:
    """The table's policy: Gaussian, tanh MLP mean on the state normalised by the task's box
    (reads ``cfg.hidden_units`` and ``cfg.sigma``)."""
    return MLPGaussianPolicy(
        task.state_low, task.state_high, cfg.hidden_units, task.action_dim, cfg.sigma
    )


def reinforce_gradient(
    returns: torch.Tensor, eligibility: torch.Tensor, baseline: torch.Tensor
) -> torch.Tensor:
    """Per-episode gradient estimates ``(r - b) e`` ``(L, E, P)``.

    ``returns (L, E)``, ``eligibility (L, E, P)``, ``baseline (L,)``. Unbiased
    only for a baseline that does not depend on the episode; the running mean
    of :func:`train_reinforce` does, see "The baseline and its bias" in the module
    docstring.
    """
    return (returns - baseline.unsqueeze(1)).unsqueeze(-1) * eligibility


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def train_reinforce(
    task: BatchedTask,
    cfg: AgentConfig,
    learners: Learners,
    *,
    policy: GaussianPolicy | None = None,
    initial_params: torch.Tensor | None = None,
    progress: bool = False,
    eval_every: int = 0,
) -> TrainingResult:
    """Train ``L`` independent REINFORCE learners together for ``cfg.max_episodes`` episodes.

    Reads only the shared :class:`~pushpath.config.AgentConfig` fields (``max_episodes``,
    ``gamma``, ``learning_rate``, ``max_param_norm``; ``state_dim``, ``action_dim`` and
    ``horizon`` are checked against the task), so any agent's config trains with it; the
    default policy, the table's MLP (:func:`reinforce_policy`), needs a
    :class:`~pushpath.config.ReinforceConfig`; ``initial_params (L, P)`` default to each learner's
    own draw (:meth:`GaussianPolicy.initial_params` from its generator, before
    any episode noise). ``eval_every > 0`` keeps the parameters every that many
    episodes (:mod:`.evaluation`). Raises :class:`DivergenceError` naming seed and episode.
    """
    start = TrainingStart.of(task, cfg, learners, policy, reinforce_policy, initial_params)
    policy, initial_params, params = start.policy, start.initial_params, start.params
    noise, k, nominal_start, log = start.noise, start.reward_weights, start.nominal_start, start.log
    baseline = torch.zeros(len(learners), dtype=DTYPE)
    snapshots = Snapshots(eval_every, cfg.max_episodes, params)

    episodes = range(1, cfg.max_episodes + 1)
    for j in track(episodes, len(episodes), "REINFORCE", "episodes", show=progress):
        initial_noise, action_noise = noise.next(1)
        episode = rollout(
            task, policy, params, initial_noise, action_noise, k, cfg.gamma, learners.end_factor
        )
        returns = episode.returns[:, 0]  # (L,)
        # updated before the step, as Algorithm 1: shrinks the step by (1 - 1/j) (module docstring)
        baseline = baseline + (returns - baseline) / j
        log.record(
            slice(j - 1, j),
            j,
            episode.returns,
            episode.step_rewards,
            episode.terms.haptic,
            baseline,
            params,
            policy.mean(params, nominal_start)[:, 0],
        )
        gradient = reinforce_gradient(episode.returns, episode.eligibility, baseline)[:, 0]
        before, params = params, params + cfg.learning_rate * gradient
        check_divergence(learners, j, episode.returns, params, cfg.max_param_norm)
        snapshots.advance(j - 1, j, before, params)

    return TrainingResult(
        agent="reinforce",
        learners=learners,
        policy=policy,
        initial_params=initial_params,
        params=params,
        log=log.frame("reinforce", learners),
        **snapshot_fields(snapshots),
    )
