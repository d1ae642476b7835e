"""The ``pushpath`` command: reproduce the pipeline, check results, print the config."""

from __future__ import annotations

import argparse
import sys

from .config import ConfigError, compose_config, to_validated
from .config.overrides import check_launcher, train_jobs

MAX_DRIFTS_SHOWN = 20
HYDRA_OWN_FLAGS = {
    *("--help", "-h", "--hydra-help", "--cfg", "-c", "--info", "--resolve", "--package", "-p"),
    *("--config-name", "-cn", "--config-path", "-cp", "--config-dir", "-cd"),
    *("--experimental-rerun", "--shell-completion", "-sc"),
}
"""Hydra flags that print instead of running, take a value, or pick another config: with
them, Hydra checks the command line itself."""


def _reproduce(args: argparse.Namespace) -> int:
    from .pipeline import PipelineError, reproduce

    try:
        reproduce(
            args.overrides,
            force=args.force,
            only=args.only,
            run=args.run,
            reference=args.reference,
            slots=args.jobs,
        )
    except (ConfigError, PipelineError, KeyError, ValueError) as error:
        print(f"pushpath reproduce: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            "pushpath reproduce: interrupted; the running steps' staging folders were removed, "
            "finished steps are kept (run the same command again to go on)",
            file=sys.stderr,
        )
        return 130
    if args.overrides or args.run:
        return 0
    # The canonical run: results/ against the record, whether steps ran or were skipped.
    return _report_check("pushpath reproduce", "HEAD", MAX_DRIFTS_SHOWN)


def _report_check(command: str, ref: str, shown: int | None) -> int:
    """Print both tiers' failures (at most ``shown``) and their summary; 0 when both hold."""
    from .pipeline.check import check_report

    report = check_report(ref=ref)
    drifts = report.drifts
    for drift in drifts[:shown]:
        print(f"DRIFT {drift}")
    if shown is not None and len(drifts) > shown:
        print(f"... and {len(drifts) - shown} more (pushpath check lists all)")
    for reading in report.moved[:shown]:
        print(f"MOVED {reading}")
    print(report.summary())
    verdict = "reproduced" if report.ok else "NOT reproduced"
    print(f"{command}: results {verdict} against the committed record ({ref})")
    return 0 if report.ok else 1


def _check(args: argparse.Namespace) -> int:
    from .pipeline.check import CheckError

    try:
        return _report_check("pushpath check", args.ref, None)
    except CheckError as error:
        print(f"pushpath check: {error}", file=sys.stderr)
        return 2


def _results_page(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .pipeline.results_page import RESULTS_PAGE, write_results_page
    from .runs import COMMITTED_RESULTS

    results = Path(args.results) if args.results else COMMITTED_RESULTS
    if not (results / "tables").is_dir():
        print(
            f"pushpath results-page: {results} holds no tables/: not a run's results",
            file=sys.stderr,
        )
        return 2
    out = (
        Path(args.out)
        if args.out
        else (RESULTS_PAGE if not args.results else results / "results.md")
    )
    print(write_results_page(results, out))
    return 0


def _figures(args: argparse.Namespace) -> int:
    import time
    from pathlib import Path

    from .figures import redraw
    from .runs import COMMITTED_RESULTS, RUNS_DIR

    source = Path(args.results or COMMITTED_RESULTS)
    target = Path(args.out or RUNS_DIR / "figures")
    start = time.perf_counter()
    try:
        written = redraw(source, target, only=args.only)
    except (FileNotFoundError, KeyError, ValueError) as error:
        print(f"pushpath figures: {error}", file=sys.stderr)
        return 2
    print(
        f"pushpath figures: {len(written)} figures from {source} in "
        f"{time.perf_counter() - start:.1f} s -> {target / 'figures'}"
    )
    return 0


def _config(args: argparse.Namespace) -> int:
    from omegaconf import OmegaConf

    try:
        cfg = compose_config(args.overrides)
        to_validated(cfg)
    except ConfigError as error:
        print(f"pushpath config: {error}", file=sys.stderr)
        return 2
    print(OmegaConf.to_yaml(cfg, resolve=True), end="")  # values, not ${...} references
    return 0


def _train(args: argparse.Namespace) -> int:
    from .agents import app

    if not HYDRA_OWN_FLAGS & set(args.overrides):
        try:
            check_launcher(args.overrides)
            for job in train_jobs(args.overrides):
                to_validated(compose_config(job))  # every job, before any trains
        except ConfigError as error:
            print(f"pushpath train: {error}", file=sys.stderr)
            return 2
    sys.argv = ["pushpath train", *args.overrides]  # Hydra parses its own command line
    app.main()
    return 0


def _sweep(args: argparse.Namespace) -> int:
    import time

    from .readings.report import READING_COLUMNS, IncompleteSweepError, run_sweep

    start = time.perf_counter()
    try:
        check_launcher(args.overrides)
        folder, verdicts = run_sweep(args.overrides)
    except (ConfigError, RuntimeError, IncompleteSweepError) as error:
        print(f"pushpath sweep: {error}", file=sys.stderr)
        return 2
    counts = verdicts.verdict.value_counts().to_dict()
    n_readings = len(verdicts[READING_COLUMNS].drop_duplicates())
    print(
        f"pushpath sweep: {n_readings} readings, {len(verdicts)} claim tests in "
        f"{time.perf_counter() - start:.0f} s; verdicts {counts}; report in {folder}"
    )
    return 0


def _sensitivity(args: argparse.Namespace) -> int:
    import time

    from .locks import Busy
    from .sensitivity.command import run_sensitivity
    from .sensitivity.report import IncompleteRoundError

    start = time.perf_counter()
    try:
        check_launcher(args.overrides)
        folder = run_sensitivity(args.overrides, name=args.name)
    except (ConfigError, RuntimeError, IncompleteRoundError, Busy) as error:
        print(f"pushpath sensitivity: {error}", file=sys.stderr)
        return 2
    print(f"pushpath sensitivity: done in {time.perf_counter() - start:.0f} s; report in {folder}")
    return 0


def _own_command(name: str, run) -> int:
    """Run a command that writes its own record (``run()`` returns its folder): exit 2 with
    one line on a bad override or a busy folder, else one line with the time and folder."""
    import time

    from .locks import Busy

    start = time.perf_counter()
    try:
        folder = run()
    except (ConfigError, RuntimeError, Busy) as error:
        print(f"pushpath {name}: {error}", file=sys.stderr)
        return 2
    print(f"pushpath {name}: done in {time.perf_counter() - start:.0f} s; tables in {folder}")
    return 0


def _paths(args: argparse.Namespace) -> int:
    from .pathstudy.command import run_path_study

    return _own_command("paths", lambda: run_path_study(args.overrides))


def _refine(args: argparse.Namespace) -> int:
    from .refinement.command import run_refinement

    return _own_command("refine", lambda: run_refinement(args.overrides))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pushpath", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser(
        "reproduce", help="run the numbered notebooks (papermill), each after the steps it needs"
    )
    run.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. profile=smoke agent=nac")
    run.add_argument("--force", action="store_true", help="rerun steps even when unchanged")
    run.add_argument("--only", metavar="NN", help="run step NN and the steps it needs")
    run.add_argument(
        "--run",
        metavar="NAME",
        help="write to runs/NAME/ (default with overrides: a name made from them)",
    )
    run.add_argument(
        "--reference",
        metavar="DIR",
        help="copy steps whose inputs equal those in DIR (an earlier run's folder; "
        "default: the committed results/) instead of recomputing them",
    )
    run.add_argument(
        "-j",
        "--jobs",
        type=int,
        metavar="N",
        help="steps run at once, each as soon as the steps it needs are done (default: 2, "
        "1 on a one-core machine)",
    )
    run.set_defaults(func=_reproduce)

    check = sub.add_parser("check", help="compare results/ with the committed results")
    check.add_argument("--ref", default="HEAD", help="git revision holding the reference results")
    check.set_defaults(func=_check)

    train = sub.add_parser(
        "train",
        help="train n_seeds learners (Hydra app: overrides, -m sweeps, hydra/launcher=...)",
        add_help=False,
    )
    train.add_argument(
        "overrides",
        nargs=argparse.REMAINDER,
        help="Hydra overrides and flags, e.g. -m agent=reinforce,nac",
    )
    train.set_defaults(func=_train)

    figures = sub.add_parser(
        "figures", help="redraw every figure from the data files behind it (no recomputing)"
    )
    figures.add_argument("--only", metavar="NN", help="only step NN's figures")
    figures.add_argument("--results", metavar="DIR", help="read from DIR (default: results/)")
    figures.add_argument(
        "--out", metavar="DIR", help="write DIR/figures/*.png (default: runs/figures/)"
    )
    figures.set_defaults(func=_figures)

    sweep = sub.add_parser(
        "sweep",
        help="the open choices of the comparison as a Hydra multirun (conf/readings.yaml)",
    )
    sweep.add_argument(
        "overrides",
        nargs="*",
        help="Hydra overrides for every cell, e.g. profile=smoke, or where jobs run: "
        "hydra/launcher=slurm (only launcher overrides: the canonical sweep, results/sweep/)",
    )
    sweep.set_defaults(func=_sweep)

    sensitivity = sub.add_parser(
        "sensitivity",
        help="step-size and haptic-weight sweeps, tuned comparison (conf/sensitivity.yaml)",
    )
    sensitivity.add_argument(
        "overrides",
        nargs="*",
        help="settings.<field>=... (what the sweeps span), config overrides for every job "
        "(profile=smoke), or where jobs run (hydra/launcher=slurm); with none but the "
        "launcher's, the canonical run that also writes results/sensitivity/",
    )
    sensitivity.add_argument(
        "--name", help="run folder runs/sensitivity/NAME (default: from the overrides)"
    )
    sensitivity.set_defaults(func=_sensitivity)

    paths = sub.add_parser(
        "paths",
        help="does the path matter in physics? learning and a path search in the pybullet "
        "scene (conf/pathstudy.yaml)",
    )
    paths.add_argument(
        "overrides",
        nargs="*",
        help="settings.<field>=... (conf/pathstudy.yaml) and config overrides for every job "
        "(scene/object=bottle); with none, the canonical run that writes results/paths/",
    )
    paths.set_defaults(func=_paths)

    refine = sub.add_parser(
        "refine",
        help="refine the simulator where the learners go, against as many pushes spent "
        "blindly (conf/refinement.yaml)",
    )
    refine.add_argument(
        "overrides",
        nargs="*",
        help="settings.<field>=... (conf/refinement.yaml) and config overrides for every round "
        "(surrogate=gp); with none, the canonical run that writes results/refinement/",
    )
    refine.set_defaults(func=_refine)

    page = sub.add_parser(
        "results-page", help="regenerate docs/results.md (or a run's results.md) from its tables"
    )
    page.add_argument("--results", metavar="DIR", help="read from DIR (default: results/)")
    page.add_argument("--out", metavar="FILE", help="default: docs/results.md, or DIR/results.md")
    page.set_defaults(func=_results_page)

    config = sub.add_parser("config", help="print the composed, validated config")
    config.add_argument("overrides", nargs="*", help="Hydra overrides")
    config.set_defaults(func=_config)
    return parser


def main(argv: list[str] | None = None) -> int:
    from .config.paths import mark_launcher

    mark_launcher()  # the runs this command starts are named after it, in any worker
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["train"]:  # everything after `train` is Hydra's, --help included
        return _train(argparse.Namespace(overrides=argv[1:]))
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
