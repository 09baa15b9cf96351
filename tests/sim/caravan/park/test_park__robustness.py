"""The park table's speed × grip envelope on tyres (``steer caravan robustness --task park``)."""

import math
import re

import numpy as np
from command_helpers import run

from learners.policy import Policy
from sim.caravan.park import experiment as X
from sim.caravan.park.spec import ParkExperimentSpec


def oracle_table(path) -> None:
    """A park table filled from the law Ψ* = −2.5·ε at each cell's midpoint (what learning approaches)."""
    spec = ParkExperimentSpec()
    grid, acts = X.grid_of(spec), X.actions_of(spec)
    q = np.zeros((grid.n_states, len(acts)))
    for s in range(grid.n_states):
        i = grid.cell(s)[0]
        eps = grid.midpoint(s)[0]
        if not math.isfinite(eps):
            eps = -45.0 if i == 0 else 45.0
        want = max(-35.0, min(35.0, -2.5 * eps))
        q[s, int(np.argmin([abs(a - want) for a in acts.values]))] = 1.0
    Policy(grid, acts, q, np.ones_like(q, dtype=np.int64), {"pitch": "campsite"}).save(path)


def test_park_envelope__fast_on_ice_parks_less_than_slow_on_asphalt(tmp_path, capsys):
    policy = tmp_path / "policy.json"
    oracle_table(policy)
    out = tmp_path / "env"
    assert run(["caravan", "robustness", str(policy), "--task", "park", "--speeds", "1,4",
                "--grips", "0.1,0.9", "--out", str(out)]) == 0
    text = (out / "envelope.md").read_text(encoding="utf-8")
    found = re.findall(r"\| (\d) m/s \|(.*)", text)
    rows = {speed: [int(a) for a in re.findall(r"(\d+)/48", cells)] for speed, cells in found}
    assert rows["1"][1] >= 0.9 * 48  # 1 m/s, dry: the law parks nearly every feasible start
    assert rows["4"][0] < rows["1"][1]  # 4 m/s on ice: fewer
    assert (out / "envelope.png").stat().st_size > 10_000
    capsys.readouterr()
