"""The learned simulator as a batched episodic push task: the study's RBFN approximators,
or the GP or thin-plate regressors of the ``surrogate`` config group (:mod:`.backends`).

Follows :class:`pushpath.tasks.BatchedTask` (batch first, float64).

State ``x`` ``(B, 3)``: the fingertip's cumulative push since contact, as push
parameters (the simulator's input space).

=====  ===========  ====================================  ======
index  name         meaning                               unit
=====  ===========  ====================================  ======
0      theta        direction of the cumulative push,     deg
                    in the palm plane
1      alpha        its tilt, positive down into the palm  deg
2      P_l          its length                            mm
=====  ===========  ====================================  ======

Action ``u`` ``(B, 2)``: the direction of the next push increment.

=====  =====  ======================================  ======
index  name   meaning                                 unit
=====  =====  ======================================  ======
0      theta  sideways direction of the increment     rad
1      alpha  tilt of the increment (down positive)   rad
=====  =====  ======================================  ======

Each step advances the fingertip by ``P_max / H`` along ``d(u)``; the new
state is the cumulative displacement converted back to push parameters and
clipped to the measured range (``theta, alpha`` to the grid's bounds, ``P_l``
to ``[0, P_max]``): the simulator is never asked outside its data.

Step rewards of the new state ``x'`` (columns of the ``(B, 2)`` output):

- ``r_stepV(x') = V_r(x') . V_r'``: rotation (deg) along the desired unit
  rotation ``V_r'``; range about [-|V_r|max, |V_r|max] of the data.
- ``r_stepH(x') = -||pK(x') - pK'||``: PDC counts, <= 0, 0 at the initial grasp.
"""

from __future__ import annotations

import hashlib
import threading

import torch

from ..study import HAPTIC
from .model import Surrogate


def unit_directions(theta: torch.Tensor, alpha: torch.Tensor) -> torch.Tensor:
    """Unit push directions ``(..., 3)`` of angles in rad: the scene's d(theta, alpha)."""
    return torch.stack(
        [
            torch.cos(alpha) * torch.cos(theta),
            torch.cos(alpha) * torch.sin(theta),
            -torch.sin(alpha),
        ],
        dim=-1,
    )


def push_params(displacement: torch.Tensor) -> torch.Tensor:
    """Push parameters ``(..., 3)`` (theta deg, alpha deg, P_l mm) of displacements ``(..., 3)`` mm.

    The inverse of ``P_l d(theta, alpha)``; a zero displacement gives (0, 0, 0).
    """
    x, y, z = displacement.unbind(-1)
    length = displacement.norm(dim=-1)
    theta = torch.atan2(y, x)
    alpha = torch.asin((-z / length.clamp_min(1e-300)).clamp(-1.0, 1.0))
    return torch.stack([torch.rad2deg(theta), torch.rad2deg(alpha), length], dim=-1)


BLOCK_ROWS = 512  # rows per block of the fused evaluation (benchmarks/bench_simulator.py)


class FusedApproximators:
    """All four approximators evaluated as one network, for the hot loop.

    ``exp(-beta ||z - mu||^2) = exp(2 beta z.mu - beta ||mu||^2) * exp(-beta ||z||^2)``:
    one matrix product over every centre of every approximator, one in-place
    exp, one product with the block-diagonal weights, then a per-output row
    factor. The exponent is at most ``beta ||z||^2`` for ``z`` in [-1, 1]^3
    (states are clipped), so nothing overflows. Equal to evaluating each
    :class:`~pushpath.surrogate.rbfn.RBFN` (tested).
    """

    def __init__(self, surrogate: Surrogate) -> None:
        models = [surrogate.models[name] for name in ("visual", *HAPTIC)]
        first = models[0]
        self.scale = 2.0 / (first.high - first.low)
        self.offset = -first.low * self.scale - 1.0
        blocks, weights, betas, biases = [], [], [], []
        n_out = sum(m.weights.shape[1] for m in models)
        column = 0
        for model in models:
            beta = model.log_beta.exp()
            centres = model.centres.detach()
            blocks.append(
                torch.cat([2.0 * beta * centres, (-beta * (centres**2).sum(-1))[:, None]], dim=1)
            )
            block = torch.zeros(len(centres), n_out, dtype=torch.float64)
            width = model.weights.shape[1]
            block[:, column : column + width] = model.weights.detach()
            weights.append(block)
            betas += [beta.detach()] * width
            biases.append(model.bias.detach())
            column += width
        self.exponent_rows = torch.cat(blocks).T.contiguous()  # (4, J_total)
        self.weights = torch.cat(weights)  # (J_total, 6)
        self.betas = torch.stack(betas)  # (6,)
        self.bias = torch.cat(biases)  # (6,)
        self._local = threading.local()  # each thread's block buffer, made when first needed

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        del state["_local"]  # a worker process makes its own buffer
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._local = threading.local()

    def _block_buffer(self) -> torch.Tensor:
        buffer = getattr(self._local, "buffer", None)
        if buffer is None:
            with torch.inference_mode(False):  # a normal tensor: written in and out of that mode
                buffer = torch.empty(BLOCK_ROWS, self.weights.shape[0], dtype=torch.float64)
            self._local.buffer = buffer
        return buffer

    def __call__(self, states: torch.Tensor) -> torch.Tensor:
        """``[V_r (3), pK (3)]`` ``(B, 6)`` of states ``(B, 3)`` in the measured range.

        Evaluated in blocks of :data:`BLOCK_ROWS` rows through one preallocated
        activation buffer per thread: a fresh ``(B, J_total)`` tensor per step is tens of
        MB, above the allocator's mmap threshold, so every step would pay for page faults;
        a block also stays in cache between its two products. States that require a
        gradient are evaluated in one piece instead (``out=`` products are not
        differentiable).
        """
        z = states * self.scale + self.offset
        z_aug = torch.cat([z, torch.ones_like(z[:, :1])], dim=1)
        row_factor = torch.exp(-(z * z).sum(-1, keepdim=True) * self.betas)
        if torch.is_grad_enabled() and states.requires_grad:
            activations = (z_aug @ self.exponent_rows).exp()
            return (activations @ self.weights) * row_factor + self.bias
        outputs = torch.empty(len(states), len(self.bias), dtype=torch.float64)
        buffer = self._block_buffer()
        for start in range(0, len(states), BLOCK_ROWS):
            stop = min(start + BLOCK_ROWS, len(states))
            activations = buffer[: stop - start]
            torch.matmul(z_aug[start:stop], self.exponent_rows, out=activations).exp_()
            torch.matmul(activations, self.weights, out=outputs[start:stop])
        return outputs.mul_(row_factor).add_(self.bias)


class RBFNPushTask:
    """The study's learning problem on a simulator (see the module docstring).

    ``surrogate``: the study's RBFN (:class:`Surrogate`, evaluated by
    :class:`FusedApproximators`) or any object with ``low``, ``high``, ``pk_ref``,
    ``visual(x)``, ``haptic(x)`` and a fused ``outcomes(states) -> (B, 6)`` (a
    :class:`~pushpath.surrogate.backends.RegressorSimulator`).
    """

    state_dim = 3
    action_dim = 2

    def __init__(
        self,
        surrogate: Surrogate,
        desired_rotation,
        horizon: int,
        initial_noise_deg: float,
        initial_noise_mm: float,
    ) -> None:
        dtype = torch.float64
        self.surrogate = surrogate
        self.approximators = (
            FusedApproximators(surrogate)
            if isinstance(surrogate, Surrogate)
            else surrogate.outcomes
        )
        self.horizon = int(horizon)
        desired = torch.as_tensor(desired_rotation, dtype=dtype)
        self.desired = desired / desired.norm()
        self.pk_ref = torch.as_tensor(surrogate.pk_ref, dtype=dtype)
        self.state_low = torch.as_tensor(surrogate.low, dtype=dtype)
        self.state_high = torch.as_tensor(surrogate.high, dtype=dtype)
        self.p_max_mm = float(self.state_high[2])
        self.step_mm = self.p_max_mm / self.horizon
        self.action_low = torch.deg2rad(self.state_low[:2])
        self.action_high = torch.deg2rad(self.state_high[:2])
        self.initial_noise = torch.tensor(
            [initial_noise_deg, initial_noise_deg, initial_noise_mm], dtype=dtype
        )

    @classmethod
    def from_config(cls, surrogate: Surrogate, cfg) -> RBFNPushTask:
        """The task of a composed config: reward's V_r', agent's H, rbfn's initial noise."""
        return cls(
            surrogate,
            cfg.reward.desired_rotation,
            cfg.agent.horizon,
            cfg.rbfn.initial_noise_deg,
            cfg.rbfn.initial_noise_mm,
        )

    def fingerprint(self) -> str | None:
        """A SHA-256 of everything the task's numbers depend on: every tensor of the four
        RBFNs, the measured range, pK', V_r', H and the initial noise. Two tasks with one
        fingerprint step alike (a computation on one may be kept for the other,
        :mod:`pushpath.agents.kept`); None for a simulator other than the RBFN
        (:class:`Surrogate`), whose contents this cannot name."""
        if not isinstance(self.surrogate, Surrogate):
            return None
        digest = hashlib.sha256()
        named = [
            (f"{model}.{key}", tensor)
            for model in sorted(self.surrogate.models)
            for key, tensor in self.surrogate.models[model].state_dict().items()
        ]
        named += [(name, getattr(self.surrogate, name)) for name in ("low", "high", "pk_ref")]
        named += [("desired", self.desired), ("initial_noise", self.initial_noise)]
        named += [("horizon", self.horizon)]
        for name, value in named:
            array = torch.as_tensor(value).detach().contiguous().numpy()
            digest.update(f"{name} {array.dtype} {array.shape};".encode())
            digest.update(array.tobytes())
        return digest.hexdigest()

    def clip_state(self, states: torch.Tensor) -> torch.Tensor:
        """States ``(B, 3)`` clipped to the measured range."""
        return torch.maximum(torch.minimum(states, self.state_high), self.state_low)

    def reset(self, noise: torch.Tensor) -> torch.Tensor:
        """Initial states ``(B, 3)``: contact at zero push plus scaled noise ``(B, 3)``."""
        states = noise * self.initial_noise
        states = torch.cat([states[:, :2], states[:, 2:].abs()], dim=1)
        return self.clip_state(states)

    def step_rewards(self, states: torch.Tensor) -> torch.Tensor:
        """``[r_stepV, r_stepH]`` ``(B, 2)`` of states ``(B, 3)``."""
        outputs = self.approximators(states)
        visual = outputs[:, :3] @ self.desired
        haptic = -(outputs[:, 3:] - self.pk_ref).norm(dim=-1)
        return torch.stack([visual, haptic], dim=-1)

    def advance(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Next states ``(B, 3)``: ``P_max / H`` further along ``d(actions)`` (rad; clipped to
        the measured range). Kinematics only: the simulator is not asked."""
        actions = torch.maximum(torch.minimum(actions, self.action_high), self.action_low)
        theta, alpha = torch.deg2rad(states[:, 0]), torch.deg2rad(states[:, 1])
        displacement = states[:, 2:3] * unit_directions(theta, alpha)
        displacement = displacement + self.step_mm * unit_directions(actions[:, 0], actions[:, 1])
        return self.clip_state(push_params(displacement))

    def step(
        self, states: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """:meth:`advance`, and the step rewards of the next states."""
        next_states = self.advance(states, actions)
        return next_states, self.step_rewards(next_states)


def straight_push_states(
    theta_deg: float, alpha_deg: float, horizon: int, p_max_mm: float
) -> torch.Tensor:
    """States ``(H, 3)`` of a straight push: H equal steps along one direction."""
    lengths = torch.arange(1, horizon + 1, dtype=torch.float64) * (p_max_mm / horizon)
    angles = torch.tensor([theta_deg, alpha_deg], dtype=torch.float64).expand(horizon, 2)
    return torch.cat([angles, lengths[:, None]], dim=1)
