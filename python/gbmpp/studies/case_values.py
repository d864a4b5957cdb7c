"""A parameter study's case values: [cases.set] replaces micro-parameters of the base rock,
[cases.scale] multiplies them (every mineral's by the same factor, so the contrast between the
minerals stays). Both are checked as a rock file is."""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from typing import Any

from gbmpp.rocks import Rock
from gbmpp.util.config import check_table
from gbmpp.util.validate import finite_positive

SCALARS: tuple[str, ...] = ("radius_min", "radius_ratio", "porosity", "isotropic_stress")
SCALARS += ("microcrack_fraction", "packing_stiffness", "specimen_relaxation")
TABLES = ("contact", "joint", "boundary_flat_joint", "bond")


def _targets(d: dict[str, Any], key: str, value: Any, where: str) -> list[dict[str, Any]]:
    """The rock dict's tables that `key` names: ``bond``, every mineral's grain link."""
    if not isinstance(value, Mapping):
        raise ValueError(f"{where}.{key} must be a table, got {type(value).__name__}")
    if key == "bond":
        return [m.get("bond", m.get("flat_joint")) for m in d["minerals"]]
    if key in d:
        return [d[key]]
    raise ValueError(f"{where}.{key}: this rock has no [{key}] to set values in")


def set_values(rock: Rock, table: Any, where: str) -> tuple[Rock, dict[str, Any]]:
    """The rock with the values of `table` (a case's [cases.set]) in place of its own, checked
    as a rock file is, and those values as labels ("joint.sj_ks": value). ``bond`` sets every
    mineral's grain link (parallel bond or flat joint); the other tables the rock's own."""
    table = check_table(table, [*SCALARS, *TABLES], where)
    d = rock.to_dict()
    labels: dict[str, Any] = {}
    for key, value in table.items():
        if key in SCALARS:
            d[key], labels[key] = value, value
            continue
        sub = dict(value) if isinstance(value, Mapping) else value  # checked by Rock.from_dict
        for t in _targets(d, key, sub, where):
            t.update(sub)
        labels |= {f"{key}.{k}": v for k, v in sub.items()}
    return Rock.from_dict(d, where), labels


def scale_values(rock: Rock, table: Any, where: str) -> tuple[Rock, dict[str, Any]]:
    """The rock with the named micro-parameters of `table` (a case's [cases.scale]) multiplied
    by its factors (finite, > 0), and the factors as labels ("scale.bond.pb_emod": 16). ``bond``
    scales every mineral's value, each its own; a field that is not a number is refused."""
    table = check_table(table, list(TABLES), where)
    d = rock.to_dict()
    labels: dict[str, Any] = {}
    for key, value in table.items():
        targets = _targets(d, key, value, where)
        for name, factor in value.items():
            factor = finite_positive(f"{where}.{key}.{name}", factor)
            for t in targets:
                old = t.get(name)
                if isinstance(old, bool) or not isinstance(old, numbers.Real):
                    raise ValueError(
                        f"{where}.{key}.{name}: the rock's [{key}] has no number {name} to "
                        f"scale (it holds {old!r})"
                    )
                if isinstance(old, numbers.Integral):  # a count (fj_nr): a product is no count
                    raise ValueError(
                        f"{where}.{key}.{name}: {name} = {old} is a whole number; give its "
                        "value in [cases.set] instead"
                    )
                t[name] = float(old) * factor
            labels[f"scale.{key}.{name}"] = factor
    return Rock.from_dict(d, where), labels
