"""Self-transition probability (5.4.5–5.4.7), Tables 5.4.1 and 5.5.3."""

import numpy as np
import pytest

from learners.errors import InputError
from learners.self_transition import (
    heading_widths,
    implied_delta_alpha,
    p_distance_unchanged,
    p_state_unchanged,
    table,
)
from sim.commands.main import main
from sim.commands.policy import TABLE_5_4_1, TABLE_5_5_3


def test_tabular__table_5_4_1_to_four_decimals():
    ours = table(0.1, 1.0, 0.5, 3, 5, [-30.0, -10.0, 10.0, 30.0])
    assert np.array_equal(np.round(ours, 4), np.array(TABLE_5_4_1))


def test_tabular__table_5_5_3_needs_twenty_degrees():
    ours = table(0.1, 1.0, 0.5, 5, 5, [-20.0, 0.0, 20.0])
    assert np.array_equal(np.round(ours, 4), np.array(TABLE_5_5_3))
    printed = table(0.1, 1.0, 0.5, 5, 5, [-10.0, 0.0, 10.0])
    assert not np.allclose(np.round(printed, 4), TABLE_5_5_3)
    for j in range(3):
        assert implied_delta_alpha(TABLE_5_5_3[j][0], 0.1, 1.0, 0.5, 5, 5, j) == pytest.approx(20.0, abs=0.01)


def test_tabular__worked_example_and_heading_widths():
    # (5.4.5): 0.1·0.8/(0.5/3) = 0.48 leave; α1 − α2 = 180 − 126.87 = 53.13°
    assert p_distance_unchanged(0.1, 1.0, 0.5, 3, 5)[0] == pytest.approx(0.52)
    assert heading_widths(1.0, 5)[0] == pytest.approx(180 - np.degrees(np.arccos(-0.6)))
    p = p_state_unchanged(0.1, 1.0, 0.5, 3, 5, -30.0)[0]
    assert p == pytest.approx(0.52 * (1 - 30 / 53.1301), abs=1e-4)


def test_tabular__exact_model_differs_only_where_v_straddles_zero():
    thesis = p_distance_unchanged(0.1, 1.0, 0.5, 3, 5)
    exact = p_distance_unchanged(0.1, 1.0, 0.5, 3, 5, "exact")
    assert np.allclose(thesis[[0, 1, 3, 4]], exact[[0, 1, 3, 4]])
    assert exact[2] == pytest.approx(1 - 0.06) and thesis[2] == pytest.approx(1 - 0.12)
    # Monte Carlo check of the exact model: d, v uniform in the cell, does d + vΔt leave [0, W/Nd)?
    rng = np.random.default_rng(0)
    d, v = rng.uniform(0, 0.5 / 3, 200_000), rng.uniform(-0.2, 0.2, 200_000)
    stay = np.mean((d + v * 0.1 >= 0) & (d + v * 0.1 < 0.5 / 3))
    assert stay == pytest.approx(exact[2], abs=0.005)
    # past the validity range the probability stays in [0, 1]
    for model in ("thesis", "exact"):
        far = p_distance_unchanged(5.0, 1.0, 0.5, 3, 5, model)
        assert np.all((far >= 0) & (far <= 1)) and far[0] == 0.0


def test_tabular__self_transition_bad_input():
    with pytest.raises(InputError):
        table(0.0, 1.0, 0.5, 3, 5, [10.0])
    with pytest.raises(InputError):
        p_distance_unchanged(0.1, 1.0, 0.5, 3, 5, "other")


def test_tabular__self_transition_command(capsys):
    assert main(["tabular", "self-transition", "--nd", "5", "--delta-alpha", "-20", "0", "20"]) == 0
    out = capsys.readouterr().out
    assert "0.1247" in out and "0.8000" in out
    with pytest.raises(SystemExit) as info:
        main(["tabular", "self-transition", "--dt", "-1"])
    assert info.value.code == 2 and "--dt" in capsys.readouterr().err
