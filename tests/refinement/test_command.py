"""The refinement end to end at a tiny size, for every simulator: its files, its versioned
data sets, the blind design at the loop's counts, its cache; its errors."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from pushpath.config import ConfigError, load_config
from pushpath.config.paths import cache_dir
from pushpath.density import load_dataset
from pushpath.refinement.command import output_folder, physics_optimum, run_refinement
from pushpath.refinement.settings import split_overrides
from pushpath.runs import COMMITTED_RESULTS

TINY = [
    "settings.arms=[nac_standard]",
    "settings.n_seeds=2",
    "settings.max_rounds=1",
    "settings.n_workers=1",
    "agent=nac",
    "agent.max_episodes=25",
    "metrics.outcome_horizon=25",
    "metrics.eval_every=5",
    "metrics.eval_episodes=50",
    "metrics.cem_iterations=20",
    "metrics.cem_population=32",
    "metrics.bootstrap_resamples=200",
    "rbfn.centre_counts=[32]",
    "rbfn.betas=[1.0]",
    "rbfn.ridges=[1e-4]",
    "rbfn.folds=3",
    "rbfn.interpolator_smoothings=[1e-2]",
]


def test_only_the_canonical_run_writes_the_record():
    assert output_folder([]) == COMMITTED_RESULTS / "refinement"
    assert COMMITTED_RESULTS not in output_folder(["settings.n_seeds=2"]).parents


def test_the_physics_optimum_is_read_from_the_comparison(tmp_path):
    path = tmp_path / "comparison.json"
    best = {"theta_deg": 42.5, "alpha_deg": -5.25, "r_stepV": 7.125}
    path.write_text(json.dumps({"transfer": {"continuous_straight": best}}))
    optimum = physics_optimum(path, 10.0)
    assert (optimum.theta_deg, optimum.alpha_deg, optimum.length_mm, optimum.r_stepV) == (
        42.5,
        -5.25,
        10.0,
        7.125,
    )
    path.write_text("{}")
    with pytest.raises(ConfigError, match="continuous_straight"):
        physics_optimum(path, 10.0)


def test_a_bad_setting_or_config_stops_before_any_round():
    with pytest.raises(ConfigError, match="settings.n_seeds"):
        run_refinement(["settings.n_seeds=0"])
    with pytest.raises(ConfigError, match="agent.learning_rate"):
        run_refinement(["agent.learning_rate=-1"])
    assert not (cache_dir() / "refinement").exists()


@pytest.mark.slow
@pytest.mark.parametrize("surrogate", ["rbfn", "gp", "thin_plate"])
def test_a_tiny_refinement_writes_its_record_and_reuses_its_rounds(surrogate):
    overrides = [*TINY, f"surrogate={surrogate}"]
    folder = run_refinement(overrides)
    names = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert names == [
        "data/refinement_blind/density_push.csv",
        "data/refinement_blind/density_push.meta.json",
        "data/refinement_landscape.csv.gz",
        "data/refinement_learned.csv",
        "data/refinement_loop/density_push.csv",
        "data/refinement_loop/density_push.meta.json",
        "data/refinement_paths.csv",
        "figures/refinement_landscape.png",
        "figures/refinement_outcome.png",
        "metrics/refinement.json",
        "metrics/refinement_run.json",
        "tables/refinement_arms.csv",
        "tables/refinement_rounds.csv",
    ]
    cfg = load_config(split_overrides(overrides)[1])
    grid, _ = load_dataset(COMMITTED_RESULTS / "data", cfg)
    loop, _ = load_dataset(folder / "data" / "refinement_loop", cfg)  # versioned, loadable
    blind, _ = load_dataset(folder / "data" / "refinement_blind", cfg)
    assert list(loop.columns) == [*grid.columns, "round", "source"]
    assert (loop["round"].iloc[: len(grid)] == 0).all()
    assert loop.iloc[: len(grid)][grid.columns.drop("reason")].equals(grid.drop(columns="reason"))
    rounds = pd.read_csv(folder / "tables" / "refinement_rounds.csv")
    fitted = rounds.set_index(["design", "round"])["pushes_fitted"]
    # round 1 fitted every push round 0 chose: 1 optimum, 9 neighbours, 2 learned ends at most
    assert 0 < fitted[("loop", 1)] == (loop["round"] == 1).sum() <= 12
    assert fitted[("blind", 1)] == fitted[("loop", 1)] == (blind["round"] == 1).sum()
    assert set(loop.loc[loop["round"] == 1, "source"]) <= {
        "optimum",
        "neighbourhood",
        "learned_end",
    }
    assert (blind.loc[blind["round"] == 1, "length_mm"] == max(cfg.grid.lengths_mm)).all()
    arms = pd.read_csv(folder / "tables" / "refinement_arms.csv")
    assert len(arms) == 2 * 2 and arms["outcome_median_deg"].notna().all()  # 2 designs, 2 rounds
    reasons = rounds["stop_reason"].fillna("").tolist()
    assert reasons[0] == reasons[2] == reasons[3] == ""  # only the loop's last round stops
    assert reasons[1] in ("budget", "no improvement")  # round 1 of a budget of 1
    paths = pd.read_csv(folder / "data" / "refinement_paths.csv")
    assert len(paths[paths["design"] == "loop"]) == 2 * 2  # two seeds, rounds 0 and 1
    assert len(paths[paths["design"] == "blind"]) == 2 * 2
    before = (folder / "tables" / "refinement_rounds.csv").read_bytes()
    kept = sorted(p.name for p in (cache_dir() / "refinement").iterdir())
    run_refinement(overrides)  # every round is kept: nothing recomputed, the same tables
    assert sorted(p.name for p in (cache_dir() / "refinement").iterdir()) == kept
    assert (folder / "tables" / "refinement_rounds.csv").read_bytes() == before
