"""Schema of the learning notebooks' reports (04 REINFORCE, 05 NAC): group ``report``
(``conf/report/default.yaml``). What a report shows, not how an agent learns."""

from __future__ import annotations

from dataclasses import dataclass

from .fields import param


@dataclass
class ReportConfig:
    """How notebooks 04 and 05 smooth the learning curves and which extra runs they add."""

    curve_window: int = param(
        "moving-average window of the learning curves, episodes (at most a tenth of "
        "agent.max_episodes)",
        ge=1,
    )
    sensitivity_rate_factors: list[float] = param(
        "notebook 04's extra REINFORCE runs (not the study's setting): agent.learning_rate "
        "divided by each",
        gt=0.0,
    )
    sensitivity_batch_sizes: list[int] = param(
        "notebook 05's extra NAC runs: other batch sizes m (agent.batch_size itself joins them)",
        ge=1,
    )


GROUP_SCHEMAS = [("report", "schema", ReportConfig)]
