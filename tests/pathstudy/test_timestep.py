"""Time-step convergence: refused time steps, the convergence arithmetic on synthetic tables
with a known order, the chosen time step, and a small real run at 2 and 1 ms."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from pushpath.config import load_config
from pushpath.density.grid import grid_pushes
from pushpath.pathstudy.timestep import (
    QUANTITIES,
    TABLE_COLUMNS,
    TimestepPush,
    chosen_timestep,
    convergence,
    mount_omega_dt,
    observed_order,
    scaled_iterations,
    solver_check,
    timestep_pushes,
    timestep_table,
)

SMOKE = ["profile=smoke"]
STEPS_S = [0.004, 0.002, 0.001, 0.0005]


@pytest.fixture(scope="module")
def smoke_cfg():
    return load_config(SMOKE)


def synthetic_table(slopes: dict[int, float], order: float, refused: float | None = None):
    """A timestep_table-like frame where every quantity of push ``i`` is
    ``x(h) = 1 + slopes[i] * (h / 1 ms) ** order`` (pk offset by 2000 counts)."""
    rows = []
    for dt in STEPS_S:
        head = {"timestep_s": dt, "solver_iterations": 50, "mount_omega_dt": dt * 100.0}
        if dt == refused:
            rows.append(head | {"ran": False, "not_run_reason": "refused"})
            continue
        for push, slope in slopes.items():
            value = 1.0 + slope * (dt / 1e-3) ** order
            rows.append(
                head
                | {"ran": True, "not_run_reason": "", "build_cpu_s": 0.1, "push": push}
                | {"label": "optimum" if push == max(slopes) else "grid", "r_stepV": value}
                | {name: 2000.0 + value for name in QUANTITIES[1:]}
                | {"valid": True, "reason": "", "cpu_s": 0.01}
            )
    return pd.DataFrame(rows)


def test_a_refused_time_step_is_a_row_with_its_reason(smoke_cfg):
    pushes = [TimestepPush("grid", 0.0, 0.0, 4.0)]
    table = timestep_table(SMOKE, [0.004], pushes)
    assert len(table) == 1 and list(table.columns) == list(TABLE_COLUMNS)
    row = table.iloc[0]
    assert not row["ran"]
    assert "dt*sqrt(k/m) <= 1" in row["not_run_reason"]
    assert row["mount_omega_dt"] == pytest.approx(mount_omega_dt(smoke_cfg, 0.004))
    assert row["mount_omega_dt"] > 1.0 > mount_omega_dt(smoke_cfg, 0.002)
    assert f"{row['mount_omega_dt']:.2f}" in row["not_run_reason"]


@pytest.mark.parametrize("order", [1.0, 2.0])
def test_errors_against_the_finest_and_the_observed_order(order):
    slopes = {0: 0.3, 1: -0.1}
    result = convergence(synthetic_table(slopes, order))
    finest = STEPS_S[-1]
    for push, slope in slopes.items():
        for quantity in QUANTITIES:
            mine = result.errors[
                (result.errors["push"] == push) & (result.errors["quantity"] == quantity)
            ].set_index("timestep_s")
            expected = [slope * ((h / 1e-3) ** order - (finest / 1e-3) ** order) for h in STEPS_S]
            np.testing.assert_allclose(mine.loc[STEPS_S, "error"], expected, atol=1e-12)
            # three dt in ratio 2 below 4 ms and 2 ms; none below the two finest
            np.testing.assert_allclose(mine.loc[STEPS_S[:2], "order"], order, rtol=1e-9)
            assert mine.loc[STEPS_S[2:], "order"].isna().all()
    summary = result.summary.set_index("timestep_s")
    errors_2ms = [slope * (2.0**order - 0.5**order) for slope in slopes.values()]
    assert summary.at[0.002, "r_stepV_max_abs_deg"] == pytest.approx(max(map(abs, errors_2ms)))
    assert summary.at[0.002, "r_stepV_rmse_deg"] == pytest.approx(
        math.sqrt(np.mean(np.square(errors_2ms)))
    )
    assert summary.at[0.002, "pk_max_abs_counts"] == pytest.approx(max(map(abs, errors_2ms)))
    assert summary.at[0.004, "r_stepV_order"] == pytest.approx(order)
    assert summary.at[finest, "r_stepV_max_abs_deg"] == 0.0
    assert summary.at[0.002, "optimum_error_deg"] == pytest.approx(errors_2ms[-1])


def test_a_refused_time_step_stays_in_the_summary_and_out_of_the_errors():
    result = convergence(synthetic_table({0: 0.3}, 1.0, refused=0.004))
    summary = result.summary.set_index("timestep_s")
    assert not summary.at[0.004, "ran"]
    assert math.isnan(summary.at[0.004, "r_stepV_max_abs_deg"])
    assert 0.004 not in set(result.errors["timestep_s"])
    # without the 4 ms values only 2 ms has two finer steps for an order
    np.testing.assert_allclose(summary.at[0.002, "r_stepV_order"], 1.0)
    assert summary.at[0.002, "r_stepV_max_abs_deg"] == pytest.approx(0.3 * 1.5)


def test_a_validity_change_counts_and_leaves_the_errors():
    table = synthetic_table({0: 0.3, 1: 5.0}, 1.0)
    table.loc[(table["timestep_s"] == 0.002) & (table["push"] == 1), "valid"] = False
    summary = convergence(table).summary.set_index("timestep_s")
    assert summary.at[0.002, "validity_changes"] == 1
    assert summary.at[0.002, "r_stepV_max_abs_deg"] == pytest.approx(0.3 * 1.5)
    assert summary.at[0.004, "r_stepV_max_abs_deg"] == pytest.approx(5.0 * 3.5)


def test_observed_order_of_equal_values_is_undefined():
    assert math.isnan(observed_order(1.0, 1.0, 1.0, 2.0))
    assert observed_order(4.0, 2.0, 1.0, 2.0) == pytest.approx(1.0)


def test_the_chosen_time_step():
    summary = pd.DataFrame(
        {
            "timestep_s": [0.004, 0.002, 0.001, 0.0005],
            "ran": [False, True, True, True],
            "r_stepV_max_abs_deg": [math.nan, 0.3, 0.05, 0.0],
            "r_stepV_rmse_deg": [math.nan, 0.1, 0.02, 0.0],
            "validity_changes": [math.nan, 0, 0, 0],
        }
    )
    assert chosen_timestep(summary, 0.2) == 0.001
    assert chosen_timestep(summary, 0.2, statistic="rmse") == 0.002
    assert chosen_timestep(summary, 0.5) == 0.002  # never the refused 4 ms
    assert chosen_timestep(summary, 0.01) is None  # the finest does not choose itself
    summary.loc[2, "validity_changes"] = 1
    assert chosen_timestep(summary, 0.2) is None


def test_the_pushes_are_a_seeded_subset_of_the_grid_then_the_optimum(smoke_cfg):
    optimum = TimestepPush("optimum", 42.0, -5.0, 8.0)
    pushes = timestep_pushes(smoke_cfg.grid, 5, seed=3, optimum=optimum)
    assert pushes == timestep_pushes(smoke_cfg.grid, 5, seed=3, optimum=optimum)
    assert pushes[-1] == optimum and len(set(pushes[:-1])) == 5
    grid = {(g.theta_deg, g.alpha_deg, g.length_mm) for g in grid_pushes(smoke_cfg.grid)}
    assert {(p.theta_deg, p.alpha_deg, p.length_mm) for p in pushes[:-1]} <= grid
    assert {p.label for p in pushes[:-1]} == {"grid"}
    assert len(timestep_pushes(smoke_cfg.grid, 10_000, seed=0)) == len(grid)


def test_scaled_iterations_keep_iterations_per_second():
    rule = scaled_iterations(50, 0.002)
    assert [rule(dt) for dt in STEPS_S] == [25, 50, 100, 200]
    assert scaled_iterations(1, 0.001)(0.004) == 1


@pytest.mark.slow
def test_a_small_real_run_at_2_and_1_ms(smoke_cfg):
    pushes = [TimestepPush("grid", 30.0, 0.0, 4.0), TimestepPush("optimum", 45.0, 0.0, 8.0)]
    table = timestep_table(SMOKE, [0.002, 0.001], pushes, solver_iterations=20)
    assert len(table) == 4 and table["ran"].all() and (table["solver_iterations"] == 20).all()
    values = table[list(QUANTITIES) + ["cpu_s"]].to_numpy(float)
    assert np.isfinite(values).all() and table["valid"].all()
    desired = np.asarray(smoke_cfg.reward.desired_rotation, float)
    rotvec = table[["rotvec_x_deg", "rotvec_y_deg", "rotvec_z_deg"]].to_numpy()
    np.testing.assert_allclose(table["r_stepV"], rotvec @ desired / np.linalg.norm(desired))
    assert (table["r_stepV"].abs() > 0.5).any()  # the pushes turn the object
    assert (table["pk1"] > smoke_cfg.sensors.haptic_baseline_counts).all()  # the pusher presses
    summary = convergence(table).summary.set_index("timestep_s")
    assert summary.at[0.001, "r_stepV_max_abs_deg"] == 0.0
    assert np.isfinite(summary.loc[0.002, ["r_stepV_max_abs_deg", "pk_max_abs_counts"]]).all()
    assert summary.at[0.002, "r_stepV_max_abs_deg"] > 0.0  # dt changes the physics
    assert summary.at[0.002, "pushes_run"] == 2


def test_the_solver_check_is_the_largest_change_per_time_step():
    base = {"ran": True, "label": "grid"}
    table = pd.DataFrame(
        [
            {**base, "timestep_s": 0.002, "push": 0, "r_stepV": 1.0},
            {**base, "timestep_s": 0.002, "push": 1, "r_stepV": 2.0},
            {**base, "timestep_s": 0.001, "push": 0, "r_stepV": 1.5},
        ]
    )
    scaled = table.assign(r_stepV=[1.25, 1.5, 1.5])
    refused = pd.DataFrame([{"timestep_s": 0.004, "ran": False, "push": None, "r_stepV": None}])
    checks = solver_check(table, pd.concat([refused, scaled], ignore_index=True))
    assert checks == {0.001: 0.0, 0.002: 0.5}
