"""The command line: one-line errors that name the fix."""

from __future__ import annotations

import pytest

from pushpath.cli import main, train_jobs
from pushpath.config import ConfigError, compose_config


def test_check_names_a_bad_ref(capsys):
    assert main(["check", "--ref", "no-such-revision"]) == 2
    err = capsys.readouterr().err.strip()
    assert "no-such-revision" in err and "is not a revision" in err and "\n" not in err


@pytest.mark.parametrize(
    ("overrides", "named"),
    [
        (["agent.sigma=-1"], "agent.sigma=-1.0 is out of range"),
        (["-m", "agent=reinforce,nac", "agent.foo=2"], "Key 'foo' not in"),
        (["task=nope"], "Could not find 'task/nope'"),
    ],
)
def test_train_rejects_a_bad_override_in_one_line(capsys, overrides, named):
    assert main(["train", *overrides, "profile=smoke"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("pushpath train: ") and named in err and "\n" not in err


def test_a_syntax_error_is_one_line(capsys):
    assert main(["train", "seed=[1"]) == 2
    err = capsys.readouterr().err.strip()
    assert "cannot parse the overrides" in err and "\n" not in err


def test_train_jobs_expand_sweeps_and_skip_hydra_flags():
    jobs = train_jobs(["-m", "agent=reinforce,nac", "reward=visual", "hydra/launcher=joblib"])
    assert jobs == [["agent=reinforce", "reward=visual"], ["agent=nac", "reward=visual"]]


def test_option_lists_hide_the_internal_schemas():
    with pytest.raises(ConfigError) as error:
        compose_config(["profile=bogus"])
    message = str(error.value)
    assert "options for profile= are full, smoke" in message and "schema" not in message


def test_train_names_the_refit_for_a_damaged_simulator_in_one_line(tmp_path):
    from pushpath.config import load_config
    from pushpath.surrogate import fit_surrogate
    from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

    simulator = tmp_path / "surrogate"
    fit_surrogate(synthetic_frame(), PK_REF, load_config(["profile=smoke"]).rbfn)[0].save(simulator)
    weights = simulator / "rbfn.pt"
    weights.write_bytes(weights.read_bytes()[:1000])  # truncated
    run_dir = tmp_path / "run"
    with pytest.raises(SystemExit) as stop:
        main(
            [
                "train",
                "profile=smoke",
                f"task.surrogate_dir={simulator}",
                f"hydra.run.dir={run_dir}",
            ]
        )
    message = str(stop.value.code)
    assert message.startswith("pushpath train: ") and "\n" not in message
    assert "pushpath reproduce --only 03 --force" in message and "weights_only" not in message
    assert not run_dir.exists()  # no empty run folder left behind


def test_config_prints_resolved_values(capsys):
    import yaml

    assert main(["config", "agent=nac", "agent.batch_size=17"]) == 0
    printed = capsys.readouterr().out
    assert "${" not in printed
    assert yaml.safe_load(printed)["report"]["curve_window"] == 17  # the agent's batch size
