"""Figures rendered in a helper process (coaxrotor.io.writers.BackgroundFigures): the same PNG
bytes as in the caller, the file complete when the block ends, unpicklable figures rendered
inline, a helper's failure raised at the end of the block."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from coaxrotor.io.writers import BackgroundFigures, figure_png, save_figure  # noqa: E402


def _figure():
    fig, ax = plt.subplots(figsize=(4, 3))
    x = np.linspace(0.0, 1.0, 40)
    ax.plot(x, x**2, marker="o", label=r"$C_T$")
    ax.legend()
    ax.set_xlabel(r"$\lambda$")
    return fig


@pytest.mark.parametrize("enabled", [True, False])
def test_a_figure_saved_in_the_block_is_the_same_png(tmp_path, enabled):
    fig = _figure()
    inline = figure_png(fig)
    with BackgroundFigures(enabled=enabled) as block:
        path = save_figure(fig, tmp_path / "a.png")
        plt.close(fig)
    if not enabled:
        assert not block.enabled
    assert path.read_bytes() == inline
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]  # no temporary left


def test_an_unpicklable_figure_is_rendered_inline(tmp_path):
    fig = _figure()
    fig.axes[0].xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.1f}"))
    with BackgroundFigures(enabled=True):
        path = save_figure(fig, tmp_path / "b.png")
        assert path.exists()  # written before the block ends: no helper was used
    plt.close(fig)


def test_a_failure_in_the_helper_is_raised_when_the_block_ends(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    block = BackgroundFigures(enabled=True)
    if not block.enabled:
        pytest.skip("no helper process on this machine (one CPU or not Linux)")
    fig = _figure()
    with pytest.raises(OSError):
        with block:
            save_figure(fig, blocker / "c.png")
    plt.close(fig)
