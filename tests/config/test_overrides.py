"""The jobs a Hydra command line runs (Hydra's public override parser, no private sweeper)."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError
from pushpath.config.overrides import train_jobs


def test_sweeps_expand_to_their_product_the_last_key_fastest():
    jobs = train_jobs(["+arm=a,b", "seed=range(0,2)", "reward=visual"])
    assert jobs == [
        ["+arm=a", "seed=0", "reward=visual"],
        ["+arm=a", "seed=1", "reward=visual"],
        ["+arm=b", "seed=0", "reward=visual"],
        ["+arm=b", "seed=1", "reward=visual"],
    ]


def test_quoted_commas_and_lists_are_one_value():
    assert train_jobs(["y='a,b'", "x=[1,2]"]) == [["y='a,b'", "x=[1,2]"]]


def test_no_overrides_is_one_job_and_hydra_flags_are_left_out():
    assert train_jobs([]) == [[]]
    assert train_jobs(["--multirun", "hydra/launcher=joblib", "agent=nac"]) == [["agent=nac"]]


@pytest.mark.parametrize(
    ("override", "message"),
    [("lr=interval(0,1)", "interval sweep"), ("agent=glob(*)", "cannot expand"), ("a=[", "parse")],
)
def test_what_has_no_list_of_jobs_is_a_one_line_config_error(override, message):
    with pytest.raises(ConfigError, match=message) as error:
        train_jobs([override])
    assert "\n" not in str(error.value)
