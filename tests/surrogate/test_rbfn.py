"""RBFN fit: recovers a known response, grouped folds, determinism, save/load, bad input."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from pushpath.config import load_config
from pushpath.surrogate import Surrogate, fit_surrogate
from pushpath.surrogate.baselines import gaussian_process, rbf_interpolator
from pushpath.surrogate.crossval import folds, out_of_fold, push_groups, scores
from pushpath.surrogate.model import anchor_rows
from pushpath.surrogate.synthetic import PK_REF, known_response, synthetic_frame


@pytest.fixture(scope="module")
def fitted(frame, smoke_rbfn):
    return fit_surrogate(frame, PK_REF, smoke_rbfn, data_hash="synthetic")


def test_recovers_a_known_smooth_response(fitted):
    surrogate, report = fitted
    r2 = dict(zip(report.scores.output, report.scores.r2, strict=True))
    assert r2["yaw_deg"] > 0.99 and r2["pitch_deg"] > 0.99
    assert min(r2["pk1"], r2["pk2"], r2["pk4"]) > 0.99
    # and between the grid points, away from the data
    theta, alpha, length = 22.0, -37.0, 7.0
    expected = np.array(known_response(theta, alpha, length))
    x = torch.tensor([[theta, alpha, length]], dtype=torch.float64)
    assert np.allclose(surrogate.visual(x)[0].numpy(), expected[:3], atol=0.3)
    assert np.allclose(surrogate.haptic(x)[0].numpy(), expected[3:], atol=3.0)


def test_zero_push_is_pinned_to_no_change(fitted):
    surrogate, _ = fitted
    x = torch.tensor([[0.0, 0.0, 0.0], [45.0, -30.0, 0.0]], dtype=torch.float64)
    assert surrogate.visual(x).abs().max() < 0.1
    assert (surrogate.haptic(x) - torch.as_tensor(PK_REF)).abs().max() < 1.0


def test_anchor_rows_are_zero_pushes(frame):
    anchors = anchor_rows(frame, PK_REF)
    assert len(anchors) == 81 and (anchors.length_mm == 0).all()
    assert (anchors[["roll_deg", "pitch_deg", "yaw_deg"]] == 0).all().all()
    assert np.allclose(anchors[["pk1", "pk2", "pk4"]].iloc[0], PK_REF)


def test_folds_never_split_a_pushs_repeats():
    frame = synthetic_frame(noise=1.0, repeats=3)
    x = frame[["theta_deg", "alpha_deg", "length_mm"]].to_numpy()
    groups = push_groups(x)
    assert len(np.unique(groups)) == 405
    for train, test in folds(x, 5, seed=0):
        assert not set(groups[train]) & set(groups[test])


def test_fit_is_deterministic_bit_for_bit(frame, smoke_rbfn, fitted):
    again, _ = fit_surrogate(frame, PK_REF, smoke_rbfn, data_hash="synthetic")
    for name, model in fitted[0].models.items():
        for key, value in model.state_dict().items():
            assert torch.equal(value, again.models[name].state_dict()[key]), (name, key)


def test_save_and_load_round_trip(tmp_path, fitted):
    surrogate, _ = fitted
    surrogate.save(tmp_path)
    loaded = Surrogate.load(tmp_path)
    x = torch.tensor([[10.0, 20.0, 5.0], [-60.0, 60.0, 10.0]], dtype=torch.float64)
    assert torch.equal(loaded.visual(x), surrogate.visual(x))
    assert torch.equal(loaded.haptic(x), surrogate.haptic(x))
    assert loaded.card["data_hash"] == "synthetic"
    assert loaded.card["inputs"]["units"] == ["deg", "deg", "mm"]


def test_load_names_the_fix_when_missing(tmp_path):
    with pytest.raises(FileNotFoundError, match="pushpath reproduce --only 03"):
        Surrogate.load(tmp_path)


@pytest.mark.parametrize(
    "damage",
    [
        lambda d: (d / "rbfn.pt").write_bytes((d / "rbfn.pt").read_bytes()[:-100]),  # truncated
        lambda d: (d / "rbfn.pt").write_bytes(b"not a torch file"),  # corrupt
        lambda d: (d / "rbfn_card.json").write_text('{"weights_sha256": "0" }'),  # another fit
        lambda d: (d / "rbfn_card.json").write_text("{"),  # broken card
    ],
)
def test_a_damaged_or_mismatched_file_names_the_refit(tmp_path, fitted, damage):
    from pushpath.surrogate.model import SurrogateFileError

    fitted[0].save(tmp_path)
    damage(tmp_path)
    with pytest.raises(SurrogateFileError, match=r"pushpath reproduce --only 03 --force") as error:
        Surrogate.load(tmp_path)
    assert "weights_only" not in str(error.value)


def test_baselines_score_on_the_same_folds(frame):
    x = frame[["theta_deg", "alpha_deg", "length_mm"]].to_numpy()
    y = frame[["yaw_deg"]].to_numpy()
    low, high = np.array([-60.0, -60.0, 0.0]), np.array([60.0, 60.0, 10.0])
    splits = folds(x, 3, seed=0)
    for predictor in (
        rbf_interpolator(1e-3, low, high),
        gaussian_process(low, high, load_config(["surrogate=gp"]).surrogate),
    ):
        table = scores(y, out_of_fold(predictor, x, y, splits), ["yaw_deg"])
        assert table.r2.iloc[0] > 0.99


def test_bad_data_is_refused(frame, smoke_rbfn):
    with pytest.raises(ValueError, match="no valid pushes"):
        fit_surrogate(frame.assign(valid=False), PK_REF, smoke_rbfn)
    with pytest.raises(ValueError, match="no valid pushes"):
        fit_surrogate(frame.iloc[:0], PK_REF, smoke_rbfn)
    broken = frame.copy()
    broken.loc[3, "yaw_deg"] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        fit_surrogate(broken, PK_REF, smoke_rbfn)
