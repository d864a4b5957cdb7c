"""The ``gbmpp`` command line (``gbmpp --help``)."""

from gbmpp.cli.main import build_parser, main

__all__ = ["build_parser", "main"]
