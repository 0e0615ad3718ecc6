"""A damped run's ω plot shows its final flat spin: a second panel on a symmetric log scale when a
vector series ends below a tenth of its peak (measured in pixels of the drawn figure)."""

from __future__ import annotations

import numpy as np

from meshtumble.outputs.plots import fallen, plot_series, series_figure


def _damped(n=3001):
    """ω of a spin about z decaying from 80 rad/s to a flat spin of 0.8 rad/s about y (rad/s)."""
    t = np.linspace(0.0, 300.0, n)
    decay = np.exp(-t / 30.0)
    omega = np.column_stack([0.3 * decay * np.sin(5 * t), 0.8 * (1 - decay), 80.0 * decay])
    return t, omega


def test_a_series_that_falls_to_a_hundredth_gets_the_log_panel_and_a_steady_one_does_not():
    _, omega = _damped()
    assert fallen(omega)
    assert not fallen(np.tile([4.0, 0.1, 0.1], (50, 1)))  # torque-free: |ω| kept
    assert not fallen(np.zeros((5, 3)))


def test_the_flat_spin_is_read_off_the_log_panel():
    """On the linear panel the final 0.8 rad/s is within a few pixels of 0 (what the plot showed);
    on the log panel it is far from 0, and from the final ωx (0)."""
    t, omega = _damped()
    fig = series_figure(t, omega, ["ωx", "ωy", "ωz"], "damped", "ω (rad/s)", log_panel=True)
    fig.canvas.draw()
    linear, log = fig.axes[:2]
    assert log.get_yscale() == "symlog" and linear.get_yscale() == "linear"

    def rows(ax, values):
        return ax.transData.transform(np.column_stack([np.full(len(values), t[-1]), values]))[:, 1]

    zero, flat = rows(linear, [0.0, omega[-1, 1]])
    assert abs(flat - zero) < 6
    zero, flat = rows(log, [0.0, omega[-1, 1]])
    assert abs(flat - zero) > 40
    labels = [label.get_text() for label in log.get_yticklabels() if label.get_text()]
    assert "1" in labels and "0" in labels and not any("10^" in label or "$" in label for label in labels)


def test_the_plot_file_is_written_with_both_panels(tmp_path):
    import matplotlib.image

    t, omega = _damped()
    single = plot_series(tmp_path / "one.png", t, omega[:, :1] * 0 + 1.0, ["ωx"], "steady", "ω (rad/s)")
    double = plot_series(tmp_path / "two.png", t, omega, ["ωx", "ωy", "ωz"], "damped", "ω (rad/s)", log_panel=True)
    assert matplotlib.image.imread(double).shape[0] > 1.4 * matplotlib.image.imread(single).shape[0]
