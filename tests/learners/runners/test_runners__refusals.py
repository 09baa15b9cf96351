"""Bad policy files get the contract's one-line refusal in every language, as in Python; bad lines too."""

import json
import re
import shutil
import subprocess

import pytest
from runners_harness import LANGS, run

from learners.policy_runner import PolicyRunner


def _edit(change):
    def apply(doc):
        change(doc)
        return doc
    return apply


# (what, change to the race policy document): Python's message is the reference for each
CHANGES = [
    ("version", _edit(lambda d: d.update(version=2))),
    ("version string", _edit(lambda d: d.update(version="1"))),
    ("format", _edit(lambda d: d.update(format="other"))),
    ("no format", _edit(lambda d: d.pop("format"))),
    ("not an object", lambda d: [1, 2]),
    ("no grid", _edit(lambda d: d.pop("grid"))),
    ("no axes", _edit(lambda d: d["grid"].pop("axes"))),
    ("no edges", _edit(lambda d: d["grid"]["axes"][1].pop("edges"))),
    ("no actions", _edit(lambda d: d.pop("actions"))),
    ("no values", _edit(lambda d: d["actions"].pop("values"))),
    ("no q", _edit(lambda d: d.pop("q"))),
    ("q row missing", _edit(lambda d: d["q"].pop())),
    ("q row too long", _edit(lambda d: d["q"][3].append(0.0))),
    ("no actions values", _edit(lambda d: d["actions"].update(values=[]))),
    ("axis missing", _edit(lambda d: d["grid"]["axes"].pop())),
    ("bad edge string", _edit(lambda d: d["grid"]["axes"][0]["edges"].__setitem__(0, "abc"))),
]


def _python_message(path):
    with pytest.raises(ValueError) as info:
        PolicyRunner(path)
    return str(info.value)


@pytest.mark.parametrize("lang", LANGS)
def test_runners__refuse_bad_policy_files_as_python_does(lang, policies, exported, tmp_path):
    folder = exported(lang)
    doc = json.loads(policies["race"].read_text())
    for what, change in CHANGES:
        path = tmp_path / f"{what.replace(' ', '_')}.json"
        path.write_text(json.dumps(change(json.loads(json.dumps(doc)))))
        want = _python_message(path)
        got = run(folder, "0.1 0.2\n", policy=path)
        assert (got.returncode, got.stderr, got.stdout) == (2, want + "\n", ""), what


@pytest.mark.parametrize("lang", LANGS)
def test_runners__refuse_wrong_types_and_bad_json_in_the_contracts_words(lang, policies, exported, tmp_path):
    folder = exported(lang)
    doc = json.loads(policies["race"].read_text())
    doc["grid"] = [1, 2]
    path = tmp_path / "types.json"
    path.write_text(json.dumps(doc))
    assert _python_message(path) == f"{path}: grid: not an object"
    got = run(folder, "", policy=path)
    assert (got.returncode, got.stderr) == (2, f"{path}: grid: not an object\n")
    text = policies["race"].read_text()
    for bad in ("{not json", "", re.sub(r"(\[\s*)0\.0,", r"\1NaN,", text, count=1), text[:-10]):
        path.write_text(bad)
        assert _python_message(path) == f"{path}: not valid JSON"
        got = run(folder, "", policy=path)
        assert (got.returncode, got.stderr, got.stdout) == (2, f"{path}: not valid JSON\n", ""), bad[:20]
    got = run(folder, "", policy=tmp_path / "missing.json")
    assert got.returncode == 2 and got.stderr == f"{tmp_path / 'missing.json'}: cannot read the policy file\n"


@pytest.mark.parametrize("lang", LANGS)
def test_runners__bad_input_lines_stop_with_one_message(lang, exported):
    folder = exported(lang)
    got = run(folder, "0.05 -0.9\n0.1 abc\n0.2 0.2\n")
    assert (got.returncode, got.stdout, got.stderr) == (2, "-20.0\n", "line 2: not a number: 'abc'\n")
    got = run(folder, "0.05 -0.9\n\t0.3  0.2 \r\n0.1\n")
    want = (2, "-20.0\n20.0\n", "line 3: expected 2 numbers, got 1\n")
    assert (got.returncode, got.stdout, got.stderr) == want
    for token in ("1e", "--1", "0x10", "1_0", ".", "1,5", "１０"):
        got = run(folder, f"0.1 {token}\n")
        assert (got.returncode, got.stderr) == (2, f"line 1: not a number: '{token}'\n"), token
    got = run(folder, "0.1 \x1b[31mx\x7f\u009b\n")  # a terminal sees no raw control character
    assert (got.returncode, got.stderr) == (2, "line 1: not a number: '\\x1b[31mx\\x7f\\x9b'\n")


@pytest.mark.parametrize("lang", LANGS)
def test_runners__run_says_which_toolchain_is_missing(lang, exported, tmp_path):
    folder = exported(lang)
    bin_ = tmp_path / "bin"  # a PATH with the shell's tools and no compiler, runtime or Godot
    bin_.mkdir()
    for tool in ("sh", "dirname", "cat", "mktemp", "rm"):
        (bin_ / tool).symlink_to(shutil.which(tool))
    got = subprocess.run([str(folder / "run")], input="0.1 0.2\n", capture_output=True, text=True, timeout=60,
                         env={"PATH": str(bin_)}, check=False)
    assert got.returncode == 127 and got.stdout == "", got.stderr
    assert got.stderr.startswith("run: needs ") and "apt-get install" in got.stderr
    assert got.stderr.count("\n") == 1
