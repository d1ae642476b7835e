"""The comparison's metrics: the offline optimum, 'episodes before learned', the statistics.

- :mod:`.optimum`: open-loop CEM over the H-step direction sequence (R_opt);
- :mod:`.learned`: the normalised return, the learned criterion, censoring;
- :mod:`.stats`: medians, bootstrap CIs, Mann-Whitney U, log-rank, verdicts.
"""

from .learned import (
    KEYS,
    RESULT_COLUMNS,
    episodes_before_learned,
    first_learned,
    normalised_curves,
    normalised_returns,
    optimum_return,
    optimum_table,
    reference_returns,
    trailing_mean,
    visual_outcome_summary,
)
from .optimum import (
    Optimum,
    cem_optimum,
    noisy_sequence_return,
    open_loop_rollout,
    sequence_returns,
    straight_push_returns,
)
from .stats import (
    CLAIMS,
    Claim,
    Verdict,
    censor_at,
    claim_rows,
    claim_verdicts,
    compare,
    comparison_table,
    log_rank,
    mann_whitney,
    median_ci,
    median_difference_ci,
    verdict,
)

__all__ = [
    "CLAIMS",
    "KEYS",
    "RESULT_COLUMNS",
    "Claim",
    "Optimum",
    "cem_optimum",
    "censor_at",
    "claim_rows",
    "claim_verdicts",
    "compare",
    "comparison_table",
    "episodes_before_learned",
    "first_learned",
    "normalised_curves",
    "log_rank",
    "mann_whitney",
    "median_ci",
    "median_difference_ci",
    "noisy_sequence_return",
    "normalised_returns",
    "open_loop_rollout",
    "optimum_return",
    "optimum_table",
    "reference_returns",
    "sequence_returns",
    "straight_push_returns",
    "trailing_mean",
    "Verdict",
    "verdict",
    "visual_outcome_summary",
]
