"""Figures of the design studies (ideal rotors, performance maps, optimiser comparisons).

Every function takes plain arrays or result objects and an optional ``ax`` (created if None) and
returns the Axes (or the Figure for multi-panel layouts). No physics here.
"""

from __future__ import annotations

import math

import numpy as np

from . import COLORS, new_axes, xy_curves

R_LABEL = "Non-dimensional radial position, r"
LAMBDA_LABEL = r"Tip speed ratio, $\lambda_\infty = V_\infty/\Omega R$"


def _ax(ax):
    if ax is None:
        _, ax = new_axes()
    return ax


def spanwise_curves(curves, ylabel, title=None, ax=None, xlim=(0.0, 1.0), ylim=None, vlines=(), legend_loc="best"):
    """Spanwise distributions with optional vertical marker lines.

    Parameters
    ----------
    curves : list of tuple
        (r, y, label, style dict), r the radial station r/R [-].
    ylabel : str
        Vertical-axis label.
    title : str, optional
        Axes title (None: none).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    xlim : tuple of float, optional
        Range of r [-].
    ylim : tuple of float, optional
        Vertical range (None: automatic).
    vlines : sequence of tuple, optional
        (r, text): a dotted vertical line at r labelled ``text`` (e.g. r_c, the wake boundary).
    legend_loc : str, optional
        Matplotlib legend location.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = xy_curves(curves, (), _ax(ax), R_LABEL, ylabel, title, legend_loc=legend_loc)
    ax.set_xlim(*xlim)
    if ylim is not None:
        ax.set_ylim(*ylim)
    for x, text in vlines:
        ax.axvline(x, color="grey", lw=0.7, ls=":")
        if text:
            ax.text(x, ax.get_ylim()[0], " " + text, fontsize=7, color="grey", va="bottom")
    return ax


def collective_colors(n):
    """``n`` colours from the viridis map (one per collective of a performance map).

    Parameters
    ----------
    n : int
        Number of colours.

    Returns
    -------
    list of tuple
        RGBA colours, at least one.
    """
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, max(n, 1))]


def map_curves(x, values, collectives, ylabel, title=None, ax=None, xlabel=LAMBDA_LABEL, ylim=None,
               label_fmt=r"$\theta_0$ = {:.0f}$^\circ$", style=None, legend_loc="best"):
    """One curve per collective of a performance map: values[i, j] against x[j] (NaN gaps are left blank).

    Parameters
    ----------
    x : array_like
        Horizontal values, shape (m,) (default label: tip speed ratio lambda_inf [-]).
    values : array_like
        Shape (n, m): row i at collective i.
    collectives : sequence of float
        Collective pitch of each row [rad] (labelled in degrees).
    ylabel : str
        Vertical-axis label.
    title : str, optional
        Axes title (None: none).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    xlabel : str, optional
        Horizontal-axis label.
    ylim : tuple of float, optional
        Vertical range (None: automatic).
    label_fmt : str, optional
        Format of each curve's label, given the collective in degrees.
    style : dict, optional
        ``ax.plot`` keywords overriding the default (colour from viridis, small dots).
    legend_loc : str, optional
        A matplotlib location or "outside" (beside the axes, never over the peaks).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    cols = collective_colors(len(collectives))
    for i, th in enumerate(collectives):
        st = dict(color=cols[i], marker=".", markersize=3)
        st.update(style or {})
        ax.plot(x, values[i], label=label_fmt.format(math.degrees(th)), **st)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.set_xlim(left=0)
    if ylim is not None:
        ax.set_ylim(*ylim)
    if legend_loc == "outside":  # beside the axes: never over the curves' peaks
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=1, borderaxespad=0.0)
    else:
        ax.legend(fontsize=7, loc=legend_loc, ncol=2)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def fm_curves(curves, xlabel, title=None, ax=None, ylim=(0.0, 1.0), hlines=(), legend_loc="lower right"):
    """Figure-of-merit curves with optional horizontal reference lines.

    Parameters
    ----------
    curves : list of tuple
        (x, FM, label, style dict).
    xlabel : str
        Horizontal-axis label (e.g. the thrust coefficient).
    title : str, optional
        Axes title (None: none).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    ylim : tuple of float, optional
        FM range [-].
    hlines : sequence of tuple, optional
        (FM, text): a dotted horizontal line labelled ``text``.
    legend_loc : str, optional
        Matplotlib legend location.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = xy_curves(curves, (), _ax(ax), xlabel, "Figure of merit, FM", title, legend_loc=legend_loc)
    ax.set_ylim(*ylim)
    ax.set_xlim(left=0)
    for y, text in hlines:
        ax.axhline(y, color="grey", lw=0.7, ls=":")
        ax.text(ax.get_xlim()[0], y, " " + text, fontsize=7, color="grey", va="bottom")
    return ax


def design_comparison(r, designs, cl_limit=None, title=None, condition="hover"):
    """Three stacked panels for optimiser comparisons: pitch [deg], chord/R, and cl at a condition.

    Equal upper and lower chords are drawn as one line labelled "upper = lower".

    Parameters
    ----------
    r : array_like
        Radial stations r/R [-] of the pitch and chord.
    designs : list of dict
        Keys ``label``, ``style`` (``ax.plot`` keywords), ``pitch_upper``, ``pitch_lower`` [rad],
        ``chord_upper``, ``chord_lower`` (c/R [-]) and optionally ``cl_upper``, ``cl_lower`` [-] (at
        the condition) on the stations ``r_cl`` (default ``r``).
    cl_limit : sequence of tuple, optional
        (cl, text): dotted horizontal lines on the cl panel (e.g. Cl_max).
    title : str, optional
        Title of the top panel.
    condition : str, optional
        Name of the condition in the axis labels ("hover").

    Returns
    -------
    matplotlib.figure.Figure
        The three-panel figure.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(6.6, 9.6), sharex=True)
    for d in designs:
        st = dict(d.get("style", {}))
        axes[0].plot(r, np.degrees(d["pitch_upper"]), label=f"{d['label']} upper", color=COLORS["upper"], **st)
        axes[0].plot(r, np.degrees(d["pitch_lower"]), label=f"{d['label']} lower", color=COLORS["lower"], **st)
        if np.allclose(d["chord_upper"], d["chord_lower"], rtol=1e-9, atol=0.0):
            # one planform for both rotors: one line, said so (two coincident lines hide each other)
            axes[1].plot(r, d["chord_upper"], label=f"{d['label']} upper = lower", color="tab:purple", **st)
        else:
            axes[1].plot(r, d["chord_upper"], label=f"{d['label']} upper", color=COLORS["upper"], **st)
            axes[1].plot(r, d["chord_lower"], label=f"{d['label']} lower", color=COLORS["lower"], **st)
        if "cl_upper" in d:
            rc = d.get("r_cl", r)
            axes[2].plot(rc, d["cl_upper"], label=f"{d['label']} upper", color=COLORS["upper"], **st)
            axes[2].plot(rc, d["cl_lower"], label=f"{d['label']} lower", color=COLORS["lower"], **st)
    axes[0].set_ylabel(f"Blade pitch at the {condition} trim [deg]")
    axes[1].set_ylabel("Chord, c/R")
    axes[2].set_ylabel(f"Lift coefficient at {condition}, $C_l$")
    if cl_limit is not None:
        for y, text in cl_limit:
            axes[2].axhline(y, color="grey", lw=0.8, ls=":")
            axes[2].text(r[0], y, " " + text, fontsize=7, color="grey", va="bottom")
    axes[2].set_xlabel(R_LABEL)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        ax.set_xlim(0, 1)
    if title:
        axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def efficiency_comparison(x, curves, ylabel, title=None, ax=None, ylim=(0.0, 1.0), reference=None, diff_ax=None):
    """Curves (x, y, label, style) of an efficiency against tip speed ratio. With ``reference`` (the
    index of one curve) and ``diff_ax``, the differences to that curve are drawn there as well
    (curves a few points apart are hard to tell apart on the full scale).

    Parameters
    ----------
    x : array_like
        Unused (each curve carries its own x); kept for the callers.
    curves : list of tuple
        (x, efficiency, label, style dict), x the tip speed ratio lambda_inf [-].
    ylabel : str
        Vertical-axis label.
    title : str, optional
        Axes title (None: none).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    ylim : tuple of float, optional
        Efficiency range [-].
    reference : int, optional
        Index in ``curves`` of the curve the differences are taken to.
    diff_ax : matplotlib.axes.Axes, optional
        Axes for the differences (with ``reference``; None: not drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The main axes.
    """
    ax = xy_curves([(xx, y, lab, st) for xx, y, lab, st in curves], (), _ax(ax), LAMBDA_LABEL, ylabel, title,
                   legend_loc="lower right")
    ax.set_ylim(*ylim)
    ax.set_xlim(left=0)
    if reference is not None and diff_ax is not None:
        ref = np.asarray(curves[reference][1], dtype=float)
        for k, (xx, y, lab, st) in enumerate(curves):
            if k != reference:
                diff_ax.plot(xx, np.asarray(y, dtype=float) - ref, label=lab, **st)
        diff_ax.axhline(0.0, color=curves[reference][3].get("color", "k"), lw=0.8,
                        ls=curves[reference][3].get("ls", "-"), label=curves[reference][2])
        diff_ax.set_ylabel(f"difference to {curves[reference][2]}")
        diff_ax.set_xlabel(LAMBDA_LABEL)
        diff_ax.grid(True, alpha=0.3)
        diff_ax.set_xlim(left=0)
        diff_ax.legend(fontsize=7, loc="best")
    return ax
