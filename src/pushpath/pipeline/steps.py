"""The pipeline: numbered notebooks, what config each reads and which steps it needs."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Step:
    """One notebook of the pipeline."""

    number: str
    """Two-digit prefix, e.g. '00'."""
    notebook: str
    """File name under notebooks/."""
    config_sections: tuple[str, ...]
    """Config keys whose values the notebook reads (a change reruns it): sections
    (``agent``), scalars (``n_seeds``) or single fields of a section (``agent.gamma``)."""
    needs: tuple[str, ...] = ()
    """Numbers of the steps whose outputs this one reads."""
    after: tuple[str, ...] = ()
    """Numbers of steps this one starts after when they are in the plan, though it reads
    none of their outputs: it loads the work they keep (:mod:`pushpath.agents.kept`).
    ``--only`` does not add them, and their outputs are not its inputs."""
    agent: str | None = None
    """The agent the notebook trains (``reinforce``/``nac``): it composes
    ``variant_overrides(overrides, {"agent": agent})`` and so does the fingerprint."""
    sources: tuple[str, ...] | None = None
    """Modules and subpackages of ``pushpath`` the notebook runs (with their dependencies);
    a change to them reruns the step. None: the whole package. SHARED_SOURCES always count."""
    module: str | None = None
    """The step module under ``pushpath.steps`` (``run`` and ``figures``); None for steps
    outside the package (tests)."""
    config_files: tuple[str, ...] = ()
    """Files and folders under ``conf/`` of the variants the step composes itself (other
    support models, objects, arms, simulators): a change to them reruns the step, though
    the user's composed config does not hold them."""
    record_inputs: tuple[str, ...] = ()
    """Folders of the committed record that another command writes and the notebook shows
    (``sensitivity/tables``, under ``results/``): a change to their CSV or PNG files reruns
    the step."""

    @property
    def name(self) -> str:
        return self.notebook.removesuffix(".ipynb")


SHARED_SOURCES = (
    *("__init__.py", "numerics.py", "config", "files.py", "results.py", "plotting.py", "study.py"),
    "locks.py",
    "vocabulary.py",
    "progress.py",
)
"""Parts of ``pushpath`` every step depends on."""


def _learning_step(number: str, agent: str) -> Step:
    """Steps 04 and 05: one agent trained on the RBFN simulator (``steps/learning.py``)."""
    return Step(
        number,
        f"{number}_{agent}.ipynb",
        config_sections=(
            "agent",
            "report",
            "reward",
            "task",
            "rbfn",
            "surrogate",
            "profile",
            "seed",
            "n_seeds",
        ),
        needs=("02", "03"),
        agent=agent,
        sources=(
            "steps/__init__.py",
            "steps/learning.py",
            "jobs.py",
            "cache.py",
            "agents",
            "surrogate",
            "density",
            "tasks",
            "metrics",
        ),
        module="learning",
    )


STEPS: tuple[Step, ...] = (
    Step(
        "00",
        "00_parameters.ipynb",
        config_sections=("agent", "reward", "grid", "profile"),
        sources=("steps/__init__.py", "steps/parameters.py"),
        module="parameters",
    ),
    Step(
        "01",
        "01_model_evolution.ipynb",
        config_sections=("scene", "sensors", "evolution"),
        sources=("steps/__init__.py", "steps/evolution", "jobs.py", "scene"),
        module="evolution",
        config_files=("scene",),
    ),
    Step(
        "02",
        "02_density_push.ipynb",
        config_sections=("scene", "sensors", "grid"),
        sources=("steps/__init__.py", "steps/density.py", "scene", "density"),
        module="density",
    ),
    Step(
        "03",
        "03_rbfn_regression.ipynb",
        # of the agent, only the return's discount and horizon (an agent's step size or
        # exploration does not refit the simulator)
        config_sections=(
            "rbfn",
            "reward",
            "agent.gamma",
            "agent.horizon",
            "grid",
            "metrics",
            "seed",
        ),
        needs=("02",),
        sources=(
            "steps/__init__.py",
            "steps/rbfn.py",
            "cache.py",
            "density",
            "surrogate",
            "tasks",
            "metrics",
            "agents",
        ),
        module="rbfn",
        config_files=("surrogate/gp.yaml",),  # the GP baseline's settings
    ),
    *(_learning_step(number, agent) for number, agent in (("04", "reinforce"), ("05", "nac"))),
    Step(
        "06",
        "06_comparison.ipynb",
        config_sections=(
            "scene",
            "sensors",
            "rbfn",
            "surrogate",
            "reward",
            "agent",
            "metrics",
            "ppo",
            "blackbox",
            "animation",
            "profile",
            "seed",
            "n_seeds",
        ),
        needs=("02", "03"),
        after=("04", "05"),  # their learners are its REINFORCE and eNAC cells: loaded
        sources=(
            "steps/__init__.py",
            "steps/comparison",
            "jobs.py",
            "cache.py",
            "agents",
            "metrics",
            "transfer",
            "baselines",
            "readings",
            "surrogate",
            "tasks",
            "scene",
            "density",
        ),
        module="comparison",
        record_inputs=("sensitivity/tables", "sensitivity/figures"),
    ),
    Step(
        "07",
        "07_robustness.ipynb",
        config_sections=(
            "scene",
            "sensors",
            "grid",
            "rbfn",
            "surrogate",
            "reward",
            "agent",
            "metrics",
            "robustness",
            "profile",
            "seed",
        ),
        needs=("02", "03"),
        sources=(
            "steps/__init__.py",
            "steps/robustness",
            "robustness",
            "jobs.py",
            "cache.py",
            "readings",
            "agents",
            "metrics",
            "transfer",
            "surrogate",
            "tasks",
            "scene",
            "density",
        ),
        module="robustness",
        config_files=("scene", "arm", "surrogate"),
    ),
    Step(
        "08",
        "08_paths_in_physics.ipynb",
        config_sections=("scene",),
        needs=("01",),
        sources=(
            *("steps/__init__.py", "steps/paths.py", "pathstudy", "app_settings.py"),
            *("scene", "surrogate", "tasks"),  # imported by pathstudy; step 08 is cheap
        ),
        module="paths",
        record_inputs=("paths/tables", "paths/data"),
    ),
    Step(
        "09",
        "09_refinement.ipynb",
        config_sections=("profile",),  # the notebook prints the profile it ran under
        sources=(
            *("steps/__init__.py", "steps/refinement.py", "refinement", "pathstudy"),
            *("app_settings.py", "density", "scene", "surrogate", "tasks"),  # imported; cheap
        ),
        module="refinement",
        record_inputs=("refinement/tables", "refinement/data"),
    ),
)


def step_by_number(number: str, steps: tuple[Step, ...] = STEPS) -> Step:
    """The step with this two-digit number; a clear error lists the known ones."""
    for step in steps:
        if step.number == number.zfill(2):
            return step
    known = ", ".join(f"{s.number} ({s.name})" for s in steps)
    raise KeyError(f"no pipeline step {number!r}; known steps: {known}")


def with_needs(number: str, steps: tuple[Step, ...] = STEPS) -> list[Step]:
    """The step and, first, every step it needs (transitively), in pipeline order."""
    wanted: set[str] = set()

    def visit(n: str) -> None:
        step = step_by_number(n, steps)
        if step.number not in wanted:
            wanted.add(step.number)
            for need in step.needs:
                visit(need)

    visit(number)
    return [s for s in steps if s.number in wanted]
