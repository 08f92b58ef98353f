"""Figure of a sweep: a metric over two chosen axes (``[figure]`` of a sweep file)."""

from __future__ import annotations

import numpy as np

from . import plt


def plot_sweep(ds, metric: str, x: str | None, y: str | None = None, path=None):
    """``metric`` (an output of the sweep, e.g. "FM", "efficiency", "CP") over axis ``x`` (and ``y``).

    Grid sweeps: a colour map over (x, y), the other axes reduced by their best value of the metric
    (the envelope: what the design space can reach at each (x, y)) and said so in the title;
    only ``x``: one line per value of the next axis. Sampled sweeps: the points coloured by the
    metric. Unconverged points are left out (blank).

    Parameters
    ----------
    ds : xarray.Dataset
        The sweep's results (:func:`coaxrotor.sweep` output: axes as dimensions or sample
        coordinates, outputs as variables with a ``units`` attribute, a ``converged`` mask and a
        ``sampling`` attribute "grid" or sampled).
    metric : str
        Output variable to show (KeyError when the sweep has none of that name).
    x : str
        Axis along the horizontal.
    y : str, optional
        Axis along the vertical (a colour map); None: a line plot of the metric.
    path : str or path-like, optional
        Where to write the figure (None: not written).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (closed: written, not shown).
    """
    if metric not in ds:
        raise KeyError(f"metric {metric!r} is not an output of the sweep (outputs: {', '.join(ds.data_vars)})")
    v = ds[metric].where(ds["converged"])
    units = ds[metric].attrs.get("units", "")
    label = metric + ("" if units in ("", "1") else f" [{units}]")
    fig, ax = plt.subplots(figsize=(6.6, 4.8))
    grid = ds.attrs.get("sampling") == "grid"
    if grid:
        others = [d for d in v.dims if d not in (x, y)]
        red = v.max(dim=others) if others else v
        note = f" (best over {', '.join(others)})" if others else ""
        if y is None:
            ax.plot(ds[x].values, red.values, marker="o")
            ax.set_ylabel(label)
        else:
            z = red.transpose(y, x).values
            m = ax.pcolormesh(ds[x].values, ds[y].values, z, shading="nearest", cmap="viridis")
            fig.colorbar(m, ax=ax, label=label)
            ax.set_ylabel(y)
            if np.isfinite(z).any():
                j, i = np.unravel_index(np.nanargmax(z), z.shape)
                ax.plot(ds[x].values[i], ds[y].values[j], marker="*", color="w", markersize=12,
                        markeredgecolor="k", label=f"best {metric} = {z[j, i]:.4g}")
                ax.legend(loc="best", fontsize=8)
        ax.set_title(f"{metric} over {x}" + (f" and {y}" if y else "") + note, fontsize=10)
    else:
        ok = np.isfinite(v.values)
        if y is None:
            ax.plot(ds[x].values[ok], v.values[ok], ".", markersize=3)
            ax.set_ylabel(label)
        else:
            sc = ax.scatter(ds[x].values[ok], ds[y].values[ok], c=v.values[ok], s=8, cmap="viridis")
            fig.colorbar(sc, ax=ax, label=label)
            ax.set_ylabel(y)
        ax.set_title(f"{metric}: {int(ok.sum()):,} converged of {v.size:,} sampled points", fontsize=10)
    ax.set_xlabel(x)
    if path is not None:
        from ..io.writers import save_figure

        save_figure(fig, path)
    plt.close(fig)
    return fig
