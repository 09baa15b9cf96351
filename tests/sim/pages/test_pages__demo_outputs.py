"""A fresh ``steer demo`` output, then every README command line on it, its pages and the index (issue 27).

One demo (about 15 s) in a temporary ``media/``, shared by the tests of this module:

- every ``steer ...`` line in a code block of README.md, scenarios/README.md and sim/*/README.md
  runs, in order, from the folder holding that ``media/`` (so its paths are checked as a reader
  would type them), except the lines of :data:`HEAVY`, each named with its reason: those are
  parsed by the real argument parser and their input paths must exist (or be the ``--out``
  default of an earlier heavy line), but they are not run (minutes of learning, a display, a
  cluster). A README line that is in neither list, or a HEAVY entry no README holds, fails;
- every line of a ``sh`` block of learners/runners/GUIDE.md and LEARNING.md, and of the README.md
  ``steer policy export`` writes (of the demo's race and caravan policies), runs: ``steer ...`` lines
  in-process, the others (``OUT/run ...``, ``printf ... | OUT/run``) through bash, in the folder the
  page describes (the GUIDE's and LEARNING.md's working folder; the export folder for its README);
  the exported GUIDE.md and LEARNING.md are the shipped ones, byte for byte, so their lines are these;
- no generated page shows Markdown's ``**``;
- ``media/index.html`` lists every run folder, and the glossary has an entry for every word
  the templates and pages link to it.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from command_helpers import run

from sim.commands.main import build_parser
from sim.pages.glossary import ENTRIES

ROOT = Path(__file__).resolve().parents[3]
RUNTIME_PAGES = [ROOT / "learners" / "runners" / "GUIDE.md", ROOT / "learners" / "runners" / "LEARNING.md"]
EXPORTS = {"steer-cs": "media/race/policy.json", "steer-caravan-c": "media/caravan-demo/policy.json"}
READMES = [ROOT / "README.md", ROOT / "scenarios" / "README.md", *sorted((ROOT / "sim").glob("*/README.md"))]

HEAVY = {  # README line (as written, comment dropped) → why it is parsed and checked but not run
    "steer race transfer --seeds 3": "9 learning runs (minutes)",
    "steer caravan robustness media/caravan-demo/policy.json": "25 cells × 36 starts on tyres (about 20 s)",
    "steer caravan validate media/caravan-demo/policy.json --surface ice --speed -4":
        "36 starts on tyres with MP4 and GIF films (6–13 s); race validate --surface ice runs the same path",
    "steer caravan learn --executor process --workers 2": "the thesis-sized caravan learn (minutes)",
    "steer caravan learn --executor ray --ray-address HOST:PORT": "needs a Ray cluster",
    "steer caravan learn --executor process --resume": "the thesis-sized caravan learn (minutes)",
    "steer caravan learn": "the thesis-sized caravan learn (minutes)",
    "steer caravan learn --protocol thesis": "15 × 100 episodes (minutes)",
    "steer caravan learn --seeds 3": "3 × the caravan learn (minutes)",
    "steer caravan learn --rule ucb": "the thesis-sized caravan learn (minutes)",
    "steer caravan learn --protocol thesis --exploring-starts": "15 × 100 episodes (minutes)",
    "steer caravan reliability": "rules × seeds of caravan learns (many minutes)",
    "steer caravan learn --watch": "needs a display",
    "steer caravan validate media/caravan-learn/policy.json": "reads the policy of a (heavy) caravan learn",
    "steer caravan validate media/caravan-learn/policy.json --model kinematic --layout sequence":
        "reads the policy of a (heavy) caravan learn",
    "steer caravan transfer": "learns on each of three models (minutes)",
    "steer reproduce": "every reproduction (about two minutes)",
    "steer bench --only caravan": "timing runs (minutes)",
    "steer demo": "the demo itself: the fixture of this module runs it",
    "steer baselines race --task lap circuit --budget 60000 --seeds 3 --executor process --workers 2":
        "9 runs of DQN, PPO and SARSA on the lap task (minutes)",
}
OUT_DEFAULTS = {"caravan learn": "media/caravan-learn", "race learn": "media/race-learn"}


def readme_lines(path: Path) -> Iterator[str]:
    """Each ``steer ...`` command of a code block in ``path``: comments dropped, ``[--opt x]`` expanded
    (once without, once with the bracketed options), ``a / steer b`` split, a leading ``... && `` cut."""
    block = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip().startswith("```"):
            block = not block
            continue
        if not block or "steer " not in line or line.lstrip().startswith("source "):
            continue
        text = line.split("  #")[0].split(" # ")[0].strip()
        text = text.split("&& ")[-1].removeprefix(".venv/bin/")
        for part in re.split(r"\s+/\s+(?=steer )", text):
            if not part.startswith("steer "):
                continue
            if "[" in part:
                yield re.sub(r"\s*\[[^\]]*\]", "", part)
                yield re.sub(r"\[([^\]]*)\]", r"\1", part)
            else:
                yield part


def heredocs(path: Path) -> dict[str, str]:
    """Files a README writes with ``cat > NAME <<'EOF'`` (name → text)."""
    found = {}
    for m in re.finditer(r"cat > (\S+) <<'EOF'\n(.*?)\nEOF\n", path.read_text(encoding="utf-8"), re.S):
        found[m.group(1)] = m.group(2) + "\n"
    return found


def shell_lines(path: Path) -> Iterator[str]:
    """Each line of a ``sh`` code block in ``path``, its comment dropped."""
    block = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip().startswith("```"):
            block = line.strip() == "```sh" if not block else False
            continue
        text = line.split("  #")[0].strip()
        if block and text:
            yield text


def shell(line: str, cwd: Path) -> tuple[int, str]:
    """``line`` run by bash in ``cwd``: (exit status, what it printed)."""
    done = subprocess.run(["bash", "-c", line], cwd=cwd, capture_output=True, text=True, timeout=120)
    return done.returncode, done.stdout + done.stderr


@pytest.fixture(scope="module")
def media(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh ``steer demo`` output as ``media/`` in a folder that is the README commands' working folder,
    and a small race robustness run beside the demo's runs (a page of every kind)."""
    root = tmp_path_factory.mktemp("readme")
    assert run(["demo", "--out", str(root / "media")]) == 0
    assert run(["race", "robustness", str(root / "media" / "race" / "policy.json"), "--speeds", "1,1.5",
                "--grips", "0.1,0.9", "--out", str(root / "media" / "race-robustness")]) == 0
    return root / "media"


@pytest.fixture(scope="module")
def readme_run(media: Path) -> list[tuple[str, int]]:
    """Every README command line run (or, for HEAVY, parsed) from ``media``'s parent: (line, exit status)."""
    root, done, cwd = media.parent, [], os.getcwd()
    parser = build_parser()
    os.chdir(root)
    try:
        for readme in READMES:
            for name, text in heredocs(readme).items():
                (root / name).write_text(text, encoding="utf-8")
            heavy_outs: set[str] = set()
            for line in readme_lines(readme):
                argv = shlex.split(line)[1:]
                if line in HEAVY:
                    args = parser.parse_args(argv)
                    command = " ".join(argv[:2])
                    if command in OUT_DEFAULTS:
                        assert Path(args.out).as_posix() == OUT_DEFAULTS[command], line
                        heavy_outs.add(OUT_DEFAULTS[command])
                    for a in argv:
                        if a.endswith((".json", ".toml")):
                            assert (root / a).is_file() or any(a.startswith(o + "/") for o in heavy_outs), \
                                f"{readme.name}: {line}: {a} does not exist"
                    done.append((line, 0))
                    continue
                done.append((line, run(argv)))
    finally:
        os.chdir(cwd)
    return done


@pytest.fixture(scope="module")
def runtime_run(media: Path, readme_run: list) -> list[tuple[str, str, int, str]]:
    """Every sh line of GUIDE.md, LEARNING.md and the exported READMEs run: (page, line, status, output)."""
    root, done, cwd = media.parent, [], os.getcwd()
    os.chdir(root)
    try:
        for page in RUNTIME_PAGES:
            for line in shell_lines(page):
                if line == "steer demo":  # the fixture ran it
                    continue
                if line.startswith("steer "):
                    done.append((page.name, line, run(shlex.split(line)[1:]), ""))
                else:
                    done.append((page.name, line, *shell(line, root)))
        for out, policy in EXPORTS.items():
            if not (root / out).exists():  # steer-cs: the GUIDE's own export
                assert run(["policy", "export", policy, "--lang", out.split("-")[-1], "-o", out]) == 0
            for line in shell_lines(root / out / "README.md"):
                done.append((f"{out}/README.md", line, *shell(line, root / out)))
    finally:
        os.chdir(cwd)
    return done


def test_pages__every_runtime_page_and_export_readme_line_runs(media: Path, runtime_run: list) -> None:
    root = media.parent
    failed = [(page, line, out) for page, line, status, out in runtime_run if status != 0]
    assert not failed, f"GUIDE/LEARNING/export README lines that fail on a fresh steer demo output: {failed}"
    pages = {page for page, *_ in runtime_run}
    assert pages == {"GUIDE.md", "LEARNING.md", "steer-cs/README.md", "steer-caravan-c/README.md"}, pages
    for page, line, _, out in runtime_run:
        if "run" in line and "<" in line and "states.txt" in line:  # one action per shipped state
            folder = root / page.split("/")[0] if "/" in page else root / line.split("/")[0]
            n = len((folder / "states.txt").read_text(encoding="utf-8").splitlines())
            answers = out.split()
            assert n >= 3 and len(answers) == n, (page, line, out)
            assert all(re.fullmatch(r"-?\d+\.\d+", a) for a in answers), (page, line, out)  # repr of a float
    assert (root / "learnt.json").is_file() and (root / "steer-learner-cs" / "policy.json").is_file()
    for folder, name in (("steer-cs", "GUIDE.md"), ("steer-learner", "LEARNING.md")):
        shipped = (ROOT / "learners" / "runners" / name).read_bytes()
        assert (root / folder / name).read_bytes() == shipped, (folder, name)  # its lines are the ones run


def test_pages__every_readme_command_runs_on_a_fresh_demo(readme_run: list[tuple[str, int]]) -> None:
    failed = [line for line, status in readme_run if status != 0]
    assert not failed, f"README command lines that fail on a fresh steer demo output: {failed}"
    lines = {line for line, _ in readme_run}
    assert set(HEAVY) <= lines, f"HEAVY names lines no README holds: {set(HEAVY) - lines}"
    ran = [line for line in lines if line not in HEAVY]
    assert len(ran) >= 5, ran  # the validate, check, preview, learn and validate-again lines ran


def test_pages__no_markdown_emphasis_in_any_page(media: Path, readme_run: list) -> None:
    pages = sorted(media.rglob("*.html"))
    assert len(pages) >= 10
    assert [p for p in pages if "**" in p.read_text(encoding="utf-8")] == []


def test_pages__media_index_lists_every_run_folder_with_its_verdict(media: Path, readme_run: list) -> None:
    index = (media / "index.html").read_text(encoding="utf-8")
    folders = sorted(p.name for p in media.iterdir() if p.is_dir() and not p.name.startswith("."))
    assert {"race", "caravan-demo", "race-learn", "race-validate", "bandit", "render"} <= set(folders)
    for name in folders:
        assert f'href="{name}/index.html"' in index, name
    assert "every feasible start finished" in index or "feasible starts finished" in index
    thumbs = re.findall(r'<img src="(\.thumbs/[^"]+)"', index)
    assert thumbs and all((media / t).is_file() for t in thumbs)
    kinds = re.findall(r"<h2>(.*?)</h2>", index)
    assert kinds.index("race learn") < kinds.index("bandit")  # runs that learn before the bandits


def test_pages__glossary_covers_every_linked_word(media: Path, readme_run: list) -> None:
    keys = {e.key for e in ENTRIES}
    templates = (ROOT / "sim" / "pages" / "templates").glob("*.j2")
    used = {k for t in templates
            for k in re.findall(r"""term\(["']([\w-]+)["']""", t.read_text(encoding="utf-8"))}
    assert used and used <= keys, used - keys
    linked = {k for p in media.rglob("index.html") for k in
              re.findall(r'glossary\.html#([\w-]+)', p.read_text(encoding="utf-8"))}
    assert linked and linked <= keys, linked - keys
    words = " | ".join(e.term for e in ENTRIES)
    for word in ("start", "feasible", "episode", "epoch", "round", "state", "nudge", "jack-knife",
                 "hitch angle", "kerb", "d", "v", "grip μ", "tyre model", "envelope", "P21", "P̄21",
                 "PMSMMPM", "SARSA(0)", "ε-greedy", "UCB", "η-UCB", "LQR"):
        assert word in words, word
    for p in media.rglob("index.html"):
        html = p.read_text(encoding="utf-8")
        assert 'href="glossary.html"' in html and (p.parent / "glossary.html").is_file(), p
        if p.parent != media:
            assert 'href="../index.html"' in html, p  # back to the index of every run


def test_pages__browser_every_page_kind(media: Path, readme_run: list) -> None:
    """Each kind of page in Chromium: no console message, every link resolves, the verdict heads the page."""
    from page_browser import visit

    from sim.report import read_verdict

    kinds = ["race", "caravan-demo", "race-robustness", "race-validate", "bandit-compare", "render"]
    for page in [media / "index.html", media / "glossary.html", *(media / k / "index.html" for k in kinds)]:
        seen = visit(page, budget_ms=4000)
        assert seen.problems == [], (page, seen.problems)
        verdict = read_verdict(page.parent) if page.name == "index.html" and page.parent != media else None
        if verdict is not None:
            assert seen.dom.headings[0] == ("h1", verdict.headline()), (page, seen.dom.headings[:2])
        else:
            assert seen.dom.headings and seen.dom.headings[0][0] == "h1", page
