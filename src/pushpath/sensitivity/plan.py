"""What the sweeps train: the learners, the grids, one job, and the rounds' job lists.

A *job* (:class:`Job`) is one learner at one step size (and, for the haptic sweep, one
haptic weight and reference) on 30 tuning or evaluation seeds: the unit a Hydra multirun
launches. A *round* is the jobs that can run side by side; the next round's jobs depend on
the previous round's results (the tuned step sizes):

=============  ====================================================================
round          jobs
=============  ====================================================================
curves         every learner x step of the grid, tuning seeds, both conditions
tuned          every learner at its best step per condition, evaluation seeds
haptic_tune    haptic learners x weights x references x steps around the visual
               condition's best, tuning seeds, visual-haptic only
haptic         each of those at its best step, evaluation seeds, visual-haptic only
=============  ====================================================================

Step sizes are written as ``step``: ``alpha = table alpha * (180/pi)^(step/2)``, half
powers of the deg/rad ratio, so step 0 is the table's value and steps +-2 its images under
the unit change (returns in rad train as step -2 with returns in deg, exactly, for
REINFORCE and eNAC ``alpha g_n`` on the visual reward).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from functools import cache

from ..config import ConfigError
from ..vocabulary import CONDITIONS

UNIT_RATIO = 180.0 / math.pi
"""deg per rad: the factor between the two readings of the return's unit."""

LEARNERS = {
    "reinforce": ("agent=reinforce",),
    "nac_standard": ("agent=nac", "agent.update=standard"),
    "nac_scale_free": ("agent=nac", "agent.update=scale_free"),
    "nac_literal": ("agent=nac", "agent.update=literal"),
}
"""Learner name -> the overrides that select it: REINFORCE and eNAC with each update rule
(``alpha g_n``, ``alpha g_n / ||g_n||``, the slides' ``(1 - alpha/n) theta + (alpha/n) g_n``)."""

LINEAR_IN_RETURN = ("reinforce", "nac_standard")
"""Learners whose update is linear in the return: for them (on the visual reward) returns in
rad train exactly as returns in deg at step -2. The scale-free step ignores the unit (rad
and deg are both step 0); the literal rule has no image on the grid."""


def printed_step(learner: str, condition: str, unit: str) -> float | None:
    """The grid step (returns in deg) that trains as the learner's table with returns in
    ``unit``: 0 for deg; for rad, -2 where the update is linear in the return (visual reward
    only: on the visual-haptic one rad also moves the haptic weight), 0 for the scale-free
    step (it ignores the unit), None where no step is (the literal rule)."""
    if unit == "deg" or learner == "nac_scale_free":
        return 0.0
    if learner in LINEAR_IN_RETURN and condition == "visual":
        return -2.0
    return None


REFERENCES = ("initial", "optimum")
"""Readings of the haptic reference pK' in ``R_H = -||pK - pK'||``: the initial grasp's (the
pipeline's), or pK at the task optimum (the desired haptic feature, as V_r' is the desired
rotation)."""

ROUNDS = ("curves", "tuned", "haptic_tune", "haptic")
"""The rounds, in the order they run (see the module docstring)."""


def alpha_factor(step: float) -> float:
    """``alpha / table alpha`` of a step: ``(180/pi)^(step/2)``."""
    return UNIT_RATIO ** (step / 2.0)


@dataclass(frozen=True)
class Job:
    """One learner at one setting on ``n_seeds`` seeds: what one job of a round trains."""

    round: str
    """which round (:data:`ROUNDS`) planned it"""
    learner: str
    """a key of :data:`LEARNERS`"""
    step: float
    """alpha = table alpha x (180/pi)^(step/2)"""
    seeds: str
    """'tuning' (from the settings' tuning_seed) or 'evaluation' (from the config's seed)"""
    conditions: tuple[str, ...]
    """reward conditions trained (both, or visual_haptic alone in the haptic rounds)"""
    haptic_weight: float | None = None
    """w = k_H / k_V with r_stepV in deg; None: the reward config's k"""
    haptic_reference: str = "initial"
    """pK' of R_H: 'initial' (the initial grasp) or 'optimum' (pK at the task optimum)"""

    def __post_init__(self) -> None:
        if self.round not in ROUNDS:
            raise ConfigError(f"round={self.round!r}: use one of {', '.join(ROUNDS)}")
        if self.learner not in LEARNERS:
            raise ConfigError(f"learner={self.learner!r}: use one of {', '.join(LEARNERS)}")
        if self.seeds not in ("tuning", "evaluation"):
            raise ConfigError(f"seeds={self.seeds!r}: use 'tuning' or 'evaluation'")
        if not self.conditions or set(self.conditions) - set(CONDITIONS):
            raise ConfigError(f"conditions={list(self.conditions)}: use some of {CONDITIONS}")
        if self.haptic_reference not in REFERENCES:
            raise ConfigError(
                f"haptic_reference={self.haptic_reference!r}: use one of {', '.join(REFERENCES)}"
            )
        if self.haptic_weight is not None and tuple(self.conditions) != ("visual_haptic",):
            raise ConfigError("a haptic weight applies to the visual_haptic condition alone")

    def as_dict(self) -> dict:
        """The job as plain values (a plan file's entry; :meth:`from_dict` inverts it)."""
        return {**asdict(self), "conditions": list(self.conditions)}

    @classmethod
    def from_dict(cls, values: dict) -> Job:
        """The job of a plan file's entry; a ConfigError names a missing or unknown key."""
        values = dict(values)
        names = {f for f in cls.__dataclass_fields__}
        unknown, missing = set(values) - names, {"round", "learner", "step", "seeds"} - set(values)
        if unknown or missing:
            raise ConfigError(f"a job has unknown keys {sorted(unknown)} / lacks {sorted(missing)}")
        values["conditions"] = tuple(values.get("conditions", CONDITIONS))
        return cls(**values)


@dataclass
class Settings:
    """What the sweeps span (``conf/sensitivity.yaml``'s ``settings``)."""

    learners: list[str] = field(default_factory=lambda: list(LEARNERS))
    """the learners of the step-size sweep (keys of LEARNERS)"""
    steps: list[float] = field(default_factory=lambda: [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0])
    """the step-size grid: alpha = table alpha x (180/pi)^(step/2)"""
    visual_unit: str = "deg"
    """unit of r_stepV in every job's return (the other unit is steps -2 away)"""
    tuning_seed: int = 1000
    """first tuning seed: seeds tuning_seed .. tuning_seed + n_seeds - 1, apart from evaluation's"""
    haptic_learners: list[str] = field(default_factory=lambda: ["reinforce", "nac_standard"])
    """the learners of the haptic-weight sweep"""
    haptic_weight_steps: list[float] = field(default_factory=lambda: [0.0, 1.0, 2.0, 3.0])
    """weights w = slides' k_H x (180/pi)^(s/2): the slides' 1/100 in deg at 0, in rad at 2"""
    haptic_zero: bool = True
    """also run w = 0 (the visual return, trained as the visual-haptic condition)"""
    haptic_references: list[str] = field(default_factory=lambda: list(REFERENCES))
    """readings of pK' (REFERENCES)"""
    retune_offsets: list[float] = field(default_factory=lambda: [-1.0, 0.0, 1.0])
    """steps tried per haptic weight, around the visual condition's tuned step"""

    def check(self) -> None:
        """A ConfigError naming the first bad setting."""
        for name in (*self.learners, *self.haptic_learners):
            if name not in LEARNERS:
                raise ConfigError(f"learner {name!r}: use some of {', '.join(LEARNERS)}")
        if set(self.haptic_learners) - set(self.learners):
            raise ConfigError("haptic_learners must be among learners (they are re-tuned there)")
        if set(self.haptic_references) - set(REFERENCES) or not self.haptic_references:
            raise ConfigError(f"haptic_references: use some of {', '.join(REFERENCES)}")
        if self.visual_unit not in ("deg", "rad"):
            raise ConfigError(f"visual_unit={self.visual_unit!r}: use 'deg' or 'rad'")
        if not self.steps or not self.retune_offsets or not self.haptic_learners:
            raise ConfigError("steps, retune_offsets and haptic_learners need at least one value")
        if not self.haptic_weight_steps and not self.haptic_zero:
            raise ConfigError("no haptic weight: give haptic_weight_steps or haptic_zero=true")

    def haptic_weights(self, slides_k_haptic: float) -> list[float]:
        """The weights of the haptic sweep, ascending (0 first when ``haptic_zero``)."""
        weights = [slides_k_haptic * alpha_factor(s) for s in sorted(self.haptic_weight_steps)]
        return [0.0, *weights] if self.haptic_zero else weights


def curves_round(settings: Settings) -> list[Job]:
    """Every learner at every step, tuning seeds, both conditions."""
    return [
        Job("curves", learner, float(step), "tuning", tuple(CONDITIONS))
        for learner in settings.learners
        for step in settings.steps
    ]


def tuned_round(best: dict[tuple[str, str], float]) -> list[Job]:
    """Each learner at its best step per condition (``(learner, condition) -> step``) on the
    evaluation seeds: one job per learner when both conditions share the step."""
    jobs = []
    for learner in dict.fromkeys(lr for lr, _ in best):
        steps = {c: best[(learner, c)] for c in CONDITIONS if (learner, c) in best}
        if len(set(steps.values())) == 1:
            jobs.append(
                Job("tuned", learner, next(iter(steps.values())), "evaluation", tuple(steps))
            )
        else:
            jobs += [Job("tuned", learner, s, "evaluation", (c,)) for c, s in steps.items()]
    return jobs


def haptic_settings(settings: Settings, slides_k_haptic: float) -> list[tuple[float, str]]:
    """``(w, reference)`` pairs of the haptic sweep: every weight x reference (w = 0 once:
    without a haptic term the reference does not enter)."""
    pairs = []
    for weight in settings.haptic_weights(slides_k_haptic):
        references = (
            [settings.haptic_references[0]] if weight == 0.0 else settings.haptic_references
        )
        pairs += [(weight, reference) for reference in references]
    return pairs


def haptic_tune_round(
    settings: Settings, best_visual: dict[str, float], slides_k_haptic: float
) -> list[Job]:
    """Each haptic learner at each (w, reference) and each step around its tuned visual
    step (``learner -> step``), tuning seeds, the visual-haptic condition alone."""
    return [
        Job(
            "haptic_tune",
            learner,
            best_visual[learner] + offset,
            "tuning",
            ("visual_haptic",),
            weight,
            reference,
        )
        for learner in settings.haptic_learners
        for weight, reference in haptic_settings(settings, slides_k_haptic)
        for offset in settings.retune_offsets
    ]


def haptic_round(best: dict[tuple[str, float, str], float]) -> list[Job]:
    """Each ``(learner, w, reference) -> best step`` on the evaluation seeds."""
    return [
        Job("haptic", learner, step, "evaluation", ("visual_haptic",), weight, reference)
        for (learner, weight, reference), step in best.items()
    ]


@cache
def _table_alpha(learner: str) -> float:
    """The learner's learning rate in its table (``conf/agent``)."""
    from ..config import load_config

    return load_config(list(LEARNERS[learner])).agent.learning_rate


def job_overrides(job: Job, settings: Settings) -> list[str]:
    """The pushpath overrides of a job (after the user's): learner, alpha, unit, seeds,
    the haptic weight. ``alpha`` is the learner's table value times :func:`alpha_factor`;
    ``k_H = w`` in the unit's scale (``w (pi/180)`` for returns in rad: ``k_H / k_V`` is w
    with r_stepV in deg either way)."""
    from ..tasks.returns import VISUAL_UNITS

    learner = list(LEARNERS[job.learner])
    table_alpha = _table_alpha(job.learner)
    overrides = [
        *learner,
        f"agent.learning_rate={table_alpha * alpha_factor(job.step)!r}",
        f"reward.visual_unit={settings.visual_unit}",
    ]
    if job.seeds == "tuning":
        overrides.append(f"seed={settings.tuning_seed}")
    if tuple(job.conditions) == ("visual_haptic",):
        overrides.append("reward=visual_haptic")
    if job.haptic_weight is not None:
        k_haptic = job.haptic_weight * VISUAL_UNITS[settings.visual_unit]
        overrides.append(f"reward.k=[1.0,{k_haptic!r}]")
    return overrides


def distinct(jobs: Sequence[Job]) -> list[Job]:
    """The jobs without repeats, in order."""
    return list(dict.fromkeys(jobs))
