"""``OUT/run`` as a co-process, the way a game uses it: write one state line, read one action line.

Each answer must arrive within 100 ms of its line (measured per line, after the first answer, which
includes the build and the runtime's start), through pipes, in every language.
"""

import os
import select
import subprocess
import time

import pytest
from runners_harness import LANGS, TIMEOUT, reference

LATENCY = 0.1  # [s] from writing a line to reading its answer
STATES = ["0.05 -0.9", "0.25 0.64", "0.0 0.0", "0.5 1.0", "0.45 -0.3", "0.15 0.2"] * 4


def _answer(proc: subprocess.Popen, buffer: bytearray, timeout: float) -> tuple[str, float]:
    """The next line of the process's output and the seconds it took to come (``inf``: none came)."""
    start = time.perf_counter()
    fd = proc.stdout.fileno()
    while b"\n" not in buffer:
        left = timeout - (time.perf_counter() - start)
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            return "", float("inf")
        chunk = os.read(fd, 4096)
        if not chunk:
            return "", float("inf")
        buffer.extend(chunk)
    line, _, rest = bytes(buffer).partition(b"\n")
    buffer[:] = rest
    return line.decode(), time.perf_counter() - start


@pytest.mark.parametrize("lang", LANGS)
def test_runners__run_answers_each_line_as_it_comes(lang, policies, exported):
    folder = exported(lang)
    want = reference(policies["race"], tuple(STATES), expected=False)
    proc = subprocess.Popen([str(folder / "run")], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, bufsize=0)
    buffer = bytearray()
    try:
        proc.stdin.write((STATES[0] + "\n").encode())
        first, wait = _answer(proc, buffer, 120.0)  # start-up (and the first build) included
        got, waits = [first], [0.0 if first else wait]
        for state in STATES[1:]:
            if waits[-1] == float("inf"):
                break  # an answer that does not come at all
            time.sleep(0.02)  # a game's frame between decisions: nothing is waiting in the pipe
            proc.stdin.write((state + "\n").encode())
            line, wait = _answer(proc, buffer, 2.0)
            got.append(line)
            waits.append(wait)
        assert max(waits) < LATENCY, f"{lang}: answers took {[round(w * 1000, 1) for w in waits]} ms"
        proc.stdin.close()
        assert proc.wait(timeout=TIMEOUT) == 0, proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
        proc.stderr.close()
    assert got == want
