import numpy as np

from sim.figures import learning as fig
from sim.render.synthetic import track_run, track_scene


def test_render__figure_helpers_write_pngs(tmp_path):
    rng = np.random.default_rng(3)
    lengths = np.minimum(150, np.cumsum(rng.integers(0, 8, (4, 30)), axis=1) + 20)
    paths = [
        fig.learning_curve(lengths, tmp_path / "a.png", title="Fig. 4.3.2"),
        fig.learning_curve(lengths[0], tmp_path / "a1.png", title="Fig. 5.7.2"),
        fig.share_curve(rng.uniform(0, 1, (4, 30)), tmp_path / "b.png", title="Fig. 4.3.3", ylabel="%"),
        fig.grid_heatmap(np.array([[0.1, np.nan], [0.9, 1.0]]), tmp_path / "c.png", row_labels=["a", "b"],
                         col_labels=["x", "y"], title="Table 5.7.1"),
        fig.policy_table([["-4°", "+1°"], ["+4°", "-1°"]], tmp_path / "d.png", row_labels=["a", "b"],
                         col_labels=["x", "y"], title="Table 4.3.2"),
        fig.phase_plot([("run", [0, 1, 2], [1, 0, 1])], tmp_path / "e.png", xlabel="φ [°]", ylabel="Ψ [°]",
                       title="Fig. 4.3.4"),
        fig.trajectories_plot(track_scene(), [("s1", [s.poses[0].x for s in track_run(5)],
                                              [s.poses[0].y for s in track_run(5)])],
                              tmp_path / "f.png", title="Fig. 5.7.3"),
    ]
    for p in paths:
        assert p.stat().st_size > 2000 and p.read_bytes()[:4] == b"\x89PNG"
    again = fig.learning_curve(lengths, tmp_path / "a2.png", title="Fig. 4.3.2")
    assert again.read_bytes() == paths[0].read_bytes()


def test_figures__plays_summary_with_no_epoch_reaching_the_level(tmp_path, monkeypatch):
    import warnings

    import numpy as np

    import sim.figures.convergence as figs

    labels = []
    real_save = figs.save
    monkeypatch.setattr(figs, "save", lambda fig, path: (labels.append(fig.axes[0].get_ylabel()),
                                                         real_save(fig, path))[1])
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # "Mean of empty slice" before the fix
        path = figs.plays_summary(["UCB", "η-UCB"], [np.zeros(5), np.array([3.0, 4.0, 0.0])],
                                  tmp_path / "p.png", optimum=12.0, title="t", delta=0.01)
    assert path.exists() and labels[0].startswith("plays to P21 ≥ 0.99 ")
