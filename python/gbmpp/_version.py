"""The package version, in one place (read by the package, the summaries and the files)."""

__version__ = "0.2.0"
