"""EpisodeNoise: time to draw the noise of 1e4, 1e5 and 1e6 episodes requested at once.

One learner on the push-shaped task (S = 3, H = 12, A = 2: 27 numbers an
episode), one torch thread. The refill draws whole blocks of
``NOISE_BLOCK_EPISODES`` and joins them once, so the time should grow
linearly with the episodes (``seconds_per_million`` about constant). Run from
the repo root:

    .venv/bin/python benchmarks/bench_episode_noise.py

Last line: one JSON object.
"""

from __future__ import annotations

import json
import time

import torch

from pushpath.agents import EpisodeNoise
from pushpath.tasks.lqr import LinearQuadraticTask

EPISODES = (10_000, 100_000, 1_000_000)


def seconds_to_draw(task, episodes: int) -> float:
    noise = EpisodeNoise([torch.Generator().manual_seed(0)], task)
    start = time.perf_counter()
    initial, actions = noise.next(episodes)
    elapsed = time.perf_counter() - start
    assert initial.shape == (1, episodes, task.state_dim)
    assert actions.shape == (1, episodes, task.horizon, task.action_dim)
    return elapsed


def main() -> None:
    torch.set_num_threads(1)
    task = LinearQuadraticTask.default()
    seconds = {str(n): round(seconds_to_draw(task, n), 4) for n in EPISODES}
    print(
        json.dumps(
            {
                "learners": 1,
                "numbers_per_episode": task.state_dim + task.horizon * task.action_dim,
                "seconds": seconds,
                "seconds_per_million": {
                    str(n): round(seconds[str(n)] * 1e6 / n, 3) for n in EPISODES
                },
            }
        )
    )


if __name__ == "__main__":
    main()
