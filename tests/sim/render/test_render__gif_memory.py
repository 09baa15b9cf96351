"""GIF writing in bounded memory (issue 19, case 1): sim.render.writer streams the palette passes."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = """
import resource, sys
import numpy as np
from sim.render.writer import write_video

def frames(n, h=480, w=640):
    base = np.zeros((h, w, 3), dtype=np.uint8)
    for i in range(n):
        frame = base.copy()
        frame[(i * 3) % h: (i * 3) % h + 20, :, 0] = 255  # a moving band: every frame differs
        frame[:, (i * 5) % w: (i * 5) % w + 10, 2] = 200
        yield frame

written = write_video(sys.argv[1], frames(600), fps=30)  # 553 MB of raw frames
# Our own peak from VmHWM: ru_maxrss of RUSAGE_SELF keeps the peak of the process we were forked
# from (a pytest worker that imported torch), as Linux carries it across exec.
hwm = next(int(line.split()[1]) for line in open("/proc/self/status") if line.startswith("VmHWM:"))
print(written.frames, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, hwm)
"""


def test_render__long_gif_keeps_memory_small(tmp_path):
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "long.gif")], capture_output=True,
                          text=True, timeout=120, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 0, done.stderr
    frames, child_kb, own_kb = map(int, done.stdout.split())
    assert frames == 600 and (tmp_path / "long.gif").stat().st_size > 0
    assert child_kb < 300_000, f"ffmpeg peaked at {child_kb / 1e3:.0f} MB"
    assert own_kb < 600_000, f"python peaked at {own_kb / 1e3:.0f} MB"  # imports and one frame in flight
