"""Fixtures: the LQR with a known open-loop optimum, an RBFN simulator of the synthetic data."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from pushpath.config import load_config
from pushpath.tasks.lqr import LinearQuadraticTask


@pytest.fixture(scope="session")
def cfg():
    return load_config([])


@pytest.fixture(scope="session")
def rewards():
    # r_stepV in the return as the tasks give it (the LQR's rewards have no degrees to convert)
    unit = "reward.visual_unit=deg"
    return [load_config([f"reward={name}", unit]).reward for name in ("visual", "visual_haptic")]


@pytest.fixture(scope="session")
def lqr():
    """The push-shaped LQR with 10x the control gain: its optimum lies inside the +-60 deg box."""
    base = LinearQuadraticTask.default()
    return dataclasses.replace(base, control=10.0 * base.control)


@pytest.fixture(scope="session")
def lqr_optimum():
    """:func:`lqr_open_loop_optimum`, for the tests."""
    return lqr_open_loop_optimum


def lqr_open_loop_optimum(task: LinearQuadraticTask, k) -> torch.Tensor:
    """The exact best open-loop sequence ``(H, A)`` of the study's return, unclipped.

    With ``A = I``, ``x_t = x_0 + B S_t`` with ``S_t = u_0 + .. + u_{t-1}``; the
    return is a sum over t of concave quadratics each in its own ``S_t`` (the
    ``S_t`` are an invertible transform of ``U``), so each ``S_t`` is maximised
    alone: for t < H of ``-k_V q_V - k_H q_H`` (the discount factors out), for
    ``t = H`` of ``-q_V`` (r_end is visual only). Then ``u_t = S_{t+1} - S_t``.
    """
    b, qv, qh = task.control, task.visual_weight, task.haptic_weight
    c, x0 = task.visual_target, task.initial_mean
    kv, kh = k
    m = kv * qv + kh * qh
    s_mid = -torch.linalg.solve(b.T @ m @ b, b.T @ (m @ x0 - kv * qv @ c))
    s_end = -torch.linalg.solve(b.T @ qv @ b, b.T @ (qv @ x0 - qv @ c))
    s = torch.stack([s_mid] * (task.horizon - 1) + [s_end])
    return torch.diff(torch.cat([torch.zeros(1, 2, dtype=s.dtype), s]), dim=0)


@pytest.fixture(scope="session")
def surrogate():
    """The RBFN simulator fitted (small search) on the synthetic grid with a known response."""
    from pushpath.surrogate import fit_surrogate
    from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

    model, _ = fit_surrogate(synthetic_frame(), PK_REF, load_config(["profile=smoke"]).rbfn)
    return model


@pytest.fixture(scope="session")
def rbfn_task(surrogate, cfg):
    from pushpath.surrogate import RBFNPushTask

    # the synthetic response's lobe is positive yaw (tests/surrogate's known surface)
    return RBFNPushTask.from_config(surrogate, load_config(["lobe=minor"]))
