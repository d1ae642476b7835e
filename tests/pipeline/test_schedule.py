"""Steps by their needs, several at once (pipeline.schedule), on toy steps that sleep."""

from __future__ import annotations

import threading
import time

import pytest

from pushpath.pipeline.schedule import run_by_needs
from pushpath.pipeline.steps import Step


def steps(*needs_of: tuple[str, tuple[str, ...]]) -> list[Step]:
    return [Step(number, f"{number}.ipynb", (), needs=needs) for number, needs in needs_of]


class Recorder:
    """``run_one`` that sleeps ``seconds[number]`` and records when each step ran."""

    def __init__(self, seconds: dict[str, float], fail: str | None = None):
        self.seconds, self.fail = seconds, fail
        self.spans: dict[str, tuple[float, float]] = {}
        self.lock = threading.Lock()

    def __call__(self, step: Step) -> str:
        start = time.monotonic()
        time.sleep(self.seconds.get(step.number, 0.05))
        with self.lock:
            self.spans[step.number] = (start, time.monotonic())
        if step.number == self.fail:
            raise RuntimeError(f"step {step.number} failed")
        return f"outcome {step.number}"

    def overlap(self, a: str, b: str) -> bool:
        (a0, a1), (b0, b1) = self.spans[a], self.spans[b]
        return a0 < b1 and b0 < a1


PLAN = steps(("00", ()), ("01", ()), ("02", ()), ("03", ("02",)), ("04", ("02", "03")))


def test_a_step_starts_only_after_the_steps_it_needs_and_outcomes_keep_plan_order():
    record = Recorder({"00": 0.3, "02": 0.1, "03": 0.1})
    outcomes = run_by_needs(PLAN, record, slots=2)
    assert outcomes == [f"outcome {n}" for n in ("00", "01", "02", "03", "04")]
    spans = record.spans
    assert spans["03"][0] >= spans["02"][1] and spans["04"][0] >= spans["03"][1]
    assert record.overlap("00", "02")  # 00 runs while 02 and 03 run in the other slot


def test_one_slot_runs_one_step_at_a_time():
    record = Recorder({})
    run_by_needs(PLAN, record, slots=1)
    ordered = sorted(record.spans.values())
    assert all(a[1] <= b[0] for a, b in zip(ordered, ordered[1:], strict=False))


def test_of_the_steps_ready_at_once_the_longest_expected_starts_first():
    record = Recorder({})
    expected = {"00": 1.0, "01": 50.0, "02": 5.0}
    run_by_needs(steps(("00", ()), ("01", ()), ("02", ())), record, 1, lambda s: expected[s.number])
    assert sorted(record.spans, key=lambda n: record.spans[n][0]) == ["01", "02", "00"]


def test_after_a_failure_no_step_starts_the_running_one_finishes_and_the_error_is_raised():
    record, lines = Recorder({"00": 0.4, "02": 0.05}, fail="02"), []
    with pytest.raises(RuntimeError, match="step 02 failed"):
        run_by_needs(
            steps(("00", ()), ("02", ()), ("03", ("02",)), ("05", ())), record, 2, log=lines.append
        )
    assert set(record.spans) == {"00", "02"}  # 03 needs the failed step; 05 never started
    assert lines == ["02 failed: waiting for 00 to finish"]


def test_steps_that_need_a_step_outside_the_plan_run_and_zero_slots_are_refused():
    assert run_by_needs(steps(("04", ("03",))), Recorder({}), 2) == ["outcome 04"]
    with pytest.raises(ValueError, match="at least 1"):
        run_by_needs(PLAN, Recorder({}), 0)
