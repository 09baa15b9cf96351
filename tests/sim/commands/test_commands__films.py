"""``--films mp4,gif|none`` and ``--no-films``: one option for every command that writes films (issue 15)."""

import argparse

import pytest

from sim.commands.common import Parser, add_film_options, film_formats
from sim.commands.main import build_parser

FILM_COMMANDS = [("caravan", "learn"), ("caravan", "validate"), ("caravan", "robustness"),
                 ("race", "learn"), ("race", "validate"), ("race", "robustness")]


@pytest.mark.parametrize(("text", "formats"), [("mp4,gif", ("mp4", "gif")), ("gif,mp4", ("mp4", "gif")),
                                               ("MP4", ("mp4",)), ("gif", ("gif",)), ("none", ())])
def test_films__takes_formats_in_one_order(text, formats):
    assert film_formats(text) == formats


@pytest.mark.parametrize("text", ["", "avi", "mp4,", "mp4,none", " , "])
def test_films__refuses_anything_else(text):
    with pytest.raises(argparse.ArgumentTypeError, match="expected mp4, gif, mp4,gif or none"):
        film_formats(text)


def _subparser(group: str, name: str) -> argparse.ArgumentParser:
    root = build_parser()
    sub = next(a for a in root._actions if isinstance(a, argparse._SubParsersAction))
    inner = next(a for a in sub.choices[group]._actions if isinstance(a, argparse._SubParsersAction))
    return inner.choices[name]


@pytest.mark.parametrize(("group", "name"), FILM_COMMANDS)
def test_films__every_film_command_takes_both_spellings(group, name):
    p = _subparser(group, name)
    flags = {f for a in p._actions for f in a.option_strings}
    assert {"--films", "--no-films"} <= flags
    dests = {a.dest for a in p._actions if {"--films", "--no-films"} & set(a.option_strings)}
    assert dests == {"films"}


def test_films__no_films_is_films_none_and_the_two_exclude_each_other(capsys):
    p = Parser(prog="x")
    add_film_options(p, default=("mp4",))
    assert p.parse_args([]).films == ("mp4",)
    assert p.parse_args(["--no-films"]).films == () == p.parse_args(["--films", "none"]).films
    assert p.parse_args(["--video", "gif"]).films == ("gif",)  # the race's older spelling
    with pytest.raises(SystemExit) as stop:
        p.parse_args(["--films", "mp4", "--no-films"])
    assert stop.value.code == 2
    with pytest.raises(SystemExit) as stop:
        p.parse_args(["--films", "webm"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "--films: expected mp4, gif, mp4,gif or none, got 'webm'" in err
