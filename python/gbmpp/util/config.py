"""Configuration files: TOML read with errors that name the file, and tables checked against
what they may hold. Every file kind (rock, sweep, calibration targets) reads through here."""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from gbmpp.util.validate import finite_positive, huge

_FLOAT_MAX = 1.7976931348623157e308  # sys.float_info.max: larger integers do not fit a float


def read_toml(path: str | Path, kind: str) -> dict[str, Any]:
    """The table in a TOML file; a missing, non-UTF-8 or malformed file gives a ValueError
    naming the file (`kind`: "sweep file", "targets file", ...)."""
    p = Path(path)
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"{kind} {p} does not exist") from None
    except UnicodeDecodeError as err:  # TOML is UTF-8; the codec's message names no file
        raise ValueError(
            f"{kind} {p} is not valid TOML: it is not UTF-8 text ({err.reason} at byte {err.start})"
        ) from None
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"{kind} {p} is not valid TOML: {err}") from None
    except OSError as err:  # a directory, no permission, ...
        raise ValueError(f"{kind} {p} cannot be read: {err.strerror or err}") from None


def specimen_sizes(where: str, table: Any) -> dict[str, float]:
    """A [specimen] table of a sweep or targets file: width, height, diameter in m, each > 0."""
    if not isinstance(table, Mapping) or set(table) - {"width", "height", "diameter"}:
        raise ValueError(f"{where}: [specimen] takes width, height and diameter (m)")
    return {
        k: finite_positive(f"{where}: specimen.{k}", v, "a finite length > 0 m")
        for k, v in table.items()
    }


def seed_list(where: str, name: str, value: Any) -> list[int]:
    """A non-empty list of distinct integers >= 0 (seeds), else a ValueError naming it."""
    if not (
        isinstance(value, list)
        and value
        and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in value)
    ):
        raise ValueError(f"{where}: {name} = {value!r} is not allowed: a list of integers >= 0")
    if len(set(value)) != len(value):
        raise ValueError(f"{where}: {name} = {value} repeats a value")
    return list(value)


def check_table(
    table: Any, allowed: Sequence[str], where: str, required: Sequence[str] = ()
) -> dict[str, Any]:
    """`table` as a dict, or a ValueError naming `where` when it is not a table, holds a key
    outside `allowed` or lacks one of `required`."""
    if not isinstance(table, Mapping):
        raise ValueError(f"{where} must be a table, got {type(table).__name__}")
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    missing = [k for k in required if k not in table]
    if missing:
        raise ValueError(f"{where}: missing key(s) {missing}")
    return dict(table)


def dataclass_fields(cls: type) -> list[str]:
    """The field names of a dataclass: the keys its table may hold."""
    return [f.name for f in dataclasses.fields(cls)]


def _check_types(cls: type, table: Mapping[str, Any], where: str) -> None:
    """Numbers where numbers belong, before any arithmetic sees a string."""
    for f in dataclasses.fields(cls):
        if f.name not in table:
            continue
        value, kind = table[f.name], str(f.type)
        if kind.startswith("float") and (
            isinstance(value, bool) or not isinstance(value, int | float)
        ):
            raise ValueError(f"{where}: {f.name} = {value!r} is not allowed: it must be a number")
        if kind.startswith("float") and isinstance(value, int) and abs(value) > _FLOAT_MAX:
            # TOML integers are unbounded in tomllib: math.isfinite would raise OverflowError
            raise ValueError(
                f"{where}: {f.name} = {huge(value)} is not allowed: it is too large for a float"
            )
        if kind == "bool" and not isinstance(value, bool):
            raise ValueError(
                f"{where}: {f.name} = {value!r} is not allowed: it must be true or false"
            )
        if kind == "str" and not isinstance(value, str):
            raise ValueError(f"{where}: {f.name} = {value!r} is not allowed: it must be a string")


def build_dataclass(cls: type, table: Mapping[str, Any], where: str) -> Any:
    """`cls(**table)` after the types are checked against its fields; a ValueError from the
    constructor's own checks is prefixed with `where`."""
    _check_types(cls, table, where)
    try:
        return cls(**table)
    except TypeError as err:  # a wrong type reaching a constructor
        raise ValueError(f"{where}: {err}") from None
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None


def pop_choice(where: str, table: Any, key: str, allowed: tuple[str, ...]) -> str:
    """Pop `key` from `table` (a dict; anything else is left to the caller's own check) and
    return it, or the first of `allowed` where it is absent; a ValueError names
    `where`.`key`, the value and `allowed` otherwise."""
    if not isinstance(table, dict) or key not in table:
        return allowed[0]
    value = table.pop(key)
    if value not in allowed:
        raise ValueError(f"{where}.{key} = {value!r} is not allowed: one of {allowed}")
    return value
