"""`steer scenario preview`: track and rig pictures, deterministic and not blank."""

import numpy as np
import pytest
from matplotlib.image import imread

from sim.commands.main import main


def _preview(capsys, name, path, *extra):
    status = main(["scenario", "preview", name, "-o", str(path), *extra])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.mark.parametrize("name", ["thesis", "circuit", "thesis_caravan"])
def test_preview__writes_a_non_blank_png_deterministically(capsys, tmp_path, name):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert _preview(capsys, name, a)[:2] == (0, f"wrote {a}\n")
    assert _preview(capsys, name, b)[0] == 0
    assert a.read_bytes() == b.read_bytes()
    pixels = imread(a)
    assert pixels.shape[0] > 200 and pixels.shape[1] > 200
    assert np.ptp(pixels[..., :3]) > 0.5  # drawn, not blank
    reds = (pixels[..., 0] > 0.7) & (pixels[..., 1] < 0.3) & (pixels[..., 2] < 0.3)
    if name != "thesis_caravan":
        assert reds.sum() > 100  # the red kerbs


def test_preview__bad_file_and_bad_output(capsys, tmp_path):
    bad = tmp_path / "t.toml"
    bad.write_text('kind = "track"\nwidth = -1\n')
    status, _, err = _preview(capsys, str(bad), tmp_path / "p.png")
    assert status == 2
    assert err.splitlines() == [f"steer: error: {bad}:1: pieces: required key missing",
                                f"{bad}:2: width: must be in [0.01, 100], got -1.0"]
    status, _, err = _preview(capsys, "thesis", tmp_path / "p.jpg")
    assert status == 2
    assert err.strip() == f"steer: error: --output: must end in .png, got {tmp_path / 'p.jpg'}"
