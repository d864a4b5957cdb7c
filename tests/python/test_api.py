"""The public surface, recorded in tests/data/api.json: what ``gbmpp`` exports (with every
signature), the CLI's commands, flags, defaults and exit codes, and the keys of every test's
summary, history and crack log. A change to any of them fails here until it is meant: then run
pytest --update-golden and commit the new api.json with the change that explains it.

Members added to an exported class or module are allowed (the recorded ones must stay as they
are); everything else must match exactly.
"""

from __future__ import annotations

import argparse
import enum
import inspect
import json
import warnings
from pathlib import Path
from typing import Any

import pytest
from conftest import small_rock
from golden import GOLDEN_DIR

import gbmpp
from gbmpp import cli

API_FILE = GOLDEN_DIR.parent / "api.json"


def _signature(obj: Any) -> str:
    try:
        return str(inspect.signature(obj))
    except (TypeError, ValueError):  # a pybind11 builtin without a text signature
        return "(...)"


def _members(cls: type) -> dict[str, Any]:
    if issubclass(cls, enum.Enum):  # the codes, not the int methods an IntEnum inherits
        return {m.name: int(m.value) for m in cls}
    out = {}
    for name, value in inspect.getmembers(cls):
        if name.startswith("_"):
            continue
        if isinstance(inspect.getattr_static(cls, name), property):
            out[name] = "property"
        elif callable(value):
            out[name] = _signature(value)
        else:
            out[name] = "attribute"
    return out


def exports() -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in sorted(gbmpp.__all__):
        obj = getattr(gbmpp, name)
        if inspect.isclass(obj):
            out[name] = {"class": _members(obj)}
        elif inspect.ismodule(obj):
            out[name] = {
                "module": sorted(
                    k
                    for k, v in vars(obj).items()
                    if not k.startswith("_")
                    and callable(v)
                    and getattr(v, "__module__", "").startswith(obj.__name__)
                )
            }
        elif callable(obj):
            out[name] = {"function": _signature(obj)}
        else:
            out[name] = {"value": repr(obj)}
    return out


def _flags(parser: argparse.ArgumentParser) -> dict[str, Any]:
    out = {}
    for action in parser._actions:  # argparse has no public walk of its actions
        if isinstance(action, argparse._SubParsersAction | argparse._HelpAction):
            continue
        name = "/".join(action.option_strings) or action.dest
        out[name] = {
            "default": repr(action.default),
            "required": bool(action.required),
            "choices": sorted(action.choices) if action.choices else None,
            "nargs": repr(action.nargs),
        }
    return out


def commands() -> dict[str, Any]:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {"gbmpp": _flags(parser)} | {name: _flags(p) for name, p in sorted(sub.choices.items())}


def exit_codes(tmp: Path) -> dict[str, int]:
    def code(*argv: str) -> int:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                return cli.main(list(argv))
            except SystemExit as done:  # argparse: --version, --help and usage errors
                return int(done.code or 0)

    missing = str(tmp / "nothing-here")
    return {
        "--version": code("--version"),
        "(no command)": code(),
        "ucs --width -1": code("ucs", "--width", "-1"),
        "ucs --rock unknown": code("ucs", "--rock", "no-such-rock", "--out", missing),
        "report (no results)": code("report", missing),
        "resume (no checkpoint)": code("resume", missing),
        "sweep (no file)": code("sweep", str(tmp / "missing.toml"), "--out", missing),
    }


def _key_paths(d: dict[str, Any], prefix: str = "") -> list[str]:
    out = []
    for k, v in d.items():
        out.append(prefix + k)
        if isinstance(v, dict):
            out += _key_paths(v, f"{prefix}{k}.")
    return sorted(out)


def outputs(tmp: Path) -> dict[str, Any]:
    """Run each test briefly on a small specimen; the keys of what it returns and writes."""
    rect = gbmpp.load_specimen(GOLDEN_DIR / "gbm_specimen_0.1.0.h5", threads=1)
    disc = gbmpp.make_specimen(small_rock(), shape="disc", diameter=0.02, seed=4, threads=1)
    runs = {
        "ucs": lambda: gbmpp.ucs(rect, strain_rate=20.0, ramp_steps=200),
        "brazilian": lambda: gbmpp.brazilian(disc, strain_rate=5.0, ramp_steps=200),
        "biaxial": lambda: gbmpp.biaxial(
            gbmpp.load_specimen(GOLDEN_DIR / "gbm_specimen_0.1.0.h5", threads=1),
            5e6,
            strain_rate=20.0,
            ramp_steps=200,
        ),
    }
    out = {}
    for test, run in runs.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = run()
        folder = res.save(tmp / test)
        out[test] = {
            "summary": _key_paths(res.summary),
            "history": sorted(res.history),
            "cracks": sorted(res.cracks),
            "files": sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()),
        }
    out["specimen"] = _key_paths(rect.summary())
    return out


@pytest.fixture(scope="module")
def recorded(request) -> dict[str, Any]:
    if request.config.getoption("--update-golden"):
        return {}
    if not API_FILE.exists():
        pytest.fail(f"{API_FILE} is missing: run pytest --update-golden once")
    return json.loads(API_FILE.read_text())


def _check(section: str, actual: Any, recorded: dict[str, Any], request) -> None:
    if request.config.getoption("--update-golden"):
        data = json.loads(API_FILE.read_text()) if API_FILE.exists() else {}
        data[section] = actual
        API_FILE.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
        pytest.fail(f"{API_FILE.name} [{section}] rewritten (--update-golden): review it")
    assert section in recorded, f"api.json has no [{section}]: run pytest --update-golden"
    want = recorded[section]
    if section == "exports":  # members may be added; nothing recorded may change
        assert sorted(actual) == sorted(want), "gbmpp.__all__ changed"
        for name, entry in want.items():
            if "module" in entry:
                lost = set(entry["module"]) - set(actual[name]["module"])
                assert not lost, f"gbmpp.{name} lost {sorted(lost)}"
            elif "class" in entry:
                have = actual[name]["class"]
                for member, sig in entry["class"].items():
                    assert have.get(member) == sig, (
                        f"gbmpp.{name}.{member}: {sig} became {have.get(member)}"
                    )
            else:
                assert actual[name] == entry, f"gbmpp.{name} changed"
    else:
        assert actual == want


def test_exports(recorded, request):
    _check("exports", json.loads(json.dumps(exports())), recorded, request)


def test_cli_commands_and_flags(recorded, request):
    _check("cli", commands(), recorded, request)


def test_cli_exit_codes(recorded, request, tmp_path):
    _check("exit_codes", exit_codes(tmp_path), recorded, request)


def test_output_keys(recorded, request, tmp_path):
    _check("outputs", outputs(tmp_path), recorded, request)
