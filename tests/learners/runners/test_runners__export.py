"""``steer policy export``: a folder with the runner, the policy, an example and ``run``, end to end."""

import contextlib
import json
import os

import pytest
from runners_harness import DATA, LANGS, require, run

from learners.errors import InputError
from learners.runners import LANGUAGES
from learners.runners.export import GUIDE_FILES, export
from sim.commands.main import main

STATES = ["0.05 -0.9", "0.25 0.64", "0.0 0.0", "0.5 1.0", "0.30000000000000004 -0.19999999999999996",
          "-0.3 2.5", "0.1 0.6000000000000001"]


def _decide(capsys, path, state, *options):
    assert main(["policy", "decide", str(path), *state.split(), *options]) == 0
    return float(capsys.readouterr().out.rsplit("→", 1)[1].split()[0])


@pytest.mark.parametrize("lang", LANGS)
def test_runners__export_command_end_to_end(lang, tmp_path, capsys):
    require(lang)
    path, out = DATA / "race_policy.json", tmp_path / "out"
    assert main(["policy", "export", str(path), "--lang", lang, "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    _, files, example = LANGUAGES[lang]
    for name in (*files, example, *GUIDE_FILES, "policy.json", "README.md", "run"):
        assert (out / name).is_file() and f"wrote {out / name}" in printed, name
    assert (out / "policy.json").read_bytes() == path.read_bytes()
    assert os.access(out / "run", os.X_OK)
    assert "in this order, whitespace-separated: d, v." in (out / "README.md").read_text(encoding="utf-8")
    assert run(out, (out / "states.txt").read_text().splitlines()).stdout.count("\n") == 24
    for options in ((), ("--expected",)):
        got = run(out, STATES, *options)
        assert got.returncode == 0 and got.stderr == "", got.stderr
        lines = got.stdout.splitlines()
        assert len(lines) == len(STATES)
        for state, line in zip(STATES, lines, strict=True):
            want = _decide(capsys, path, state, *options)  # printed with 6 digits
            assert float(line) == pytest.approx(want, rel=1e-5), (state, line)
            assert line == repr(float(line))


def test_runners__export_refuses_in_one_line(tmp_path, capsys):
    path = DATA / "race_policy.json"
    full = tmp_path / "full"
    full.mkdir()
    (full / "mine.txt").write_text("keep me")
    bad = tmp_path / "bad.json"
    doc = json.loads(path.read_text())
    doc.pop("counts")
    bad.write_text(json.dumps(doc))
    (tmp_path / "file").write_text("")
    for args, words in [((str(path), "--lang", "c", "-o", str(full)), "not empty"),
                        ((str(bad), "--lang", "js", "-o", str(tmp_path / "b")), "missing key 'counts'"),
                        ((str(tmp_path / "no.json"), "--lang", "cs", "-o", str(tmp_path / "c")),
                         "no such policy file"),
                        ((str(path), "--lang", "gd", "-o", str(tmp_path / "file" / "x")), "is a file")]:
        with pytest.raises(SystemExit) if "is a file" in words else contextlib.nullcontext():
            assert main(["policy", "export", *args]) == 2
        err = capsys.readouterr().err.strip()
        assert words in err and "\n" not in err and "Traceback" not in err, err
    assert (full / "mine.txt").read_text() == "keep me" and len(list(full.iterdir())) == 1
    assert not (tmp_path / "b").exists() and not (tmp_path / "c").exists()
    with pytest.raises(InputError, match="--lang: expected one of c, cs, gd, js"):
        export(path, "py", tmp_path / "d")
    with pytest.raises(SystemExit):
        main(["policy", "export", str(path), "--lang", "py"])
