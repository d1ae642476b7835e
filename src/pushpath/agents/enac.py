"""Peters' episodic Natural Actor-Critic (the slides' Algorithm 2), batched over learners.

Repeat, for every learner at once: run a batch of ``m`` episodes with
``pi_theta``; with ``psi_i = sum_k grad log pi(u_k | x_k)`` the eligibility and
``R_i`` the study's return of episode i, form (sums over the batch, which is
how the slide's ``<.>`` must be read for its ``Q`` to be right, see below)

    F     = sum_i psi_i psi_i^T + m lambda I       Fisher matrix (ridge lambda)
    g     = sum_i psi_i R_i                        vanilla gradient
    phi   = sum_i psi_i                            eligibility
    r_bar = sum_i R_i                              average reward (times m)
    Q     = (1/m) (1 + phi^T (m F - phi phi^T)^-1 phi)
    b     = Q (r_bar - phi^T F^-1 g)               baseline
    g_n   = F^-1 (g - phi b)                       natural gradient

and update ``theta += alpha g_n`` (``update: standard``, the slides'), ``theta += alpha
g_n / ||g_n||`` (``update: scale_free``: a step of length alpha whatever the return's
scale; ``g_n`` is proportional to the return's unit, so the standard step is not) or,
the slide's literal form, ``theta = (1 - alpha/n) theta + (alpha/n) g_n`` (``update: literal``) with
``n`` the 1-based index of the update (the slide leaves ``n`` undefined; as
Algorithm 1's ``1/j``, it makes ``theta`` a damped running average of the
``g_n``: a parameter set to a gradient, the dimensional oddity docs/design.md notes).

Why these formulas: ``(g_n, b)`` is the least-squares fit of the returns by the
compatible function, ``R_i ~ psi_i^T w + b``; its normal equations
``F w + phi b = g``, ``phi^T w + m b = r_bar`` solve to exactly the above with
sums (with batch means the slide's ``Q`` would be off by ``m`` in its second
term). The ridge ``m lambda I`` is ``lambda I`` added to the mean Fisher
``<psi psi^T>``: ridge regression on ``w`` with an unpenalised baseline. It
keeps both solves well posed when ``m <= P`` (e.g. the last, partial batch)
and is the only regularisation: the solves are Cholesky solves that raise if
a matrix is still not positive definite, never a silent pseudo-inverse.

Budget: ``max_episodes`` episodes in batches of ``m``; the last batch is
smaller when ``m`` does not divide the budget. Shapes: ``L`` learners, ``m``
episodes a batch, ``P`` parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from ..config import NACConfig
from ..progress import Bar
from ..tasks import BatchedTask
from .evaluation import Snapshots, snapshot_fields
from .learners import Learners, TrainingResult, check_divergence
from .policies import GaussianPolicy, RBFGaussianPolicy
from .rollout import rollout
from .start import TrainingStart


class SingularFisherError(ArithmeticError):
    """A linear system of eNAC is not positive definite even with the configured ridge.

    Fields: ``learner`` (index in its batch), ``matrix`` (which system), and once the
    trainer knows them ``seed``, ``condition``, ``episode`` (the batch's first episode)
    and ``last_episode``. Raised only for finite batches: a learner whose returns,
    eligibilities or parameters diverged raises :class:`DivergenceError` instead.
    """

    def __init__(
        self,
        learner: int,
        matrix: str,
        seed: int | None = None,
        condition: str | None = None,
        episode: int | None = None,
        last_episode: int | None = None,
    ):
        self.learner, self.matrix = learner, matrix
        self.seed, self.condition = seed, condition
        self.episode, self.last_episode = episode, last_episode
        where = (
            ""
            if episode is None
            else f"seed {seed}, condition {condition!r}, episodes {episode}-{last_episode}: "
        )
        super().__init__(where + self.reason)

    @property
    def reason(self) -> str:
        return (
            f"{self.matrix} of learner {self.learner} is not positive definite; increase "
            "agent.ridge or the batch size agent.batch_size"
        )


@dataclass(frozen=True)
class NaturalGradient:
    natural_gradient: torch.Tensor  # g_n (L, P)
    baseline: torch.Tensor  # b (L,)


def enac_policy(task: BatchedTask, cfg: NACConfig) -> RBFGaussianPolicy:
    """The table's policy: Gaussian, linear in ``feature_dim`` normalised RBF features
    (reads ``cfg.feature_dim`` and ``cfg.sigma``)."""
    return RBFGaussianPolicy(
        task.state_low, task.state_high, cfg.feature_dim, task.action_dim, cfg.sigma
    )


def _cholesky(matrix: torch.Tensor, what: str) -> torch.Tensor:
    factor, info = torch.linalg.cholesky_ex(matrix)
    if (info != 0).any():
        learner = int(torch.nonzero(info)[0])
        raise SingularFisherError(learner, what)
    return factor


def enac_natural_gradient(
    eligibility: torch.Tensor, returns: torch.Tensor, ridge: float
) -> NaturalGradient:
    """Natural gradient ``g_n (L, P)`` and baseline ``b (L,)`` of one batch per learner.

    ``eligibility`` ``psi (L, m, P)`` (summed scores of each episode),
    ``returns`` ``R (L, m)``, ``ridge`` ``lambda`` added to the mean Fisher.
    """
    m, n_params = eligibility.shape[1], eligibility.shape[2]
    eye = torch.eye(n_params, dtype=eligibility.dtype)
    fisher = torch.einsum("lip,liq->lpq", eligibility, eligibility) + m * ridge * eye
    vanilla = torch.einsum("lip,li->lp", eligibility, returns)
    phi = eligibility.sum(dim=1)
    reward_sum = returns.sum(dim=1)

    fisher_factor = _cholesky(fisher, "Fisher matrix F")
    solved = torch.cholesky_solve(torch.stack([vanilla, phi], dim=-1), fisher_factor)
    fisher_inv_g, fisher_inv_phi = solved[..., 0], solved[..., 1]
    centred = m * fisher - phi.unsqueeze(-1) * phi.unsqueeze(-2)  # m F - phi phi^T
    centred_inv_phi = torch.cholesky_solve(
        phi.unsqueeze(-1), _cholesky(centred, "m F - phi phi^T")
    )[..., 0]
    q = (1.0 + (phi * centred_inv_phi).sum(-1)) / m
    baseline = q * (reward_sum - (phi * fisher_inv_g).sum(-1))
    natural = fisher_inv_g - fisher_inv_phi * baseline.unsqueeze(-1)  # F^-1 (g - phi b)
    return NaturalGradient(natural_gradient=natural, baseline=baseline)


def apply_update(
    params: torch.Tensor, natural: torch.Tensor, learning_rate: float, update: int, rule: str
) -> torch.Tensor:
    """``theta += alpha g_n`` ('standard'), ``theta += alpha g_n / ||g_n||`` ('scale_free',
    per learner; a zero ``g_n`` leaves theta) or ``(1 - alpha/n) theta + (alpha/n) g_n``
    ('literal'). ``params``, ``natural`` ``(L, P)``; ``n`` = ``update``, the 1-based index.
    """
    if rule == "standard":
        return params + learning_rate * natural
    if rule == "scale_free":
        norm = torch.linalg.vector_norm(natural, dim=1, keepdim=True)
        return params + learning_rate * natural / torch.where(norm > 0, norm, 1.0)
    if rule == "literal":
        step = learning_rate / update
        return (1.0 - step) * params + step * natural
    raise ValueError(f"agent.update={rule!r}: expected 'standard', 'scale_free' or 'literal'")


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def train_enac(
    task: BatchedTask,
    cfg: NACConfig,
    learners: Learners,
    *,
    policy: GaussianPolicy | None = None,
    initial_params: torch.Tensor | None = None,
    progress: bool = False,
    eval_every: int = 0,
) -> TrainingResult:
    """Train ``L`` independent eNAC learners together for ``cfg.max_episodes`` episodes.

    Reads the shared :class:`~pushpath.config.AgentConfig` fields (``max_episodes``,
    ``gamma``, ``learning_rate``, ``max_param_norm``; ``state_dim``, ``action_dim`` and
    ``horizon`` checked against the task) and NAC's own ``batch_size`` (m), ``ridge`` and
    ``update``. ``policy`` defaults to the table's RBF policy,
    which starts at ``W = 0``. ``eval_every > 0`` keeps the parameters every that many
    episodes (:mod:`.evaluation`). Raises :class:`DivergenceError` naming seed and
    episode, :class:`SingularFisherError` if a solve is not positive definite.
    """
    start = TrainingStart.of(task, cfg, learners, policy, enac_policy, initial_params)
    policy, initial_params, params = start.policy, start.initial_params, start.params
    noise, k, nominal_start, log = start.noise, start.reward_weights, start.nominal_start, start.log

    done, update = 0, 0
    snapshots = Snapshots(eval_every, cfg.max_episodes, params)
    with Bar(cfg.max_episodes, "eNAC", "episodes", show=progress) as bar:
        while done < cfg.max_episodes:
            update += 1
            size = min(cfg.batch_size, cfg.max_episodes - done)  # the last batch may be partial
            initial_noise, action_noise = noise.next(size)
            batch = rollout(
                task, policy, params, initial_noise, action_noise, k, cfg.gamma, learners.end_factor
            )
            check_divergence(
                learners, done + 1, batch.returns, params, cfg.max_param_norm, batch.eligibility
            )
            try:
                natural = enac_natural_gradient(batch.eligibility, batch.returns, cfg.ridge)
            except SingularFisherError as error:
                i = error.learner
                raise SingularFisherError(
                    i,
                    error.matrix,
                    learners.seeds[i],
                    learners.conditions[i],
                    done + 1,
                    done + size,
                ) from None
            log.record(
                slice(done, done + size),
                update,
                batch.returns,
                batch.step_rewards,
                batch.terms.haptic,
                natural.baseline,
                params,
                policy.mean(params, nominal_start)[:, 0],
            )
            before, params = (
                params,
                apply_update(
                    params, natural.natural_gradient, cfg.learning_rate, update, cfg.update
                ),
            )
            check_divergence(learners, done + 1, batch.returns, params, cfg.max_param_norm)
            snapshots.advance(done, done + size, before, params)
            done += size
            bar.update(size)

    return TrainingResult(
        agent="nac",
        learners=learners,
        policy=policy,
        initial_params=initial_params,
        params=params,
        log=log.frame("nac", learners),
        **snapshot_fields(snapshots),
    )
