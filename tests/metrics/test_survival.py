"""Kaplan-Meier curves of 'not yet learned' against the product-limit values by hand; the
log-rank test; censoring at a common horizon; the figure draws the frame."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pushpath.metrics import censor_at, kaplan_meier, log_rank, not_yet_learned_curves
from pushpath.metrics.survival import censored_data
from pushpath.plotting import plot_not_yet_learned

# learned at 2, 3, 3, 5; censored at 4 and 6
EPISODES = np.array([2.0, 3, 3, 5, 4, 6])
LEARNED = np.array([True, True, True, True, False, False])


def test_kaplan_meier_is_the_product_limit_by_hand():
    curve = kaplan_meier(EPISODES, LEARNED)
    # at 2: 1 of 6 at risk learn -> 5/6; at 3: 2 of 5 -> 5/6 * 3/5 = 1/2; 4: a censoring;
    # at 5: 1 of 2 -> 1/4; 6: a censoring (the horizon)
    assert list(curve.episode) == [0, 2, 3, 4, 5, 6]
    assert list(curve.not_yet_learned) == pytest.approx([1, 5 / 6, 1 / 2, 1 / 2, 1 / 4, 1 / 4])
    assert (curve.low <= curve.not_yet_learned).all() and (
        curve.not_yet_learned <= curve.high
    ).all()
    assert (curve.low.iloc[0], curve.high.iloc[0]) == (1.0, 1.0)
    # Greenwood at 2: var = S^2 d / (n (n - d)) = (5/6)^2 / 30; the linear band, capped at 1
    linear = kaplan_meier(EPISODES, LEARNED, method="linear")
    half_width = stats.norm.ppf(0.975) * (5 / 6) / np.sqrt(30)
    assert linear.low.iloc[1] == pytest.approx(5 / 6 - half_width)
    assert linear.high.iloc[1] == 1.0


def test_kaplan_meier_edge_cases():
    never = kaplan_meier([10.0, 10.0], [False, False])
    assert (
        list(never.episode) == [0, 10]
        and (never[["not_yet_learned", "low", "high"]] == 1).all().all()
    )
    everyone = kaplan_meier([1.0, 2.0, 3.0], [True, True, True])
    assert list(everyone.not_yet_learned) == pytest.approx([1, 2 / 3, 1 / 3, 0])
    # S = 0 after the last learner: the undefined band is the estimate itself
    assert (everyone.low.iloc[-1], everyone.high.iloc[-1]) == (0.0, 0.0)
    assert not everyone.isna().any().any()


def learned_table() -> pd.DataFrame:
    groups = {"reinforce": (2000, [300, 1500, 2000, 2000]), "nac": (1000, [200, 250, 1000, 400])}
    return pd.DataFrame(
        [
            dict(agent=agent, condition="visual", seed=seed, budget=budget)
            | dict(episodes_before_learned=e, learned=e < budget)
            for agent, (budget, episodes) in groups.items()
            for seed, e in enumerate(episodes)
        ]
    )


def test_curves_per_group_censored_at_a_common_horizon():
    table = learned_table()
    own = not_yet_learned_curves(table)
    assert list(own.columns) == ["agent", "condition", "episode", "not_yet_learned", "low", "high"]
    reinforce = own[own.agent == "reinforce"]
    assert list(reinforce.episode) == [0, 300, 1500, 2000]
    assert list(reinforce.not_yet_learned) == pytest.approx([1, 0.75, 0.5, 0.5])
    common = not_yet_learned_curves(table, horizon=1000)
    reinforce = common[common.agent == "reinforce"]
    assert list(reinforce.episode) == [0, 300, 1000]  # learned at 1500: censored at 1000
    assert list(reinforce.not_yet_learned) == pytest.approx([1, 0.75, 0.75])
    with_criterion = not_yet_learned_curves(table.assign(criterion="task_outcome"))
    assert list(with_criterion.columns)[0] == "criterion" and len(with_criterion) == len(own)


def test_censor_at_a_common_horizon():
    results = pd.DataFrame(
        dict(episodes_before_learned=[500, 1500, 2000], learned=[True, True, False], budget=2000)
    )
    out = censor_at(results, 1000)
    assert list(out["episodes_before_learned"]) == [500, 1000, 1000]
    assert list(out["learned"]) == [True, False, False]


def test_log_rank_matches_scipy_its_sign_and_no_events():
    a, la = np.array([10.0, 20, 30, 40]), np.array([True, True, True, False])
    b, lb = np.array([35.0, 40, 40, 40]), np.array([True, False, False, False])
    expected = stats.logrank(
        stats.CensoredData(uncensored=a[la], right=a[~la]),
        stats.CensoredData(uncensored=b[lb], right=b[~lb]),
    )
    z, p = log_rank(a, la, b, lb)
    assert (z, p) == pytest.approx((expected.statistic, expected.pvalue))
    assert z > 0  # a learns faster
    assert log_rank(b, lb, a, la) == pytest.approx((-z, p))
    assert np.isnan(log_rank(a, np.zeros(4, bool), b, np.zeros(4, bool))).all()
    # every learner of both groups at one episode (eNAC's 125 in all seeds): zero variance,
    # where scipy gives NaN; the groups cannot be told apart
    same, learned = np.full(30, 125.0), np.ones(30, bool)
    assert np.isnan(stats.logrank(*(censored_data(same, learned) for _ in "ab")).statistic)
    assert log_rank(same, learned, same, learned) == (0.0, 1.0)


def test_the_figure_draws_one_step_curve_per_label_in_order():
    curves = not_yet_learned_curves(learned_table(), horizon=1000)
    curves["label"] = curves.agent.map({"nac": "NAC visual", "reinforce": "REINFORCE visual"})
    order = ["REINFORCE visual", "NAC visual"]
    fig = plot_not_yet_learned(curves, order)
    ax = fig.axes[0]
    assert [line.get_label() for line in ax.get_lines()] == order
    nac = ax.get_lines()[1]
    assert list(nac.get_xdata()) == [0, 200, 250, 400, 1000]
    assert list(nac.get_ydata()) == pytest.approx([1, 0.75, 0.5, 0.25, 0.25])
    assert nac.get_drawstyle() == "steps-post"
    matplotlib.pyplot.close(fig)
