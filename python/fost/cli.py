"""The ``fost`` command line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from . import __version__


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``fost`` command."""
    parser = argparse.ArgumentParser(prog="fost", description=__doc__)
    parser.add_argument("--version", action="version", version=f"fost {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    info = sub.add_parser("info", help="summarise a coefficient file (WAMIT, Capytaine, AQWA)")
    info.add_argument("path")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``fost`` console script."""
    args = build_parser().parse_args(argv)
    if args.command == "info":
        from .io import read_any

        hd = read_any(args.path)
        print(hd)
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
