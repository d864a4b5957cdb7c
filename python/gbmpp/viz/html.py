"""report.html: a test's report as one self-contained page (no file or network beside it):
the key figures, the report figure as an embedded PNG, every summary value with its unit, the
run record. A small script marks the page once its images have decoded (data-images on
<body>: "loaded" or "broken"), which a headless browser can read back."""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from gbmpp.viz.report import report_figure
from gbmpp.viz.report_layout import Result

STYLE = """
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; margin-bottom: 1em; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; font-size: 0.9em; }
td.value { font-family: monospace; }
img { max-width: 100%; }
"""
CHECK = """
window.addEventListener("load", () => {
  const ok = Array.from(document.images).every((i) => i.complete && i.naturalWidth > 0);
  document.body.dataset.images = ok ? "loaded" : "broken";
});
"""
# (summary key, label, scale, display unit) of the key-figures table
KEY_FIGURES = (
    ("peak_stress_pa", "peak stress σc (Brazilian: at the split)", 1e-6, "MPa"),
    ("youngs_modulus_pa", "Young's modulus E", 1e-9, "GPa"),
    ("poisson_ratio", "Poisson's ratio ν", 1.0, ""),
    ("crack_initiation_pa", "crack initiation σci", 1e-6, "MPa"),
    ("crack_damage_pa", "crack damage σcd", 1e-6, "MPa"),
    ("tensile_strength_pa", "tensile strength (BTS)", 1e-6, "MPa"),
    ("confinement_pa", "confinement σ3", 1e-6, "MPa"),
    ("cracks", "cracks", 1.0, ""),
    ("heterogeneity_index", "heterogeneity index H", 1.0, ""),
    ("steps", "steps", 1.0, ""),
)


# the protocol arguments that carry a unit (docs/vocabulary.md, protocol_arguments)
PROTOCOL_UNITS = {"strain_rate": "1/s", "confinement": "Pa", "servo_vmax": "m/s"}


def summary_unit(path: str) -> str:
    """The unit of the summary value at dotted `path` (docs/vocabulary.md's names: a key ending
    _pa is in Pa, _m in m, _n in N, _s in s, _per_s in 1/s; a thresholds entry in Pa unless it is
    ν or a sample index; a protocol argument as PROTOCOL_UNITS); "–" for a pure number, a count
    or a text."""
    head, _, leaf = path.rpartition(".")
    name = leaf or path
    if head == "protocol_arguments":
        return PROTOCOL_UNITS.get(name, "–")
    if head == "thresholds":
        return "–" if name.startswith("nu") or name.endswith("_index") else "Pa"
    for suffix, unit in (("_per_s", "1/s"), ("_pa", "Pa"), ("_m", "m"), ("_n", "N"), ("_s", "s")):
        if name.endswith(suffix):
            return unit
    return "–"


def format_value(value: Any) -> str:
    """A summary value as the page shows it: numbers to 6 significant digits (a missing one,
    null or NaN, as "–"), a list joined by commas, text as it is."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list | tuple):
        return ", ".join(format_value(v) for v in value)
    return str(value)


def flatten(table: dict[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """Every leaf of a nested summary as (dotted path, value), in the summary's order."""
    for key, value in table.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from flatten(value, path + ".")
        else:
            yield path, value


def _rows(pairs: Sequence[tuple[str, ...]]) -> str:
    """Table rows of text cells (escaped); the second cell of each is a value."""
    out = []
    for cells in pairs:
        tds = "".join(
            f'<td class="value">{html.escape(c)}</td>' if k == 1 else f"<td>{html.escape(c)}</td>"
            for k, c in enumerate(cells)
        )
        out.append(f"<tr>{tds}</tr>")
    return "\n".join(out)


def report_html(res: Result, png: bytes | None = None) -> str:
    """The page of `res`. png: the report figure (report_figure at 100 dpi when not given)."""
    s = res.summary
    if png is None:
        buf = io.BytesIO()
        report_figure(res).savefig(buf, format="png", dpi=100)
        png = buf.getvalue()
    title = f"gbmpp {s.get('test')}: {s.get('rock')}, seed {s.get('seed')}"
    key = [
        (label, format_value(s[k] * scale if scale != 1.0 else s[k]), unit)  # counts stay ints
        for k, label, scale, unit in KEY_FIGURES
        if isinstance(s.get(k), int | float) and format_value(s[k]) != "–"
    ]
    run = dict(s.get("run") or {})
    main = {k: v for k, v in s.items() if k not in ("run", "rock_parameters")}
    every = [(p, format_value(v), summary_unit(p)) for p, v in flatten(main)]
    rock = [(p, format_value(v)) for p, v in flatten(dict(s.get("rock_parameters") or {}))]
    runs = [(p, format_value(v)) for p, v in flatten(run)]
    image = base64.b64encode(png).decode("ascii")
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{html.escape(title)}</title>
<style>{STYLE}</style>
</head>
<body>
<h1>{html.escape(title)}</h1>
<h2>Key figures</h2>
<table id="key-figures"><tr><th>quantity</th><th>value</th><th>unit</th></tr>
{_rows(key)}
</table>
<h2>Report</h2>
<img id="report-figure" alt="the test's report figure" src="data:image/png;base64,{image}">
<h2>Summary</h2>
<p>Every value of summary.json, SI units (docs/vocabulary.md names each key).</p>
<table id="summary"><tr><th>key</th><th>value</th><th>unit</th></tr>
{_rows(every)}
</table>
<details><summary>Rock parameters (the rock file's keys and units)</summary>
<table id="rock-parameters"><tr><th>key</th><th>value</th></tr>
{_rows(rock)}
</table>
</details>
<h2>Run</h2>
<table id="run"><tr><th>key</th><th>value</th></tr>
{_rows(runs)}
</table>
<script>{CHECK}</script>
</body>
</html>
"""


def write_report_html(res: Result, path: str | Path, png: bytes | None = None) -> Path:
    """Write report_html(res, png) to `path`."""
    path = Path(path)
    path.write_text(report_html(res, png), encoding="utf-8")
    return path
