"""A page reads only the run's files, capped, and links no name as code (issue 24, items 4 and 10).

The folder holds a non-UTF-8 ``notes.md``, a ``big.md`` link to a 400 MB file, a file named
``javascript:alert(1)``; the run's own outputs are then swapped for such files too.
"""

import os
import resource
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

from command_helpers import TINY_CARAVAN

from sim import atomic, pages
from sim.pages import reading
from sim.tasks.run_lock import one_run

ROOT = Path(__file__).resolve().parents[3]
HUGE = 400 * 2**20


def _hostile(folder: Path, huge: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "notes.md").write_bytes(b"# notes\n\n\xff\xfe\x80 not UTF-8\n")
    with open(huge, "wb") as handle:  # sparse: 400 MB to read, nothing on disk
        handle.truncate(HUGE)
    (folder / "big.md").symlink_to(huge)
    (folder / "javascript:alert(1)").write_text("x")
    (folder / "javascript:alert(2).png").write_text("x")


def _links(html: str) -> list[str]:
    import re

    return re.findall(r'(?:href|src|data-gif)="([^"]*)"', html)


def test_pages__a_hostile_run_folder_page_in_under_1_gb_and_10_s_without_javascript_links(tmp_path):
    out = tmp_path / "out"
    _hostile(out, tmp_path / "huge")
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(TINY_CARAVAN)
    argv = [sys.executable, "-m", "sim.commands.main", "caravan", "learn", "--experiment", str(tiny),
            "--epochs", "1", "--no-films", "--out", str(out)]
    start = time.monotonic()
    done = subprocess.run(argv, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True,
                          text=True, timeout=60)
    seconds = time.monotonic() - start
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024  # [bytes] (Linux reports kB)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    html = (out / "index.html").read_text(encoding="utf-8")
    assert seconds < 10 and peak < 2**30 and len(html) < 2**20, (seconds, peak, len(html))
    assert "javascript" not in html and "notes" not in html and "big.md" not in html
    assert 'href="policy.json"' in html  # the run's own files are there


def test_pages__run_outputs_swapped_for_hostile_files_are_read_capped(tmp_path):
    out = tmp_path / "out"
    with one_run(out, "race learn"):
        for name in ("summary.md", "t.md", "u.md", "envelope.md"):
            atomic.write_text(out / name, f"# {name}\n")
        atomic.write_text(out / "javascript:alert(1)", "a run never names a file so, but if it did")
        from sim.tasks.run_files import outputs

        names = outputs(out)
    (out / "summary.md").write_bytes(b"# s\n\n- \xff\xfe bytes that are not UTF-8\n")
    (out / "t.md").unlink()
    huge = tmp_path / "huge"
    with open(huge, "wb") as handle:
        handle.truncate(HUGE)
    (out / "t.md").symlink_to(huge)
    (out / "u.md").unlink()
    os.mkfifo(out / "u.md")  # a FIFO: never waited on
    with open(out / "envelope.md", "wb") as handle:
        handle.truncate(reading.TEXT_LIMIT + 1)  # a regular file over the cap
    tracemalloc.start()
    start = time.monotonic()
    html = pages.write_index(out, "hostile", files=names).read_text(encoding="utf-8")
    seconds = time.monotonic() - start
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert seconds < 2 and peak < 64 * 2**20, (seconds, peak)
    assert "\ufffd\ufffd bytes that are not UTF-8" in html
    assert all(":" not in link for link in _links(html))  # no scheme: every link is a file beside the page
    assert 'href="javascript%3Aalert%281%29"' in html


def test_pages__a_folder_no_run_wrote_is_read_safely_too(tmp_path):
    out = tmp_path / "plain"
    _hostile(out, tmp_path / "huge")
    (out / "summary.md").write_text("# a summary\n\n- one\n", encoding="utf-8")
    html = pages.write_index(out, "plain").read_text(encoding="utf-8")
    assert "a summary" in html and "not UTF-8" in html  # replaced bytes, no UnicodeDecodeError
    assert "big.md" not in html  # a link, even to a file, is not the folder's own file
    links = _links(html)
    assert "javascript%3Aalert%281%29" in links and "javascript%3Aalert%282%29.png" in links
    assert all(":" not in link for link in links)


def test_pages__href_keeps_steer_names_and_defuses_the_rest():
    for name in ("learning.mp4", "cells/-2_1.mp4", "cells/1e-05_0.5.gif", "table_4_3_2_policy.png",
                 "learning.record.json.gz"):
        assert reading.href(name) == name
    assert reading.href("javascript:alert(1)") == "javascript%3Aalert%281%29"
    assert reading.href("//evil.example/x") == ".///evil.example/x"  # a path here, never another host
    assert reading.href('a"><script>') == "a%22%3E%3Cscript%3E"


def test_pages__demo_pages_read_what_the_demo_wrote(tmp_path):
    runs = tmp_path / "x"
    runs.mkdir()
    (runs / "old.md").write_text("# stale, from an earlier demo\n")
    atomic.write_text(runs / "summary.md", "# this demo\n\n- one\n")
    index, _ = pages.write_demo_index(tmp_path, [("x", runs)], files={runs: ["summary.md"]})
    html = (runs / "index.html").read_text(encoding="utf-8")
    assert "this demo" in html and "stale" not in html and index.is_file()
