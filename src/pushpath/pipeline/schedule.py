"""Steps run as soon as the steps they need are done, several at once.

Each step is a notebook in its own kernel process (with its own worker processes), so the
pipeline's threads only wait: with ``slots`` steps at a time, a step that leaves a core
idle (one process training, a serial fit) lends it to another. Every step computes the
same numbers at any slot count (its inputs are the finished outputs of the steps it
needs, its processes run under the same pins).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from typing import TypeVar

from .steps import Step

Outcome = TypeVar("Outcome")


def default_slots() -> int:
    """Steps at once by default: two where the machine has two cores or more, else one."""
    return 2 if (os.cpu_count() or 1) >= 2 else 1


def run_by_needs(
    plan: Sequence[Step],
    run_one: Callable[[Step], Outcome],
    slots: int,
    expected_s: Callable[[Step], float] = lambda step: 0.0,
    log: Callable[[str], None] = print,
    interrupt: Callable[[], object] = lambda: None,
) -> list[Outcome]:
    """``run_one(step)`` for every step of ``plan``, each once its needs and the steps it
    runs after (``Step.after``) in ``plan`` have finished, at most ``slots`` at a time; of
    the steps ready at once, the longest ``expected_s`` first (then plan order), so that a
    long step does not start last.
    Returns the outcomes in plan order.

    When a step raises, no further step starts; the steps already running finish (their
    outputs are complete and kept), then the first error is raised. On Ctrl-C (in this
    thread) ``interrupt()`` stops the running steps (the runner interrupts their kernels,
    which run in sessions of their own), each removes its own staging folder, then the
    KeyboardInterrupt is raised.
    """
    if slots < 1:
        raise ValueError(f"steps at once must be at least 1, got {slots}")
    # ready steps start longest first (each step's time read once), then in plan order
    rank = {step.number: (-expected_s(step), i) for i, step in enumerate(plan)}
    with ThreadPoolExecutor(max_workers=slots, thread_name_prefix="step") as pool:
        try:
            finished = _run(pool, plan, run_one, slots, rank, log)
        except KeyboardInterrupt:
            interrupt()  # before the pool waits for the running steps to end
            raise
    return [finished[step.number] for step in plan]


def _run(pool, plan, run_one, slots, rank, log) -> dict[str, object]:
    """:func:`run_by_needs`' loop: start what is ready (by ``rank``), wait for a step to end,
    repeat; step number -> outcome."""
    in_plan = {step.number for step in plan}
    pending, finished = list(plan), {}
    running: dict[Future, Step] = {}
    error: BaseException | None = None
    while running or (pending and error is None):
        ready = [
            step
            for step in pending
            if all(n in finished or n not in in_plan for n in (*step.needs, *step.after))
        ]
        ready.sort(key=lambda step: rank[step.number])
        while error is None and ready and len(running) < slots:
            step = ready.pop(0)
            pending.remove(step)
            running[pool.submit(run_one, step)] = step
        if not running:
            raise RuntimeError(f"steps {[s.number for s in pending]} need steps not run")
        done, _ = wait(running, return_when=FIRST_COMPLETED)
        for future in done:
            step = running.pop(future)
            if future.exception() is None:
                finished[step.number] = future.result()
            elif error is None:
                error = future.exception()
                if running:
                    names = ", ".join(s.name for s in running.values())
                    log(f"{step.name} failed: waiting for {names} to finish")
    if error is not None:
        raise error
    return finished


NICENESS_OFF_PATH = 10
"""The CPU niceness of a step off the critical path (0 on it): the machine serves the chain
that decides the pipeline's end first, and the other steps take the cores it leaves idle."""


def critical_path(plan: Sequence[Step], expected_s: Callable[[Step], float]) -> set[str]:
    """The numbers of the steps on the longest chain of needs in ``plan`` by ``expected_s``
    (all of the chains that tie). Empty when no step has an expected time."""
    by_number = {step.number: step for step in plan}
    needed_by = {n: [s.number for s in plan if n in s.needs] for n in by_number}
    head: dict[str, float] = {}  # longest chain ending with the step, the step included
    tail: dict[str, float] = {}  # longest chain starting with it

    def head_of(n: str) -> float:
        if n not in head:
            needs = [m for m in by_number[n].needs if m in by_number]
            head[n] = expected_s(by_number[n]) + max(map(head_of, needs), default=0.0)
        return head[n]

    def tail_of(n: str) -> float:
        if n not in tail:
            tail[n] = expected_s(by_number[n]) + max(map(tail_of, needed_by[n]), default=0.0)
        return tail[n]

    through = {n: head_of(n) + tail_of(n) - expected_s(by_number[n]) for n in by_number}
    longest = max(through.values(), default=0.0)
    return {n for n, t in through.items() if longest > 0.0 and t >= longest * (1 - 1e-9)}


def niceness(plan: Sequence[Step], expected_s: Callable[[Step], float]) -> dict[str, int]:
    """Each step's CPU niceness: 0 on the critical path, :data:`NICENESS_OFF_PATH` off it
    (every step 0 when none has an expected time)."""
    on_path = critical_path(plan, expected_s)
    return {s.number: 0 if not on_path or s.number in on_path else NICENESS_OFF_PATH for s in plan}
