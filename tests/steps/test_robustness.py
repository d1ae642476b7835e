"""Notebook 07's step on the tiny grid: every table, physics invariants, the figures."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushpath.config import ConfigFamily
from pushpath.density import load_dataset
from pushpath.density.dataset import pk_reference
from pushpath.results import Results
from pushpath.steps import robustness
from pushpath.surrogate import fit_surrogate

from .conftest import TINY_GRID

pytestmark = pytest.mark.slow  # pybullet pushes of the tiny grid and its variants

TINY = [*TINY_GRID, "robustness.n_seeds=2", "robustness.objects=[box,remote]"]
VERDICTS = {"supported", "not reproduced", "inconclusive", "not testable"}


@pytest.fixture(scope="module")
def step(density_run, tmp_path_factory):
    cfg, inputs, _ = density_run
    frame, _ = load_dataset(inputs.root / "data", cfg)
    surrogate, _ = fit_surrogate(frame, pk_reference(frame), cfg.rbfn)
    surrogate.save(inputs.root / "surrogate")
    out = Results(tmp_path_factory.mktemp("robustness"), inputs.root)
    return out, robustness.run(ConfigFamily(TINY), out, progress=False)


def test_a_stiffer_pusher_follows_its_set_point_more_closely(step):
    _, result = step
    compliance = result.compliance.sort_values("pusher_stiffness_n_per_m")
    assert list(compliance.pusher_stiffness_n_per_m) == [300.0, 4000.0]
    fraction = compliance.travel_mean_fraction.to_numpy()
    assert 0.0 < fraction[0] < fraction[1] <= 1.0 + 1e-9
    claims = [c for c in compliance.columns if " [" in c]
    assert len(claims) == 4 and set(compliance[claims].to_numpy().ravel()) <= VERDICTS


def test_hybrid_table_has_both_models_at_every_stiffness(step):
    _, result = step
    pairs = set(zip(result.hybrid.pusher_stiffness_n_per_m, result.hybrid.support, strict=True))
    assert pairs == {(k, s) for k in (300.0, 4000.0) for s in ("fixed_spring", "hybrid")}
    assert np.isfinite(result.hybrid.straight_yaw_deg).all()


def test_transfer_matrix_is_square_with_the_references(step):
    out, result = step
    matrix = result.transfer_matrix.set_index("learned on")
    assert list(matrix.columns) == ["box", "remote"]
    assert list(matrix.index) == ["box", "remote", *robustness.REFERENCES]
    executed = pd.read_csv(out.root / "data" / "robustness_transfer_paths.csv")
    assert len(executed) == 2 * 2 * 2  # sources x targets x learners
    valid = executed[executed.valid]
    means = valid.groupby(["source", "target"]).r_stepV.mean()
    for (source, target), mean in means.items():
        assert mean == pytest.approx(matrix.loc[source, target])
    counts = result.transfer_valid.set_index("learned on")
    assert counts.to_numpy().sum() == len(valid)
    fraction = result.transfer_fraction.set_index("learned on")
    physics = matrix.loc[robustness.PHYSICS_BEST]
    assert np.allclose(fraction * physics, matrix.loc[["box", "remote"]], equal_nan=True)
    averaged = result.transfer_averaged.set_index("learned on")
    assert (averaged == (counts / 2 >= 0.5)).all().all()  # 2 learners, the default rule
    # the search starts at the best grid node: physics finds at least that
    assert (physics >= matrix.loc[robustness.GRID_BEST] - 1e-9).all()


def test_simulators_are_scored_on_the_fresh_pushes(step):
    out, result = step
    pushes = pd.read_csv(out.root / "data" / "robustness_offgrid_pushes.csv")
    assert len(pushes) == 5
    sims = result.simulators
    assert list(sims.simulator) == ["rbfn", "gp", "thin_plate", "rbfn_step30"]
    rmse = sims[[c for c in sims.columns if c.startswith("offgrid_rmse_")]]
    assert rmse.shape[1] == 6 and np.isfinite(rmse.to_numpy()).all()
    # the off-grid RMSE recomputed from the pushes for the saved RBFN (yaw)
    import torch

    from pushpath.surrogate import Surrogate

    rbfn = Surrogate.load(out.inputs / "surrogate")
    ok = pushes[pushes.valid]
    x = torch.tensor(ok[["theta_deg", "alpha_deg", "length_mm"]].to_numpy(float))
    yaw = rbfn.visual(x)[:, 2].numpy()
    expected = np.sqrt(((yaw - ok.yaw_deg.to_numpy()) ** 2).mean())
    assert sims.offgrid_rmse_yaw_deg.iloc[0] == pytest.approx(expected)


def test_verdicts_and_learning_cover_every_reading(step):
    _, result = step
    readings = set(result.variants.variant[result.variants.reading])
    assert set(result.verdicts.variant) == readings
    assert set(result.verdicts.verdict) <= VERDICTS
    assert set(result.learning.variant) == readings
    assert (result.learning.learners == 2).all()


def test_answers_and_figures_are_drawn_from_the_files(step):
    out, result = step
    text = robustness.answers(result)
    for heading in ("Pusher compliance", "hybrid model", "five objects", "simulator's fit"):
        assert heading in text
    assert f"{result.compliance.travel_mean_fraction.iloc[0]:.1%}" in text
    figures = robustness.figures(out)
    assert set(figures) == {
        "robustness_travel",
        "robustness_hybrid",
        "robustness_transfer_matrix",
        "robustness_simulators",
        "robustness_verdicts",
    }


def test_a_second_run_of_the_same_job_cache_stops_at_once(tmp_path, monkeypatch):
    """Two step-07 runs of the same overrides (the canonical one and a --run NAME beside it)
    share one job cache; the second stops before it computes anything, naming the first."""
    from pushpath.config import ConfigFamily
    from pushpath.locks import Busy, exclusive
    from pushpath.robustness.jobs import run_cache
    from pushpath.steps.robustness import step

    monkeypatch.setenv("PUSHPATH_CACHE", str(tmp_path))
    family = ConfigFamily(["profile=smoke"])
    cache = run_cache(family.overrides)
    monkeypatch.setattr(step, "_run", lambda *args: pytest.fail("computed under a held lock"))
    with exclusive(cache.with_name(f"{cache.name}.lock"), "the first run", "wait"):
        with pytest.raises(Busy, match=r"is writing step 07's job cache"):
            step.run(family, out=None, progress=False)
