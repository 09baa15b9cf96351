"""Golden outputs: digests of small seeded runs of every command group (same seed, same bytes).

A refactor keeps these digests. A change that is meant to alter output regenerates them with

    python tests/golden_outputs.py --update

and says in its commit which outputs changed and why. What is digested per case: every ``.md``,
``.json`` (except ``run.json``, which records host and versions), ``.csv``, ``.txt``, ``.html`` (the
run pages) and ``.gz``
(learning and validation records: every snapshot) file the run wrote (films and PNGs depend
on codec and matplotlib builds, so they are listed by name only), and the run's stdout, with
timings, the output folder's and the checkout's paths masked (in Markdown files, pages and
``verdict.json``, whose next commands name the output folder, too).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import re
import sys
import tempfile
from pathlib import Path

GOLDEN = Path(__file__).with_name("golden_outputs.json")
DIGESTED = {".md", ".json", ".csv", ".txt", ".gz", ".html"}


# name → argv (OUT is the case's output folder, TINY the tiny caravan experiment, POLICY_* and
# RECORD_* files an earlier case wrote). Cases run in order in one process.
CASES: list[tuple[str, list[str]]] = [
    ("bandit-compare", ["bandit", "compare", "--epochs", "20", "--plays", "200", "--window", "50",
                        "--seed", "3", "--out", "OUT"]),
    ("bandit-sweep", ["bandit", "sweep", "--epochs", "5", "--plays", "100", "--window", "20",
                      "--rules", "ucb,egreedy", "--seed", "3", "--out", "OUT"]),
    ("bandit-pmsmmpm", ["bandit", "pmsmmpm", "--means", "1", "0.5", "0", "--sds", "1", "1", "1",
                        "--seed", "3", "--out", "OUT"]),
    ("bandit-stop", ["bandit", "stop", "--table", "2.16.1", "--epochs", "4", "--horizon", "300",
                     "--seed", "3", "--out", "OUT"]),
    ("bandit-trace", ["bandit", "trace", "--means", "1", "0", "--sds", "1", "1", "--horizon", "100",
                      "--seed", "3", "--out", "OUT"]),
    ("bandit-kpath", ["bandit", "kpath", "--means", "1", "0", "--sds", "1", "1", "--horizon", "200",
                      "--epochs", "3", "--seed", "3", "--out", "OUT"]),
    ("tabular-self-transition", ["tabular", "self-transition", "--nd", "5", "--nv", "5"]),
    ("scenario-check", ["scenario", "check", "thesis", "hairpin", "chicane", "circuit", "oval", "s_bend",
                        "thesis_caravan", "race_thesis", "caravan_thesis", "caravan_demo"]),
    ("scenario-reference", ["scenario", "reference", "-o", "OUT/reference.md"]),
    ("caravan-learn", ["caravan", "learn", "--experiment", "TINY", "--no-films", "--seed", "5",
                       "--out", "OUT"]),
    ("caravan-learn-thesis", ["caravan", "learn", "--experiment", "TINY", "--protocol", "thesis",
                              "--no-films", "--seed", "5", "--out", "OUT"]),
    ("caravan-learn-films", ["caravan", "learn", "--experiment", "TINY", "--epochs", "1", "--seed", "9",
                             "--out", "OUT"]),
    ("caravan-learn-kinematic-ucb", ["caravan", "learn", "--experiment", "TINY", "--model", "kinematic",
                                     "--rule", "ucb", "--no-films", "--seed", "6", "--out", "OUT"]),
    ("caravan-validate", ["caravan", "validate", "POLICY_CARAVAN", "--experiment", "TINY", "--model",
                          "kinematic", "--no-films", "--seed", "5", "--out", "OUT"]),
    ("caravan-transfer", ["caravan", "transfer", "--experiment", "TINY", "--epochs", "1", "--seed", "5",
                          "--out", "OUT"]),
    ("race-learn", ["race", "learn", "thesis", "--episodes", "60", "--films", "none", "--seed", "7",
                    "--out", "OUT"]),
    ("race-learn-ucb-hairpin", ["race", "learn", "hairpin", "--rule", "ucb", "--episodes", "30",
                                "--films", "none", "--seed", "8", "--out", "OUT"]),
    ("race-learn-validated", ["race", "learn", "hairpin_chicane", "--rule", "ucb", "--budget", "40",
                              "--films", "none", "--seed", "8", "--out", "OUT"]),
    ("race-validate", ["race", "validate", "POLICY_RACE", "s_bend", "--films", "none", "--seed", "7",
                       "--out", "OUT"]),
    ("race-handcrafted", ["race", "handcrafted", "chicane", "--seed", "7", "--out", "OUT"]),
    ("policy-show", ["policy", "show", "POLICY_RACE"]),
    ("policy-decide", ["policy", "decide", "POLICY_CARAVAN", "0.01", "-0.02"]),
    ("policy-decide-expected", ["policy", "decide", "--expected", "POLICY_RACE", "0.1", "0.3"]),
    ("render", ["render", "RECORD_RACE", "--max-frames", "3", "--size", "64x48", "-o", "OUT/x.gif"]),
    ("reproduce-quick", ["reproduce", "--quick", "--only", "5.5", "--seed", "4", "--out", "OUT"]),
]

_SECONDS_CELL = re.compile(r"\| [\d.]+ \|$", re.M)  # the time [s] column of REPRODUCTION.md's summary
_TIMING = re.compile(r"\d+(?:\.\d+)?\s?(?:s|ms|µs|min)\b|\d+:\d\d(?::\d\d)?|\d+(?:\.\d+)?\s?it/s")


def _argv(argv: list[str], out: Path, tiny: Path, policies: dict[str, Path]) -> list[str]:
    subst = {"TINY": str(tiny), **{k: str(v) for k, v in policies.items()}}
    return [subst.get(a, a.replace("OUT", str(out))) for a in argv]


REPO = Path(__file__).resolve().parents[1]  # shipped scenario paths appear in outputs


def _mask(text: str, root: Path) -> str:
    text = text.replace(str(root), "<root>").replace(str(REPO), "<repo>")
    return _TIMING.sub("<t>", text)


def _file_digest(path: Path, root: Path) -> str:
    data = path.read_bytes()
    if path.suffix in (".md", ".html") or path.name == "verdict.json":  # paths and timings masked, as stdout
        text = _mask(data.decode("utf-8"), root)
        if path.name == "REPRODUCTION.md":
            text = _SECONDS_CELL.sub("| <t> |", text)
        data = text.encode("utf-8")
    return _sha(data)


def run_cases(root: Path, only: set[str] | None = None) -> dict[str, dict[str, str]]:
    """Run every case under ``root``; return name → {file or "stdout": digest}."""
    from command_helpers import TINY_CARAVAN

    from sim.commands.main import main

    tiny = root / "tiny.toml"
    tiny.write_text(TINY_CARAVAN, encoding="utf-8")
    policies = {"POLICY_CARAVAN": root / "caravan-learn" / "policy.json",
                "POLICY_RACE": root / "race-learn" / "policy.json",
                "RECORD_RACE": root / "race-learn" / "learning.record.json.gz"}
    digests: dict[str, dict[str, str]] = {}
    for name, argv in CASES:
        if only and name not in only:
            continue
        out = root / name
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            status = main(_argv(argv, out, tiny, policies))
        entry = {"status": str(status), "stdout": _sha(_mask(buffer.getvalue(), root).encode())}
        if out.is_dir():
            for path in sorted(out.rglob("*")):
                rel = path.relative_to(out).as_posix()
                if not path.is_file() or rel.startswith(".") or "/." in rel or path.name == "run.json":
                    continue
                if path.suffix in DIGESTED:
                    entry[rel] = _file_digest(path, root)
                else:
                    entry[rel] = "present"
        digests[name] = entry
    return digests


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def main(argv: list[str]) -> int:
    """``--update`` rewrites the digests; otherwise print the differences and exit 1 on any."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    with tempfile.TemporaryDirectory() as tmp:
        got = run_cases(Path(tmp))
    if "--update" in argv:
        GOLDEN.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        print(f"wrote {GOLDEN} ({len(got)} cases)")
        return 0
    want = json.loads(GOLDEN.read_text(encoding="utf-8"))
    diffs = differences(want, got)
    print("\n".join(diffs) or "golden outputs unchanged")
    return 1 if diffs else 0


def differences(want: dict, got: dict) -> list[str]:
    """One line per case file whose digest differs, is missing or is new."""
    lines = []
    for case in sorted(set(want) | set(got)):
        a, b = want.get(case, {}), got.get(case, {})
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                lines.append(f"{case}: {key}: {a.get(key)} → {b.get(key)}")
    return lines


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
