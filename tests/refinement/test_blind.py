"""The blind pushes: seeded, in the grid's box, of the asked count, nested across counts."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pushpath.config import load_config
from pushpath.refinement.blind import blind_added, blind_pushes

GRID = load_config().grid


def test_the_blind_set_is_seeded_in_the_box_and_of_the_right_count():
    pushes = np.array(blind_pushes(GRID, 40, 22, "p_max"))
    assert pushes.shape == (40, 3)
    assert np.array_equal(pushes, np.array(blind_pushes(GRID, 40, 22, "p_max")))
    assert not np.array_equal(pushes, np.array(blind_pushes(GRID, 40, 23, "p_max")))
    assert (pushes[:, 0] >= GRID.theta_min_deg).all() and (pushes[:, 0] <= GRID.theta_max_deg).all()
    assert (pushes[:, 1] >= GRID.alpha_min_deg).all() and (pushes[:, 1] <= GRID.alpha_max_deg).all()
    assert (pushes[:, 2] == max(GRID.lengths_mm)).all()
    # spread over the box, not bunched in a corner
    assert pushes[:, 0].std() > 20 and pushes[:, 1].std() > 20


def test_a_larger_count_only_adds_pushes():
    assert blind_pushes(GRID, 50, 22, "p_max")[:20] == blind_pushes(GRID, 20, 22, "p_max")


def test_uniform_lengths_span_the_grids_lengths():
    lengths = np.array(blind_pushes(GRID, 200, 22, "uniform"))[:, 2]
    assert lengths.min() >= min(GRID.lengths_mm) and lengths.max() <= max(GRID.lengths_mm)
    assert lengths.max() - lengths.min() > 0.8 * (max(GRID.lengths_mm) - min(GRID.lengths_mm))


def test_each_blind_row_is_labelled_with_the_first_round_that_fits_it():
    rows = pd.DataFrame({"theta_deg": np.arange(10.0)})
    added = blind_added(rows, [0, 3, 7, 10], 7)
    assert added["round"].tolist() == [1, 1, 1, 2, 2, 2, 2]
    assert added["theta_deg"].tolist() == list(np.arange(7.0))
