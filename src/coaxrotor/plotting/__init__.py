"""Figures from result data only. Every function takes an ``ax`` (created if None) and returns it."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg", force=False)

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MEASURED_STYLE = dict(linestyle="none", markersize=5, markerfacecolor="none")
COLORS = {"coaxial": "tab:blue", "upper": "tab:red", "lower": "tab:green", "single": "tab:orange",
          "upper only": "tab:red", "lower only": "tab:green", "system": "tab:blue"}


def new_axes(figsize=(6.4, 4.6)):
    """A new figure with one axes.

    Parameters
    ----------
    figsize : tuple of float, optional
        Figure size (width, height) [in].

    Returns
    -------
    tuple
        (matplotlib.figure.Figure, matplotlib.axes.Axes).
    """
    fig, ax = plt.subplots(figsize=figsize)
    return fig, ax


def _ax(ax):
    if ax is None:
        _, ax = new_axes()
    return ax


def measured_points(ax, CT, CP, label, marker="o", color="k"):
    """Measured points as open markers on the paper's axes (CP horizontal, CT vertical).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on.
    CT : array_like
        Thrust coefficients [-].
    CP : array_like
        Power coefficients [-].
    label : str
        Legend label.
    marker : str, optional
        Matplotlib marker.
    color : str, optional
        Marker colour.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax.plot(CP, CT, marker=marker, color=color, label=label, **MEASURED_STYLE)
    return ax


def performance_polar(curves, points, ax=None, title=None):
    """Thrust against power (the paper's axes: CP horizontal, CT vertical), from the origin.

    Parameters
    ----------
    curves : list of tuple
        Computed curves (CP, CT, label, style dict of ``ax.plot`` keywords).
    points : list of tuple
        Measured points (CT, CP, label, marker, color) -- note CT first (:func:`measured_points`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    title : str, optional
        Axes title (None: none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for cp, ct, label, style in curves:
        ax.plot(cp, ct, label=label, **style)
    for ct, cp, label, marker, color in points:
        measured_points(ax, ct, cp, label, marker, color)
    ax.set_xlabel(r"Power coefficient, $C_P$")
    ax.set_ylabel(r"Thrust coefficient, $C_T$")
    ax.grid(True, alpha=0.3)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 3))
    ax.legend(fontsize=8, loc="lower right")
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def xy_curves(curves, points=(), ax=None, xlabel="", ylabel="", title=None, legend_loc="best"):
    """Generic line plot of curves and open-marker points, with a grid and a legend when labelled.

    Parameters
    ----------
    curves : list of tuple
        (x, y, label, style dict of ``ax.plot`` keywords).
    points : list of tuple, optional
        (x, y, label, marker, color), drawn as open markers.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    xlabel, ylabel : str, optional
        Axis labels.
    title : str, optional
        Axes title (None: none).
    legend_loc : str, optional
        Matplotlib legend location.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for x, y, label, style in curves:
        ax.plot(x, y, label=label, **style)
    for x, y, label, marker, color in points:
        ax.plot(x, y, marker=marker, color=color, label=label, **MEASURED_STYLE)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if any(lbl for *_, lbl, _s in curves) or points:
        ax.legend(fontsize=8, loc=legend_loc)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def spanwise(results_by_label, quantity: str, ax=None, ylabel=None, title=None):
    """Spanwise distribution of one RotorResult attribute, for several labelled results, over r in [0, 1].

    Parameters
    ----------
    results_by_label : dict
        label -> (RotorResult, style dict of ``ax.plot`` keywords).
    quantity : str
        Name of the per-station attribute of the results (e.g. "dCT", "inflow").
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    ylabel : str, optional
        Vertical-axis label (None: ``quantity``).
    title : str, optional
        Axes title (None: none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for label, (res, style) in results_by_label.items():
        ax.plot(res.r, getattr(res, quantity), label=label, **style)
    ax.set_xlabel("Non-dimensional radial position, r")
    ax.set_ylabel(ylabel or quantity)
    ax.set_xlim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)
    return ax
