"""Command-line entry point ``gbmpp``."""

from __future__ import annotations

import argparse
import sys

import gbmpp


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="gbmpp", description="grain-based model of brittle rock")
    ap.add_argument("--version", action="version", version=f"gbmpp {gbmpp.__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("demo", help="granular packing compressed between two platens")
    args, rest = ap.parse_known_args(argv)
    if args.command == "demo":
        from gbmpp import demo

        demo.main(rest)
    return 0


if __name__ == "__main__":
    sys.exit(main())
