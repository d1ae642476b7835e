"""The structured-config schema of pushpath: one dataclass per config group.

The values live in ``conf/`` (YAML, one file per group option); these
dataclasses are the schema Hydra checks them against. Every field has a
one-line doc and an allowed range (see :mod:`pushpath.config.fields`).
Units are in the field names or docs: mm and deg at the config level.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING

from ..vocabulary import CONDITIONS
from .agent import AgentConfig
from .animation import GROUP_SCHEMAS as ANIMATION_SCHEMAS
from .animation import AnimationConfig
from .comparison import GROUP_SCHEMAS as COMPARISON_SCHEMAS
from .comparison import BlackboxConfig, PPOConfig
from .evolution import GROUP_SCHEMAS as EVOLUTION_SCHEMAS
from .evolution import EvolutionConfig
from .fields import ConfigError, param
from .learning import GROUP_SCHEMAS as LEARNING_SCHEMAS
from .learning import TrainConfig
from .report import GROUP_SCHEMAS as REPORT_SCHEMAS
from .report import ReportConfig
from .robustness import GROUP_SCHEMAS as ROBUSTNESS_SCHEMAS
from .robustness import RobustnessConfig
from .scene import GROUP_SCHEMAS as SCENE_SCHEMAS
from .scene import SceneConfig
from .sensors import GROUP_SCHEMAS as SENSOR_SCHEMAS
from .sensors import SensorsConfig
from .surrogate import SurrogateConfig

ANGLE_LIMIT_DEG = 90.0


@dataclass
class GridConfig:
    """The density push grid of pushes P = [theta, alpha, P_l]."""

    lengths_mm: list[float] = param("push lengths P_l, mm", gt=0.0, le=50.0, min_len=1)
    theta_min_deg: float = param(
        "first theta (sideways direction), deg", ge=-ANGLE_LIMIT_DEG, le=ANGLE_LIMIT_DEG
    )
    theta_max_deg: float = param("last theta, deg", ge=-ANGLE_LIMIT_DEG, le=ANGLE_LIMIT_DEG)
    theta_step_deg: float = param("theta spacing, deg", gt=0.0, le=180.0)
    alpha_min_deg: float = param(
        "first alpha (down/up tilt), deg", ge=-ANGLE_LIMIT_DEG, le=ANGLE_LIMIT_DEG
    )
    alpha_max_deg: float = param("last alpha, deg", ge=-ANGLE_LIMIT_DEG, le=ANGLE_LIMIT_DEG)
    alpha_step_deg: float = param("alpha spacing, deg", gt=0.0, le=180.0)
    repeats: int = param("times each push is repeated (same physics, new sensor noise)", ge=1)
    n_workers: int = param("worker processes for the grid; 0 = one per CPU core", ge=0)

    def check(self, prefix: str) -> None:
        for axis in ("theta", "alpha"):
            low, high = getattr(self, f"{axis}_min_deg"), getattr(self, f"{axis}_max_deg")
            if low > high:
                raise ConfigError(
                    f"{prefix}{axis}_min_deg={low} must not exceed {prefix}{axis}_max_deg={high}"
                )
        if sorted(self.lengths_mm) != list(self.lengths_mm) or len(set(self.lengths_mm)) != len(
            self.lengths_mm
        ):
            raise ConfigError(f"{prefix}lengths_mm={self.lengths_mm} must be strictly increasing")


@dataclass
class RBFNConfig:
    """Radial basis function network simulator, phi(x) = exp(-beta ||x - mu||^2)."""

    centre_counts: list[int] = param("candidate numbers of centres (k-means)", ge=1, min_len=1)
    betas: list[float] = param(
        "candidate widths beta, on inputs normalised to [-1, 1]", gt=0.0, min_len=1
    )
    ridges: list[float] = param("candidate ridge penalties on the weights", ge=0.0, min_len=1)
    folds: int = param("cross-validation folds, grouped by push", ge=2)
    fit_seed: int = param("seed of k-means and of the fold split", ge=0)
    finetune_epochs: int = param(
        "full-batch Adam epochs on all parameters after the closed form", ge=0
    )
    interpolator_smoothings: list[float] = param(
        "smoothing values tried for the scipy RBFInterpolator baseline", ge=0.0, min_len=1
    )
    initial_noise_deg: float = param("std of the initial state's theta and alpha, deg", ge=0.0)
    initial_noise_mm: float = param("std of the initial state's P_l (then |.|), mm", ge=0.0)
    surface_depths_mm: list[float] = param(
        "depths d of the visual regression figure, mm (past the grid: extrapolation)",
        ge=0.0,
        le=50.0,
        min_len=1,
    )
    surface_step_deg: float = param(
        "theta and alpha spacing of the regression surfaces and the reward landscape, deg",
        gt=0.0,
        le=60.0,
    )
    rmse_ratio_goal: float = param(
        "goal: RBFN held-out RMSE at most this times the best baseline's, per output", gt=0.0
    )
    term_episodes: int = param(
        "episodes of uniformly random pushes whose return terms are compared", ge=1
    )
    term_scale_range: list[float] = param(
        "[low, high]: mean |haptic term| / mean |visual terms| in it counts as one scale",
        gt=0.0,
        length=2,
    )

    def check(self, prefix: str) -> None:
        low, high = self.term_scale_range
        if not low < high:
            raise ConfigError(f"{prefix}term_scale_range={self.term_scale_range}: need low < high")


@dataclass
class RewardConfig:
    """Return r = sum_{k=1}^{H-1} gamma^(H-k) k^T r_step(x_k) + end_factor * r_stepV(x_H)."""

    name: str = param("reward condition", choices=CONDITIONS)
    k: list[float] = param("weights [visual, haptic] of the step rewards", ge=0.0, length=2)
    end_factor: float = param("r_end = end_factor * r_stepV(x_H)", ge=0.0)
    lobe: str = param(
        "which lobe desired_rotation names (set with it by the lobe group)",
        choices=("main", "minor"),
    )
    desired_rotation: list[float] = param(
        "desired rotation direction V_r' (roll, pitch, yaw), normalised to a unit vector",
        length=3,
    )
    visual_unit: str = param(
        "unit of r_stepV inside the return: 'deg' (the data's) or 'rad'; for the visual reward a "
        "step size in disguise (returns in rad train as deg with alpha / 57.3)",
        choices=("rad", "deg"),
    )

    def check(self, prefix: str) -> None:
        if math.hypot(*self.desired_rotation) == 0.0:
            raise ConfigError(f"{prefix}desired_rotation must be a non-zero vector")


@dataclass
class MetricsConfig:
    """'Episodes before learned': normalised return, moving average, threshold."""

    learned_threshold: float = param(
        "learned when the moving average of the normalised return reaches this", gt=0.0, le=1.0
    )
    window: int = param("moving-average window, episodes", ge=1)
    eval_episodes: int = param(
        "Monte Carlo episodes of an expected return (R_init; the optimum under start noise)", ge=1
    )
    eval_seed: int = param("seed of the Monte Carlo evaluation noise", ge=0)
    eval_every: int = param(
        "task-outcome criterion: the noise-free policy mean is evaluated after every this "
        "many training episodes (and at 0)",
        ge=1,
    )
    eval_keep: int = param(
        "task-outcome criterion: learned at the first evaluation at the threshold that the "
        "next eval_keep evaluations keep",
        ge=0,
    )
    outcome_horizon: int = param(
        "episodes at which the final and area-under-curve task outcomes are read (the "
        "compared agents' common budget)",
        ge=1,
    )
    cem_population: int = param("CEM: sequences sampled per iteration", ge=2)
    cem_elite_fraction: float = param("CEM: fraction of the population refitted to", gt=0.0, le=1.0)
    cem_iterations: int = param("CEM: iterations", ge=1)
    cem_init_std: float = param(
        "CEM: initial std of every angle, as a fraction of the half-width of the action box",
        gt=0.0,
    )
    cem_smoothing: float = param(
        "CEM: step of the mean and std towards the elites' (1 = plain CEM)", gt=0.0, le=1.0
    )
    cem_seed: int = param("CEM: seed of its sampling generator", ge=0)
    sensitivity_thresholds: list[float] = param(
        "the comparison's sensitivity grid: learned thresholds", gt=0.0, le=1.0, min_len=1
    )
    sensitivity_windows: list[int] = param(
        "the comparison's sensitivity grid: moving-average windows, episodes", ge=1, min_len=1
    )
    n_transfer: int = param(
        "seeds per agent and condition (the first ones) whose learned paths run in pybullet "
        "(at most n_seeds)",
        ge=0,
    )
    straight_sweep_step_deg: float = param(
        "best continuous straight push: spacing of the physics sweep over the grid's "
        "(theta, alpha) bounds at P_max, deg",
        gt=0.0,
    )
    straight_initial_step_deg: float = param(
        "best continuous straight push: edge of Nelder-Mead's initial simplex, deg", gt=0.0
    )
    straight_max_pushes: int = param(
        "best continuous straight push: cap on Nelder-Mead's physics pushes per start", ge=1
    )
    straight_xatol_deg: float = param(
        "best continuous straight push: Nelder-Mead's tolerance in theta and alpha, deg "
        "(it stops when this and straight_fatol_deg both hold)",
        gt=0.0,
    )
    straight_fatol_deg: float = param(
        "best continuous straight push: Nelder-Mead's tolerance in r_stepV, deg", gt=0.0
    )
    test_alpha: float = param(
        "claims: significance level of the Holm-adjusted p of each claim test", gt=0.0, lt=1.0
    )
    confidence: float = param(
        "claims and aggregates: level of the bootstrap CIs and Kaplan-Meier bands", gt=0.0, lt=1.0
    )
    bootstrap_resamples: int = param(
        "claims and aggregates: bootstrap resamples per CI (seeded by the run's seed)", ge=100
    )


@dataclass
class ProfileConfig:
    """Run size: 'full' is the study's sizes, 'smoke' is tiny, for tests."""

    name: str = param("profile", choices=("full", "smoke"))


@dataclass
class PushPathConfig:
    """The whole composed config (conf/config.yaml)."""

    seed: int = param("base random seed; learner i uses seed + i", ge=0)
    n_seeds: int = param("independent learners per condition", ge=1)
    scene: SceneConfig = field(default_factory=SceneConfig)
    sensors: SensorsConfig = MISSING
    grid: GridConfig = MISSING
    rbfn: RBFNConfig = MISSING
    surrogate: SurrogateConfig = MISSING  # a SurrogateConfig subclass, chosen by the group
    reward: RewardConfig = MISSING
    agent: AgentConfig = MISSING  # an AgentConfig subclass, chosen by the agent group
    metrics: MetricsConfig = MISSING
    evolution: EvolutionConfig = MISSING
    task: Any = MISSING  # RBFNTaskConfig | LQRTaskConfig, chosen by the task group
    train: TrainConfig = MISSING
    ppo: PPOConfig = MISSING
    blackbox: BlackboxConfig = MISSING
    profile: ProfileConfig = MISSING
    animation: AnimationConfig = MISSING
    robustness: RobustnessConfig = MISSING
    report: ReportConfig = MISSING

    def check(self, prefix: str) -> None:
        # the agent's state and action sizes are the task's, not settings (study.py keeps
        # them as table rows): a mismatch is a config error here, not a run-time error
        for key in ("state_dim", "action_dim"):
            given, task_value = getattr(self.agent, key), getattr(self.task, key.upper())
            if given != task_value:
                raise ConfigError(
                    f"{prefix}agent.{key}={given}, but the {self.task.name!r} task has "
                    f"{key}={task_value}: it is the task's size, not a setting (drop the override)"
                )


# (group, schema name, dataclass): registered in Hydra's ConfigStore by store.register().
GROUP_SCHEMAS: list[tuple[str, str, type]] = [
    *SCENE_SCHEMAS,
    *SENSOR_SCHEMAS,
    *EVOLUTION_SCHEMAS,
    *LEARNING_SCHEMAS,
    *COMPARISON_SCHEMAS,
    *ROBUSTNESS_SCHEMAS,
    *REPORT_SCHEMAS,
    *ANIMATION_SCHEMAS,
    ("grid", "schema", GridConfig),
    ("rbfn", "schema", RBFNConfig),
    ("reward", "schema", RewardConfig),
    ("metrics", "schema", MetricsConfig),
    ("profile", "schema", ProfileConfig),
]
