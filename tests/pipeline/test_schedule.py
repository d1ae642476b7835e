"""Steps by their needs, several at once (pipeline.schedule), on toy steps that sleep."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
import time

import pytest

from pushpath.pipeline.kernel import with_environment
from pushpath.pipeline.schedule import NICENESS_OFF_PATH, critical_path, niceness, run_by_needs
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


def test_a_step_runs_after_the_steps_whose_kept_work_it_loads_when_they_are_in_the_plan():
    """Step 06 reads none of 04's and 05's outputs but loads their kept learners: it starts
    after them, though it is the longest of the ready steps; without them it runs alone."""
    plan = [
        *steps(("03", ())),
        *(Step(n, f"{n}.ipynb", (), needs=("03",)) for n in ("04", "05")),
        Step("06", "06.ipynb", (), needs=("03",), after=("04", "05")),
    ]
    expected = {"03": 1.0, "04": 2.0, "05": 2.0, "06": 50.0}
    for slots in (1, 2):
        record = Recorder({})
        run_by_needs(plan, record, slots, lambda s: expected[s.number])
        assert record.spans["06"][0] >= max(record.spans["04"][1], record.spans["05"][1])
    assert run_by_needs([plan[0], plan[3]], Recorder({}), 2) == ["outcome 03", "outcome 06"]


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


def test_the_critical_path_is_the_longest_chain_of_needs_and_only_it_runs_at_full_priority():
    # the pipeline's shape: 02 -> 03 -> 07 (the longest chain), 01 -> 08 and 06 beside it
    plan = steps(
        ("01", ()),
        ("02", ()),
        ("03", ("02",)),
        ("06", ("02", "03")),
        ("07", ("02", "03")),
        ("08", ("01",)),
    )
    seconds = {"01": 110, "02": 20, "03": 35, "06": 220, "07": 590, "08": 15}
    expected = lambda step: float(seconds[step.number])  # noqa: E731
    assert critical_path(plan, expected) == {"02", "03", "07"}
    nice = niceness(plan, expected)
    assert {n for n, v in nice.items() if v == 0} == {"02", "03", "07"}
    assert {nice[n] for n in ("01", "06", "08")} == {NICENESS_OFF_PATH}
    # a longer physics chain takes the path over; chains that tie are both on it
    seconds.update({"01": 600, "08": 100})
    assert critical_path(plan, expected) == {"01", "08"}
    seconds.update({"01": 545, "08": 100})
    assert critical_path(plan, expected) == {"01", "08", "02", "03", "07"}
    # no expected times (a first run): no path, every step at the usual priority
    assert critical_path(plan, lambda step: 0.0) == set()
    assert set(niceness(plan, lambda step: 0.0).values()) == {0}


def test_a_kernel_started_off_the_critical_path_runs_niced():
    manager = with_environment({}, niceness=7)()
    command = manager.format_kernel_cmd()
    assert command[:3] == [shutil.which("nice"), "-n", "7"]
    done = subprocess.run(
        [*command[:3], sys.executable, "-c", "import os; print(os.nice(0))"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert int(done.stdout) == min(19, os.nice(0) + 7)  # 19: the lowest priority
    assert with_environment({})().format_kernel_cmd()[0] != shutil.which("nice")


def test_every_step_runs_after_pipeline_steps_that_do_not_wait_for_it():
    """``Step.after`` names steps of the pipeline (a typo would be ignored silently), and no
    chain of needs and afters leads back to the step (it would never start)."""
    from pushpath.pipeline.steps import STEPS

    by_number = {step.number: step for step in STEPS}

    def waited_for(number: str) -> set[str]:
        step, found = by_number[number], set()
        for earlier in (*step.needs, *step.after):
            found |= {earlier, *waited_for(earlier)}
        return found

    for step in STEPS:
        assert set(step.after) <= set(by_number), step.number
        assert step.number not in waited_for(step.number), step.number
