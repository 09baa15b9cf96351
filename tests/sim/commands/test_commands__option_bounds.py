"""Every numeric option of every command at its bounds, beyond them, subnormal, ±inf and NaN (issue 24.6).

The cases are made from the parser itself: each option or argument whose type carries
``.bounds`` (every numeric type of ``sim.commands.common`` does) is tried at each end (taken),
just past it, at ±5e-324, ±inf and NaN (refused in one line, exit 2, where outside the range;
a bare ``int`` or ``float`` type is itself a failure). Only parsing runs, so nothing slow; a
handful of cheap commands then run at the accepted extremes to show those are correct runs.
"""

import argparse
import contextlib
import io
import math

import pytest
from command_helpers import race_policy, run, small_policy

from sim.commands.main import build_parser

PARSER = build_parser()


def _actions(parser, path=()):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _actions(sub, (*path, name))
        elif action.type is not None:
            yield path, parser, action


NUMERIC = [(path, parser, a) for path, parser, a in _actions(PARSER) if hasattr(a.type, "bounds")]


def _spell(action, value) -> str:
    spell = getattr(action.type, "spell", None)
    if spell is not None:
        return spell(value)
    return str(int(value)) if isinstance(value, int) else repr(value)


def _argv(path, parser, action, text):
    """A command line giving ``text`` to ``action`` (required positionals and options filled with a name)."""
    argv = [*path]
    for other in parser._actions:
        if other.option_strings and other.required and other is not action:
            value = sorted(other.choices)[0] if other.choices else "p.json"
            argv.append(f"{other.option_strings[-1]}={value}")
            continue
        if other.option_strings or other is action or isinstance(other, argparse._SubParsersAction):
            if other is action and not other.option_strings:
                argv.append(text)
            continue
        if other.nargs in (None, "+"):
            argv.append("p.json")
    if action.option_strings and action.nargs is None:
        argv.append(f"{action.option_strings[-1]}={text}")  # "=": "-inf" is a value, not an option
    elif action.option_strings:
        argv += [action.option_strings[-1], *[text] * (action.nargs if isinstance(action.nargs, int) else 1)]
    return argv


def _parse(argv):
    """(exit status, stderr) of parsing ``argv``: 0 when the parser took it."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            PARSER.parse_args(argv)
        except SystemExit as stop:
            return stop.code, err.getvalue()
    return 0, err.getvalue()


def _cases(action):
    """(value, expected) pairs: "take", "refuse" or "either" (in range, but refused by a rule of its own)."""
    b, integer = action.type.bounds, "integer" in action.type.__name__
    lo = b.get("ge", b.get("gt"))
    hi = b.get("le", b.get("lt"))
    step_up = (lambda x: x + 1) if integer else (lambda x: math.nextafter(x, math.inf))
    step_down = (lambda x: x - 1) if integer else (lambda x: math.nextafter(x, -math.inf))
    cases = [(lo if "ge" in b else step_up(lo), "take"), (hi if "le" in b else step_down(hi), "take"),
             (step_down(lo) if "ge" in b else lo, "refuse"), (step_up(hi) if "le" in b else hi, "refuse"),
             (math.inf, "refuse"), (-math.inf, "refuse"), (math.nan, "refuse")]
    for tiny in (5e-324, -5e-324):
        inside = (tiny > lo if "gt" in b else tiny >= lo) and (tiny < hi if "lt" in b else tiny <= hi)
        cases.append((tiny, "either" if inside and not integer else "refuse"))
    return cases


def _ids():
    return [f"{' '.join(p)} {a.option_strings[-1] if a.option_strings else a.dest}" for p, _, a in NUMERIC]


def test_option_bounds__every_numeric_option_is_bounded():
    """No bare int/float type anywhere; every bounded type has two finite ends."""
    bare = [f"{' '.join(p)} {a.dest}" for p, _, a in _actions(PARSER) if a.type in (int, float)]
    assert bare == []
    for path, _, action in NUMERIC:
        b = action.type.bounds
        ends = [b.get("ge", b.get("gt")), b.get("le", b.get("lt"))]
        assert all(e is not None and math.isfinite(e) for e in ends), (path, action.dest, b)
    assert len(NUMERIC) >= 130  # the whole command tree was walked


@pytest.mark.parametrize(("path", "parser", "action"), NUMERIC, ids=_ids())
def test_option_bounds__at_beyond_subnormal_inf_nan(path, parser, action):
    for value, expected in _cases(action):
        status, err = _parse(_argv(path, parser, action, _spell(action, value)))
        if expected == "take" or expected == "either" and status == 0:
            assert status == 0 and err == "", (value, err)
        else:
            assert status == 2, (value, status)
            assert err.count("\n") == 1 and "Traceback" not in err and "error:" in err, (value, err)


def test_option_bounds__the_issues_cases_are_one_line(capsys):
    """The values of issue 24 that gave tracebacks, each refused before anything runs."""
    for argv, words in [(["race", "learn", "--grip", "2e6"], "--grip: must be a number in (0, 1000000]"),
                        (["race", "robustness", "p.json", "--grips", "0.5,1e7"], "--grips: must be a number"),
                        (["race", "learn", "--speed", "5e-324"], "--speed: must be a number in [0.01, 100]"),
                        (["race", "learn", "--speed", "1e-310"], "--speed: must be a number in [0.01, 100]"),
                        (["race", "learn", "--speed", "1e-200"], "--speed: must be a number in [0.01, 100]"),
                        (["caravan", "learn", "--speed", "1e-320"], "|speed| must be ≥ 0.01 m/s"),
                        (["caravan", "learn", "--speed", "-1e-200"], "|speed| must be ≥ 0.01 m/s"),
                        (["caravan", "learn", "--grip", "1e300"], "--grip: must be a number in")]:
        assert run(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and words in err, err


def test_option_bounds__a_rig_file_slower_than_the_bound_is_one_line(tmp_path, capsys):
    """The same bound holds for the file key (one place): a rig of 1e-320 m/s is refused, not solved."""
    from command_helpers import copy_with

    rig = copy_with(tmp_path, "rigs/thesis_caravan.toml", "speed", "-1e-320")
    assert run(["caravan", "learn", "--rig", str(rig), "--epochs", "1", "--episodes", "1", "--no-films",
                "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "speed: |speed| must be ≥ 0.01 m/s" in err, err


def test_option_bounds__accepted_extremes_are_correct_runs(tmp_path, capsys):
    """A handful of cheap commands at the accepted extremes (subnormal where taken, the ends): exit 0."""
    race = race_policy(tmp_path / "race.json", 0.5, 1.0)
    small = small_policy(tmp_path)
    runs = [
        ["race", "handcrafted", "--grip", "5e-324"],
        ["race", "handcrafted", "--grip", "1e6"],
        ["race", "validate", str(race), "--speed", "0.01", "--no-films"],
        ["race", "learn", "--episodes", "2", "--stop-p21", "5e-324", "--no-films"],
        ["bandit", "compare", "--epochs", "2", "--plays", "20", "--window", "5", "--epsilon", "5e-324",
         "--alpha", "5e-324", "--pursuit-beta", "5e-324", "--rc-alpha", "5e-324", "--tolerance", "5e-324",
         "--tau", "1e-6",
         "--rc-beta", "1e6", "--rc-tau", "1e-6", "--ucb-c", "1e6"],
        ["bandit", "stop", "--means", "5e-324", "-1e6", "--sds", "1e-6", "1e6", "--delta", "1e-15",
         "--epochs", "3", "--horizon", "50"],
        ["policy", "decide", str(small), "5e-324", "-1e9"],
        ["tabular", "self-transition", "--delta-alpha", "5e-324", "-180", "180", "--dt", "1e-6",
         "--speed", "1e6",
         "--width", "1e-6"],
    ]
    for argv in runs:
        out = tmp_path / f"o{runs.index(argv)}"
        assert run([*argv, "--out", str(out)] if argv[0] not in ("policy", "tabular") else argv) == 0, argv
        err = capsys.readouterr().err
        assert "Traceback" not in err and "error" not in err, (argv, err)
