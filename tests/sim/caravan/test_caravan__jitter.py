"""``steer caravan validate|robustness --jitter N``: perturbed copies of each start, shares with intervals."""

import re

import numpy as np
import pytest
from command_helpers import TINY_CARAVAN, run

from sim.caravan import experiment as X
from sim.caravan.jitter import jittered_starts, sizes_text
from sim.caravan.pipeline import setup
from sim.report import wilson
from sim.robustness.jitter import SPREAD, cell_widths


@pytest.fixture(scope="module")
def learnt(tmp_path_factory: pytest.TempPathFactory) -> tuple:
    root = tmp_path_factory.mktemp("jitter")
    tiny = root / "tiny.toml"
    tiny.write_text(TINY_CARAVAN, encoding="utf-8")
    assert run(["caravan", "learn", "--experiment", str(tiny), "--model", "kinematic", "--no-films",
                "--seed", "5", "--out", str(root / "learn")]) == 0
    return tiny, root / "learn" / "policy.json"


def test_jitter__caravan_copies_stay_in_their_cell_and_follow_the_seed() -> None:
    _, exp = setup("caravan_thesis")
    starts, grid = X.starts_of(exp), X.grid_of(exp)
    copies = jittered_starts(exp, starts, 20, seed=3)
    assert len(copies) == 20 * len(starts) and copies == jittered_starts(exp, starts, 20, seed=3)
    assert copies != jittered_starts(exp, starts, 20, seed=4)
    for k, st in enumerate(starts):
        mine = copies[20 * k: 20 * (k + 1)]
        w_phi, w_psi = cell_widths(grid, (st.phi, st.psi))
        phi, psi = np.array([c.phi for c in mine]), np.array([c.psi for c in mine])
        assert np.all(np.abs(phi - st.phi) <= SPREAD * w_phi + 1e-12)
        assert np.all(np.abs(psi - st.psi) <= SPREAD * w_psi + 1e-12)
        assert phi.std() > 0.05 * w_phi and psi.std() > 0.05 * w_psi  # spread out, not all at the midpoint
        assert all((c.i, c.j, c.thesis) == (st.i, st.j, st.thesis) for c in mine)
        assert all(grid.index([c.phi, c.psi]) == st.index for c in mine)  # the policy sees the start's cell
    assert sizes_text(exp) == "φ ± 0.5–2.25°, Ψ ± 0.25–1°"  # Table 4.3.1: φ cells 2–9°, closed Ψ cells 1–4°


def test_jitter__caravan_validate_reports_a_share_with_its_interval(learnt, tmp_path, capsys) -> None:
    tiny, policy = learnt
    capsys.readouterr()
    assert run(["caravan", "validate", str(policy), "--experiment", str(tiny), "--model", "kinematic",
                "--jitter", "3", "--no-films", "--out", str(tmp_path / "v")]) == 0
    out = capsys.readouterr().out
    m = re.search(r"jittered starts \(3 copies of each, φ ± 0\.5–2\.25°, Ψ ± 0\.25–1°, seed \d+\): "
                  r"kept (\d+) of (\d+) \((\d+) %; 95 % interval (\d+)–(\d+) %\) of the feasible copies "
                  r"from jack-knifing; (\d+) of 108 copies in all", out)
    assert m, out
    k, n, _, lo, hi, k_all = (int(g) for g in m.groups())
    assert k == k_all and k <= n <= 108 and lo <= round(100 * k / n) <= hi
    a, b = wilson(k, n)
    assert (lo, hi) == (round(100 * a), round(100 * b))
    assert "95 % Wilson interval" in (tmp_path / "v" / "index.html").read_text(encoding="utf-8")
    assert "jittered starts" in (tmp_path / "v" / "summary.md").read_text(encoding="utf-8")


def test_jitter__caravan_robustness_cells_carry_their_interval(learnt, tmp_path) -> None:
    tiny, policy = learnt
    out = tmp_path / "rob"
    assert run(["caravan", "robustness", str(policy), "--experiment", str(tiny), "--speeds", "1",
                "--grips", "0.1,0.9", "--jitter", "2", "--films", "none", "--out", str(out)]) == 0
    text = (out / "envelope.md").read_text(encoding="utf-8")
    cells = re.findall(r"(\d+) of (\d+) feasible(?:; (\d+) infeasible)? \(95 % (\d+)–(\d+) %\)", text)
    assert len(cells) == 2, text
    for x, f, k, lo, hi in cells:
        assert int(f) + int(k or 0) == 72  # 36 starts × 2 copies
        a, b = wilson(int(x), int(f))
        assert (int(lo), int(hi)) == (round(100 * a), round(100 * b))
    assert "2 jittered copies" in text
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "(95 % " in html and "**" not in html
