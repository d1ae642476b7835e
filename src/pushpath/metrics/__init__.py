"""The comparison's metrics: the offline optimum, 'episodes before learned', the statistics.

- :mod:`.optimum`: open-loop CEM over the H-step direction sequence (R_opt);
- :mod:`.learned`: the two criteria (the task outcome, primary; the normalised return),
  censoring;
- :mod:`.bootstrap`: the seeded percentile-bootstrap CI every statistic uses;
- :mod:`.survival`: censoring, Kaplan-Meier curves of "not yet learned", the log-rank test;
- :mod:`.paired`: the paired (same seeds) sign test and median difference;
- :mod:`.stats`: the claims, their family of tests with Holm's correction, verdicts;
- :mod:`.aggregate`: interquartile mean and probability of improvement (Agarwal et al. 2021).
"""

from .aggregate import (
    aggregate_table,
    improvement_table,
    iqm,
    iqm_ci,
    iqm_table,
    probability_of_improvement,
    probability_of_improvement_ci,
)
from .bootstrap import percentile_ci
from .learned import (
    KEYS,
    RESULT_COLUMNS,
    TASK_OUTCOME_COLUMNS,
    episodes_before_learned,
    first_kept,
    first_learned,
    normalised_curves,
    normalised_outcomes,
    normalised_returns,
    optimum_return,
    optimum_table,
    outcome_curves,
    reference_returns,
    task_outcome_learned,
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
    study_returns,
    visual_outcome_optimum,
)
from .paired import pair_by_seed, pair_order, paired_median_difference_ci, sign_test
from .stats import (
    ALL_CLAIMS,
    BASELINE_CLAIMS,
    CLAIMS,
    Claim,
    Verdict,
    claim_family,
    claim_groups,
    claim_rows,
    compare,
    comparison_table,
    holm,
    mann_whitney,
    median_ci,
    median_difference_ci,
    verdict,
)
from .survival import censor_at, censored_data, kaplan_meier, log_rank, not_yet_learned_curves

__all__ = [
    "aggregate_table",
    "ALL_CLAIMS",
    "BASELINE_CLAIMS",
    "cem_optimum",
    "censor_at",
    "censored_data",
    "Claim",
    "claim_family",
    "claim_groups",
    "claim_rows",
    "CLAIMS",
    "compare",
    "comparison_table",
    "episodes_before_learned",
    "first_kept",
    "first_learned",
    "normalised_outcomes",
    "outcome_curves",
    "task_outcome_learned",
    "TASK_OUTCOME_COLUMNS",
    "normalised_curves",
    "holm",
    "improvement_table",
    "iqm",
    "iqm_ci",
    "iqm_table",
    "kaplan_meier",
    "KEYS",
    "log_rank",
    "mann_whitney",
    "median_ci",
    "median_difference_ci",
    "noisy_sequence_return",
    "normalised_curves",
    "normalised_returns",
    "not_yet_learned_curves",
    "Optimum",
    "open_loop_rollout",
    "optimum_return",
    "optimum_table",
    "pair_by_seed",
    "percentile_ci",
    "pair_order",
    "paired_median_difference_ci",
    "probability_of_improvement",
    "probability_of_improvement_ci",
    "reference_returns",
    "RESULT_COLUMNS",
    "sequence_returns",
    "sign_test",
    "straight_push_returns",
    "study_returns",
    "visual_outcome_optimum",
    "trailing_mean",
    "Verdict",
    "verdict",
    "visual_outcome_summary",
]
