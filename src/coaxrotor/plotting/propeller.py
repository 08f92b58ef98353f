"""Figures of propellers in axial flight, from result objects only (each function takes ``ax``
or ``axes`` and returns them)."""

from __future__ import annotations


import numpy as np

from . import MEASURED_STYLE, _ax, new_axes  # noqa: F401  (new_axes re-exported for callers)

PALETTE = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray")
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")


def performance_panels(axes, sweeps, measured=(), title=None):
    """CT_prop, CP_prop and efficiency against J on three axes (propeller conventions, n in rev/s).

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        Three axes: CT_prop, CP_prop, efficiency.
    sweeps : list of tuple
        Predicted curves (PropellerSweep, label, color); efficiency blank where CT_prop <= 0.
    measured : list of tuple, optional
        (points, label, color, marker), ``points`` a list of MeasuredPropellerPoint.
    title : str, optional
        Title over the middle panel (None: none).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        ``axes``.
    """
    ax_ct, ax_cp, ax_eta = axes
    for sw, label, color in sweeps:
        ok = np.isfinite(sw.CT_prop)
        eta = np.where(sw.CT_prop > 0, sw.efficiency, np.nan)
        ax_ct.plot(sw.J[ok], sw.CT_prop[ok], "-", color=color, label=label)
        ax_cp.plot(sw.J[ok], sw.CP_prop[ok], "-", color=color, label=label)
        ax_eta.plot(sw.J[ok], eta[ok], "-", color=color, label=label)
    for pts, label, color, marker in measured:
        J = np.array([p.J for p in pts])
        ax_ct.plot(J, [p.CT_prop for p in pts], marker=marker, color=color, label=label, **MEASURED_STYLE)
        ax_cp.plot(J, [p.CP_prop for p in pts], marker=marker, color=color, label=label, **MEASURED_STYLE)
        eta = np.array([p.measured_efficiency for p in pts])
        keep = eta > 0
        ax_eta.plot(J[keep], eta[keep], marker=marker, color=color, label=label, **MEASURED_STYLE)
    ax_ct.set_ylabel(r"Thrust coefficient $C_T = T/(\rho n^2 D^4)$")
    ax_cp.set_ylabel(r"Power coefficient $C_P = P/(\rho n^3 D^5)$")
    ax_eta.set_ylabel(r"Efficiency $\eta = J C_T / C_P$")
    ax_eta.set_ylim(0.0, 1.0)
    ax_ct.axhline(0.0, color="k", lw=0.5)
    for a in axes:
        a.set_xlabel("Advance ratio J = V/(nD)")
        a.grid(True, alpha=0.3)
        a.set_xlim(left=0)
    ax_ct.legend(fontsize=7, loc="best")
    if title:
        ax_cp.set_title(title, fontsize=10)
    return axes


def efficiency_comparison(curves, ax=None, xlabel="Advance ratio J = V/(nD)", title=None, ylim=(0.0, 1.0)):
    """Propulsive-efficiency curves.

    Parameters
    ----------
    curves : list of tuple
        (x, eta, label, style dict), eta the efficiency [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    xlabel : str, optional
        Horizontal-axis label (default the advance ratio J).
    title : str, optional
        Axes title (None: none).
    ylim : tuple of float, optional
        Efficiency range (None or empty: automatic).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for x, eta, label, style in curves:
        ax.plot(x, eta, label=label, **style)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(r"Propulsive efficiency $\eta$")
    ax.grid(True, alpha=0.3)
    if ylim:
        ax.set_ylim(*ylim)
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def contra_swirl(result, ax=None, title=None):
    """Swirl along the span of a contra-rotating pair (a CoaxialResult, front = upper): left by the
    front rotor (2 u_t), arriving at the rear rotor, and left behind the rear rotor (all in Omega R
    units, positive in the front rotor's sense).

    Parameters
    ----------
    result : CoaxialResult
        The pair's solution (front = upper, rear = lower).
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
    # drawn wide under the arriving swirl: with little contraction the two nearly coincide
    ax.plot(result.upper.r, result.upper_outgoing_swirl, "-", color="tab:red", lw=3.0, alpha=0.5,
            label="behind the front rotor")
    ax.plot(result.lower.r, result.lower_incoming_swirl, "--", color="tab:orange", label="arriving at the rear rotor")
    ax.plot(result.lower.r, result.lower_outgoing_swirl, "-", color="tab:blue", label="behind the rear rotor (residual)")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("Non-dimensional radial position, r")
    ax.set_ylabel(r"Swirl velocity $v_\theta / (\Omega R)$")
    ax.set_xlim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def curve_family(ax, curves, points=(), xlabel="", ylabel="", title=None):
    """Generic x-y family of curves and small open-marker points.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on.
    curves : list of tuple
        (x, y, label, style dict).
    points : list of tuple, optional
        (x, y, label, marker, color).
    xlabel, ylabel : str, optional
        Axis labels.
    title : str, optional
        Axes title (None: none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    for x, y, label, style in curves:
        ax.plot(x, y, label=label, **style)
    for x, y, label, marker, color in points:
        ax.plot(x, y, marker=marker, color=color, label=label, linestyle="none", markersize=3.5,
                markerfacecolor="none", alpha=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def error_bars(ax, names, values, floor=None, ylabel="", title=None, color="tab:blue"):
    """Bar chart of RMS errors per data set with an optional floor line (non-finite values drawn as 0).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on.
    names : sequence of str
        Data-set names (the bars' labels).
    values : array_like
        RMS error of each data set (in the unit of ``ylabel``, e.g. % of the measured value).
    floor : float, optional
        Height of the dashed "issue 6 floor" line (None: none).
    ylabel : str, optional
        Vertical-axis label.
    title : str, optional
        Axes title (None: none).
    color : str, optional
        Bar colour.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    x = np.arange(len(names))
    vals = np.asarray(values, dtype=float)
    ax.bar(x, np.where(np.isfinite(vals), vals, 0.0), color=color)
    if floor is not None:
        ax.axhline(floor, color="k", ls="--", lw=1, label="issue 6 floor")
        ax.legend(fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels(names, rotation=45, ha="right", fontsize=7)
    ax.set_ylabel(ylabel)
    ax.grid(True, axis="y", alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)
    return ax
