"""The ``fowtwin`` command line: ``fowtwin check-config FILE [FILE ...]``,
``fowtwin verify ARCHIVE [ARCHIVE ...]``."""

from __future__ import annotations

import argparse
import sys

from fowtwin.errors import FowtwinError

__all__ = ["main"]


def _check_config(args):
    from fowtwin.config import load_config

    cfg = load_config(*args.files, schema_path=args.schema)
    print(
        f"config OK: {len(cfg['sea_states'])} sea states, tests {sorted(cfg['tests'])}, "
        f"engine {cfg['engine']['name']}"
    )


def _verify(args):
    from fowtwin.archive import verify_archive

    for path in args.archives:
        names = verify_archive(path)
        print(f"{path}: OK, {len(names)} files match the SHA-256 manifest")


def main(argv=None):
    """Entry point of the ``fowtwin`` console script; returns the exit code."""
    parser = argparse.ArgumentParser(prog="fowtwin", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser(
        "check-config", help="validate config files (later ones merged over earlier)"
    )
    p.add_argument(
        "files", nargs="+", help="YAML config files, e.g. config/config.yaml"
    )
    p.add_argument(
        "--schema",
        default=None,
        help="JSON schema (default: the one shipped with fowtwin, config/schema.yaml)",
    )
    p.set_defaults(func=_check_config)
    p = sub.add_parser(
        "verify",
        help="check study archives (.tar.gz or extracted folder) against their manifest",
    )
    p.add_argument("archives", nargs="+", metavar="ARCHIVE", help="fowtwin-*.tar.gz")
    p.set_defaults(func=_verify)
    args = parser.parse_args(argv)
    try:
        args.func(args)
    except FowtwinError as err:
        print(f"fowtwin {args.command}: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
