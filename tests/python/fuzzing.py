"""Shared pieces of the property-based fuzz tests (test_fuzz.py, test_fuzz_surfaces.py): the
settings, value strategies of good and bad input, and the oracle helpers. The property: bad input
raises a ValueError naming one of its bad fields; good input is accepted."""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from typing import Any

import numpy as np
from hypothesis import HealthCheck, event, settings
from hypothesis import strategies as st


def fuzz_settings(examples: dict[str, int]) -> Callable[[str], settings]:
    """``fuzz(name)``: the settings of test `name`, with examples[name] examples."""

    def fuzz(name: str) -> settings:
        # derandomize + no database: CI sees the same examples every run
        return settings(
            max_examples=examples[name],
            deadline=None,
            derandomize=True,
            database=None,
            suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
        )

    return fuzz


HUGE_INT = st.integers(min_value=10**309, max_value=10**400)  # beyond the float range
any_float = st.floats(allow_nan=True, allow_infinity=True)
junk = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=4),
    st.lists(st.floats(), max_size=2),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=1),
    st.builds(object),
    HUGE_INT,
)


def is_real(x: Any) -> bool:
    """A real number that fits a float (bools are not numbers here)."""
    if isinstance(x, bool | np.bool_) or not isinstance(x, numbers.Real):
        return False
    try:
        float(x)
    except OverflowError:
        return False
    return True


def finite(x: Any) -> bool:
    return is_real(x) and math.isfinite(float(x))


def positive(x: Any) -> bool:
    return finite(x) and float(x) > 0


def check_refusal(err: BaseException, bad: dict[str, tuple[str, ...]]) -> None:
    """A ValueError whose message names one of the bad fields (each with its accepted words)."""
    assert isinstance(err, ValueError), f"{type(err).__name__}: {err}"
    msg = str(err)
    words = [w for ws in bad.values() for w in ws]
    assert any(w in msg for w in words), f"{msg!r} names none of {sorted(bad)}"


def expect(build: Callable[[], Any], bad: dict[str, tuple[str, ...]]) -> Any:
    """Run `build`: it must succeed when nothing is bad, else fail naming a bad field."""
    try:
        made = build()
    except ValueError as err:
        assert bad, f"good input refused: {err}"
        check_refusal(err, bad)
        event("refused")
        return None
    assert not bad, f"bad {sorted(bad)} accepted: {made!r:.300}"
    event("accepted")
    return made


# a value of every TOML type, good and bad
toml_values = st.one_of(
    any_float,
    st.integers(-10, 10),
    st.integers(-(2**63), 2**63),
    HUGE_INT,
    st.booleans(),
    st.text(max_size=5),
    st.lists(st.integers(), max_size=2),
    st.dictionaries(st.sampled_from(["a", "pb_ten"]), st.integers(), max_size=1),
    st.datetimes(),
    st.floats(1e-4, 1e-2),
    st.floats(0.1, 0.4),
)


@st.composite
def some_broken(
    draw: st.DrawFn, spec: dict[str, tuple[st.SearchStrategy, st.SearchStrategy]]
) -> dict[str, Any]:
    """Field values: good ones, except 0–3 fields drawn from their wild strategy (which may
    still give a good value: the oracle decides)."""
    wild = draw(st.sets(st.sampled_from(sorted(spec)), max_size=3))
    return {k: draw(bad if k in wild else good) for k, (good, bad) in spec.items()}


def wild_number(lo: float, hi: float) -> st.SearchStrategy[Any]:
    return st.one_of(st.sampled_from([0.0, -0.0, -lo, lo, hi, 2 * hi]), any_float, junk)


def leaves(tree: Any, path: tuple = ()) -> list[tuple]:
    """Every path into a TOML tree: tables, arrays and values."""
    out = [path] if path else []
    if isinstance(tree, dict):
        for k, v in tree.items():
            out += leaves(v, (*path, k))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            out += leaves(v, (*path, i))
    return out


def numbers_in(tree: Any) -> list[float]:
    if isinstance(tree, dict):
        return [x for v in tree.values() for x in numbers_in(v)]
    if isinstance(tree, list):
        return [x for v in tree for x in numbers_in(v)]
    return [float(tree)] if is_real(tree) else []


def mutate(
    tree: Any, data: st.DataObject, values: st.SearchStrategy, new_keys: list[str]
) -> list[tuple[str, tuple, str | None]]:
    """1–3 random edits of a TOML tree, in place: scale a float (a nearby, often good value),
    set a value drawn from `values`, drop a key or array item, or add a key from `new_keys` to a
    table. Returns (edit, the path drawn, the key added or None) per edit."""
    edits: list[tuple[str, tuple, str | None]] = []
    for _ in range(data.draw(st.integers(1, 3))):
        paths = leaves(tree)
        if not paths:
            break
        path = data.draw(st.sampled_from(paths))
        parent = tree
        for p in path[:-1]:
            parent = parent[p]
        what = data.draw(st.sampled_from(["scale", "set", "set", "drop", "add"]))
        added = None
        if what == "scale" and type(parent[path[-1]]) is float:
            parent[path[-1]] *= data.draw(st.floats(0.5, 2.0))
        elif what == "add" and isinstance(parent, dict):
            added = data.draw(st.sampled_from(new_keys))
            parent[added] = 1.0
        elif what == "drop":
            del parent[path[-1]]
        else:
            what = "set"
            parent[path[-1]] = data.draw(values)
        edits.append((what, path, added))
    return edits
