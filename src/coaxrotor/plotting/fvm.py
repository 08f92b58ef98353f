"""Figures of free-vortex wake results (coaxrotor.fvm). Each function takes results (never runs a
solver), draws into ``ax`` (created if None) and returns the Axes."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np

from . import COLORS, MEASURED_STYLE

ROTOR_COLORS = (COLORS["upper"], COLORS["lower"])
ROTOR_NAMES = ("upper", "lower")


def _ax(ax, projection=None, figsize=(6.4, 4.6)):
    if ax is None:
        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(111, projection=projection)
    return ax


def _rotor_label(wake, i, single):
    return "rotor" if single else ROTOR_NAMES[int(wake.filament_rotor[i])]


def wake_side_view(wake, ax=None, title=None, free_only=False, show_root=True, azimuth_window=None):
    """Side view (x-z plane, lengths over R) of the trailed filaments, coloured by rotor, with the
    rotor planes. ``azimuth_window`` (deg): only markers within +-window of the x-z plane (both
    sides), which shows the tip-vortex cross-sections like a flow-visualisation slice; None draws
    the whole filaments projected.

    Parameters
    ----------
    wake : WakeGeometry
        A wake snapshot (:class:`~coaxrotor.fvm.results.WakeGeometry`; positions [m], shown over R).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    title : str, optional
        Axes title (None: none).
    free_only : bool, optional
        Only the free part of the wake (ages up to ``wake.free_ages``); False: the far wake too.
    show_root : bool, optional
        Draw the inboard (root and intermediate) filaments as well as the tip vortices.
    azimuth_window : float, optional
        Half-width of the slice about the x-z plane [deg] (None: whole filaments projected).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    R = wake.radius
    single = len(wake.rotor_planes) == 1
    tip = wake.filament_radius >= np.max(wake.filament_radius) - 1e-9
    seen = set()
    n_age = wake.free_ages + 1 if free_only else wake.filaments.shape[1]
    for i in range(wake.filaments.shape[0]):
        if not show_root and not tip[i]:
            continue
        p = wake.filaments[i, :n_age] / R
        rot = int(wake.filament_rotor[i])
        lab = _rotor_label(wake, i, single) + (" tip vortices" if tip[i] else " inboard filaments")
        kw = dict(color=ROTOR_COLORS[rot] if not single else COLORS["single"], lw=0.8 if tip[i] else 0.5,
                  alpha=1.0 if tip[i] else 0.45, label=None if lab in seen else lab)
        seen.add(lab)
        if azimuth_window is None:
            ax.plot(p[:, 0], p[:, 2], **kw)
        else:
            ang = np.degrees(np.arctan2(p[:, 1], p[:, 0]))
            sel = (np.abs(ang) < azimuth_window) | (np.abs(np.abs(ang) - 180.0) < azimuth_window)
            kw.pop("lw")
            ax.plot(p[sel, 0], p[sel, 2], linestyle="none", marker="o", markersize=2.5, **kw)
    for k, z in enumerate(wake.rotor_planes):
        ax.plot([-1, 1], [z / R, z / R], color="k", lw=2.0 if not single else 2.5)
    ax.set_xlabel("x / R")
    ax.set_ylabel("z / R")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def wake_3d(wake, ax=None, title=None, free_only=True, elevation=18.0, azimuth=-60.0):
    """Perspective view of the trailed filaments and blades (lengths over R).

    Parameters
    ----------
    wake : WakeGeometry
        A wake snapshot (:class:`~coaxrotor.fvm.results.WakeGeometry`; positions [m], shown over R).
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes (``projection="3d"``) to draw on (None: a new figure and 3-D axes).
    title : str, optional
        Axes title (None: none).
    free_only : bool, optional
        Only the free part of the wake (default True).
    elevation : float, optional
        View elevation [deg].
    azimuth : float, optional
        View azimuth [deg].

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn on.
    """
    ax = _ax(ax, projection="3d", figsize=(6.4, 6.4))
    R = wake.radius
    single = len(wake.rotor_planes) == 1
    tip = wake.filament_radius >= np.max(wake.filament_radius) - 1e-9
    n_age = wake.free_ages + 1 if free_only else wake.filaments.shape[1]
    for i in range(wake.filaments.shape[0]):
        p = wake.filaments[i, :n_age] / R
        rot = int(wake.filament_rotor[i])
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=ROTOR_COLORS[rot] if not single else COLORS["single"],
                lw=0.7 if tip[i] else 0.4, alpha=1.0 if tip[i] else 0.4)
    for b in range(wake.blades.shape[0]):
        q = wake.blades[b] / R
        ax.plot(q[:, 0], q[:, 1], q[:, 2], color="k", lw=2.5)
    ax.set_xlabel("x / R", fontsize=8)
    ax.set_ylabel("y / R", fontsize=8)
    ax.set_zlabel("z / R", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_xticks([-1, 0, 1])
    ax.set_yticks([-1, 0, 1])
    ax.view_init(elev=elevation, azim=azimuth)
    zmin = float(np.min(wake.filaments[:, :n_age, 2])) / R
    ax.set_xlim(-1.1, 1.1)
    ax.set_ylim(-1.1, 1.1)
    ax.set_zlim(zmin, 0.2)
    try:
        ax.set_box_aspect((2.2, 2.2, 0.2 - zmin))
    except AttributeError:  # pragma: no cover - old matplotlib
        pass
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def tip_vortex_trajectory(wake, ax=None, title=None, revolutions=None, one_blade=False, legend_loc="lower left"):
    """Radius against axial position of every tip vortex (both over R), coloured by rotor, with the
    rotor planes: the wake contraction. ``revolutions`` limits the wake age shown; ``one_blade``
    draws only the first blade's tip vortex of each rotor (readable for many blades), with a
    marker at every completed revolution of wake age.

    Parameters
    ----------
    wake : WakeGeometry
        A wake snapshot (:class:`~coaxrotor.fvm.results.WakeGeometry`; positions [m], shown over R).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    title : str, optional
        Axes title (None: none).
    revolutions : float, optional
        Wake age shown [revolutions] (None: the whole free wake).
    one_blade : bool, optional
        Only blade 0's tip vortex of each rotor, with a dot at every revolution of age.
    legend_loc : str, optional
        A matplotlib location or "below" (outside the axes).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    R = wake.radius
    single = len(wake.rotor_planes) == 1
    tip = wake.filament_radius >= np.max(wake.filament_radius) - 1e-9
    n_rev = round(2 * math.pi / wake.step_angle)
    n_age = wake.free_ages + 1 if revolutions is None else min(wake.free_ages + 1, int(revolutions * n_rev) + 1)
    seen = set()
    for i in np.nonzero(tip)[0]:
        rot = int(wake.filament_rotor[i])
        if one_blade and int(wake.filament_blade[i]) != 0:
            continue
        p = wake.filaments[i, :n_age] / R
        label = "rotor tip vortices" if single else f"{ROTOR_NAMES[rot]} tip vortices"
        color = ROTOR_COLORS[rot] if not single else COLORS["single"]
        if one_blade:
            label = label.replace("vortices", "vortex, one blade (dots: each revolution of age)")
            ax.plot(np.hypot(p[:, 0], p[:, 1]), p[:, 2], color=color, lw=1.2, label=label)
            ax.plot(np.hypot(p[::n_rev, 0], p[::n_rev, 1]), p[::n_rev, 2], color=color, ls="none", marker="o", ms=4)
        else:
            ax.plot(np.hypot(p[:, 0], p[:, 1]), p[:, 2], color=color, marker=".", ms=2, lw=0.8,
                    label=None if label in seen else label)
        seen.add(label)
    for k, z in enumerate(wake.rotor_planes):
        ax.axhline(z / R, color="k", lw=0.8, ls="--", label="rotor planes" if k == 0 else None)
    ax.set_xlabel("tip-vortex radius r / R")
    ax.set_ylabel("z / R")
    rmax = max((float(np.max(np.hypot(wake.filaments[i, :n_age, 0], wake.filaments[i, :n_age, 1]))) / R
                for i in np.nonzero(tip)[0]), default=1.0)  # fmt: skip
    ax.set_xlim(0.4, min(1.5, max(1.05, rmax + 0.03)))
    ax.grid(True, alpha=0.3)
    if legend_loc == "below":  # outside the axes, under the x label: covers no data
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3, frameon=False)
    else:
        ax.legend(fontsize=7, loc=legend_loc, framealpha=0.9)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def spanwise_curves(curves, ylabel, ax=None, title=None, xlim=(0.0, 1.0), vlines=()):
    """Spanwise distributions with optional dotted vertical lines.

    Parameters
    ----------
    curves : list of tuple
        (r, values, label, style dict), r the radial station r/R [-].
    ylabel : str
        Vertical-axis label.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    title : str, optional
        Axes title (None: none).
    xlim : tuple of float, optional
        Range of r [-].
    vlines : sequence of float, optional
        r of dotted vertical lines (e.g. the wake boundary r_c).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    for r, v, label, style in curves:
        ax.plot(r, v, label=label, **style)
    for x in vlines:
        ax.axvline(x, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("Non-dimensional radial position, r")
    ax.set_ylabel(ylabel)
    ax.set_xlim(*xlim)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def performance_polar(solutions_by_label, measured=(), ax=None, title=None):
    """Thrust against power (the paper's axes: CP horizontal, CT vertical).

    Parameters
    ----------
    solutions_by_label : dict
        label -> (list of FVMSolution, style dict), drawn as lines through the solutions' (CP, CT)
        [-] (solutions with a non-finite CP left out).
    measured : list of tuple, optional
        (CT array, CP array, label, marker, color), drawn as open markers.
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
    for label, (sols, style) in solutions_by_label.items():
        ok = [s for s in sols if np.isfinite(s.CP)]
        ax.plot([s.CP for s in ok], [s.CT for s in ok], label=label, **style)
    for ct, cp, label, marker, color in measured:
        ax.plot(cp, ct, marker=marker, color=color, label=label, **MEASURED_STYLE)
    ax.set_xlabel(r"Power coefficient, $C_P$")
    ax.set_ylabel(r"Thrust coefficient, $C_T$")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def convergence_history(solution, ax=None, title=None):
    """Revolution-averaged CT of every rotor during the time march (and the system and the trim target).

    Parameters
    ----------
    solution : FVMSolution
        A free-wake solution (its rotors' ``CT_history`` and ``target_CT``).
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
    single = len(solution.rotors) == 1
    for i, r in enumerate(solution.rotors):
        n = np.arange(1, r.CT_history.size + 1)
        ax.plot(n, r.CT_history, marker=".", color=COLORS["single"] if single else ROTOR_COLORS[i],
                label="rotor" if single else ROTOR_NAMES[i])
    if not single:
        tot = solution.rotors[0].CT_history + solution.rotors[1].CT_history
        ax.plot(np.arange(1, tot.size + 1), tot, marker=".", color=COLORS["coaxial"], label="system")
    if solution.target_CT is not None:
        ax.axhline(solution.target_CT, color="k", ls="--", lw=0.8, label="target")
    ax.set_xlabel("revolution")
    ax.set_ylabel(r"revolution-averaged $C_T$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def refinement(steps_deg, errors_by_label, ax=None, title=None, reference_orders=(1, 2)):
    """Error against step size on log axes with reference slopes (step-refinement studies).

    Parameters
    ----------
    steps_deg : array_like
        Step sizes Delta psi = Delta zeta [deg].
    errors_by_label : dict
        label -> maximum marker-position errors at ``steps_deg`` (in the unit of the study, e.g. over R).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure and axes).
    title : str, optional
        Axes title (None: none).
    reference_orders : sequence of int, optional
        Orders p of the dotted reference lines error ~ step^p (from the largest error at the first step).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _ax(ax)
    steps = np.asarray(steps_deg, dtype=float)
    for label, err in errors_by_label.items():
        ax.loglog(steps, err, marker="o", label=label)
    e0 = max(float(np.max(e)) for e in errors_by_label.values())
    for p in reference_orders:
        ax.loglog(steps, e0 * (steps / steps[0]) ** p, color="0.6", ls=":", lw=0.8)
        ax.text(steps[-1], e0 * (steps[-1] / steps[0]) ** p, f" order {p}", fontsize=7, color="0.4")
    ax.set_xlabel(r"step $\Delta\psi = \Delta\zeta$ [deg]")
    ax.set_ylabel("maximum marker position error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return ax
