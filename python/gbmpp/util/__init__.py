"""Helpers every layer may use: value checks and configuration files."""
