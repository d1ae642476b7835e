"""The ``pushpath`` command: reproduce the pipeline, check results, print the config."""

from __future__ import annotations

import argparse
import sys

from .config import ConfigError, compose_config, to_validated


def _reproduce(args: argparse.Namespace) -> int:
    from .pipeline import PipelineError, reproduce

    try:
        reproduce(args.overrides, force=args.force, only=args.only)
    except (ConfigError, PipelineError, KeyError) as error:
        print(f"pushpath reproduce: {error}", file=sys.stderr)
        return 2
    return 0


def _check(args: argparse.Namespace) -> int:
    from .pipeline import check_results

    drifts = check_results(ref=args.ref)
    for drift in drifts:
        print(f"DRIFT {drift}")
    print(f"pushpath check: {len(drifts)} drift(s) against {args.ref}")
    return 1 if drifts else 0


def _config(args: argparse.Namespace) -> int:
    from omegaconf import OmegaConf

    try:
        cfg = compose_config(args.overrides)
        to_validated(cfg)
    except ConfigError as error:
        print(f"pushpath config: {error}", file=sys.stderr)
        return 2
    print(OmegaConf.to_yaml(cfg), end="")
    return 0


def _train(args: argparse.Namespace) -> int:
    from .agents import app

    sys.argv = ["pushpath train", *args.overrides]  # Hydra parses its own command line
    app.main()
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pushpath", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("reproduce", help="run the numbered notebooks in order (papermill)")
    run.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. profile=smoke agent=nac")
    run.add_argument("--force", action="store_true", help="rerun steps even when unchanged")
    run.add_argument("--only", metavar="NN", help="run step NN and the steps it needs")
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

    config = sub.add_parser("config", help="print the composed, validated config")
    config.add_argument("overrides", nargs="*", help="Hydra overrides")
    config.set_defaults(func=_config)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["train"]:  # everything after `train` is Hydra's, --help included
        return _train(argparse.Namespace(overrides=argv[1:]))
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
