"""The paper's free-vortex-wake figures (9-19, 40-41) and the FVM's own verification studies.

An orchestration (I/O) module: it runs the solvers, writes PNG, CSV and VTK files and returns a
description of each figure for ``coaxrotor reproduce``. The physics lives in the other modules.

* Fig. 9: wake of Harrington's coaxial rotor 1 at system CT = 0.004, torque balanced.
* Figs. 10-11: FVM against Harrington's measured CT-CP, rotors 1 and 2, coaxial (torque balanced)
  and single rotor, the FVM trimmed to the measured thrusts.
* Figs. 12-19: spanwise inflow, thrust, torque and lift coefficient of the upper and lower rotor
  at CT = 0.004 from the BEMT (``coaxrotor.trim.trim_coaxial``, the paper's settings, r_c = 0.82)
  and the FVM.
* Figs. 40-41: wake of the MTR coaxial proprotor in hover (CT = 0.016) and axial flight
  (CT = 0.008, lambda_inf = 0.5).
* FVM-A: wake-length study; FVM-B: PC2B step refinement on the canonical problem.

Assumptions (written into the captions): Harrington's rotors as ``coaxrotor.cases.harrington``'s
"best" model (measured taper, root cut-outs, thick-section drag); the MTR as the design module's
ideal blades for hover and for axial flight (``coaxrotor.cases.mtr.hybrid``'s components: 5 blades
per rotor, net solidity 0.129, root cut-out 0.2, R = 5 m, Omega R = 206 m/s, separation 0.1 R),
flown at their BEMT design collectives, hover at ISA sea level and axial flight at 20,000 ft.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from ..fvm import FVMSettings, PredictorCorrector, make_integrator, solve_fvm, trim_fvm, trim_sweep_fvm
from ..fvm.canonical import PrescribedFieldProblem
from ..fvm.export import write_wake_vtk


@dataclass
class _Ctx:
    out: Path
    quick: bool
    progress: Callable[[str], None] | None = None
    items: list = field(default_factory=list)
    cache: dict = field(default_factory=dict)

    def settings(self, **changes) -> FVMSettings:
        return FVMSettings.quick(**changes) if self.quick else FVMSettings(**changes)

    def say(self, text):
        if self.progress:
            self.progress(text)

    def add(self, figure, title, caption, png, csv, **extra):
        d = dict(figure=figure, title=title, caption=caption, png=str(png), csv=str(csv))
        d.update({k: str(v) for k, v in extra.items()})
        self.items.append(d)


def _writers():
    from ..io.writers import provenance_lines, save_figure, write_csv

    return save_figure, write_csv, provenance_lines


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _wake_rows(wake):
    rows = []
    for i in range(wake.filaments.shape[0]):
        for l in range(wake.filaments.shape[1]):
            x, y, z = wake.filaments[i, l] / wake.radius
            rows.append([int(wake.filament_rotor[i]), int(wake.filament_blade[i]), round(float(wake.filament_radius[i]), 4),
                         l, round(math.degrees(l * wake.step_angle), 3), int(l <= wake.free_ages), x, y, z])
    return rows


WAKE_HEADER = ["rotor", "blade", "release_r", "age_index", "wake_age_deg", "free", "x_over_R", "y_over_R", "z_over_R"]


# ----------------------------------------------------------------------------------------- Fig. 9, 12-19
def harrington_ct0004(ctx: _Ctx):
    """Trimmed FVM (and BEMT) of Harrington rotor 1 at system CT = 0.004 (cached).

    The "best" rotor at 500 ft/s, torque balanced; the BEMT trim uses the "paper" BEMT settings.

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.

    Returns
    -------
    tuple
        (CoaxialRotor, FVMSolution, CoaxialResult of the BEMT trim), computed once per context.
    """
    if "h1" not in ctx.cache:
        from ..cases.harrington import bemt_settings, harrington_rotor, operating_point
        from ..trim import trim_coaxial

        co = harrington_rotor(1, "best")
        op = operating_point(500)
        fvm = trim_fvm(co, op, 0.004, ctx.settings())
        bemt = trim_coaxial(co, op, 0.004, "torque-balance", bemt_settings("paper"))
        ctx.cache["h1"] = (co, fvm, bemt)
    return ctx.cache["h1"]


def fig_9(ctx: _Ctx):
    """Fig. 9: the free-vortex wake of Harrington coaxial rotor 1 at CT = 0.004, torque balanced.

    A 3-D view, a side view of the tip-vortex cross-sections and the tip-vortex radius against
    descent; writes PNG, the marker positions as CSV and the wake as VTK.

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.
    """
    save_figure, write_csv, provenance_lines = _writers()
    plt = _plt()
    from ..plotting import fvm as P

    co, sol, _ = harrington_ct0004(ctx)
    fig = plt.figure(figsize=(15, 5.4))
    fig.subplots_adjust(wspace=0.35)
    ax1 = fig.add_subplot(1, 3, 1, projection="3d")
    P.wake_3d(sol.wake, ax=ax1, title="tip vortices and blades")
    ax2 = fig.add_subplot(1, 3, 2)
    P.wake_side_view(sol.wake, ax=ax2, free_only=True, show_root=False, azimuth_window=8.0,
                     title="tip-vortex cross-sections near the x-z plane")
    ax3 = fig.add_subplot(1, 3, 3)
    P.tip_vortex_trajectory(sol.wake, ax=ax3, revolutions=3,
                            title="tip-vortex radius: the upper wake contracts into the lower rotor")
    fig.suptitle(f"Fig. 9: FVM wake of Harrington coaxial rotor 1, CT = {sol.CT:.4f}, torque balanced", fontsize=10)
    png = save_figure(fig, ctx.out / "fvm_fig09_coaxial_wake.png")
    plt.close(fig)
    csv = write_csv(ctx.out / "fvm_fig09_coaxial_wake.csv", WAKE_HEADER, _wake_rows(sol.wake),
                    provenance_lines(extra={"case": "Harrington rotor 1 coaxial, 500 ft/s, CT 0.004 torque balance",
                                            "contraction_at_lower_rotor": f"{sol.wake_contraction:.4f}"}))
    vtk = write_wake_vtk(sol.wake, ctx.out / "fvm_fig09_coaxial_wake.vtp")
    ctx.add("Fig. 9", "Coaxial rotor wake from the free-vortex method",
            f"Harrington rotor 1 (measured taper, root cut-out 0.133), 500 ft/s, trimmed by the FVM to system "
            f"CT = {sol.CT:.4f} with CQu = CQl ({sol.message}); CTu/CTl = {sol.upper.CT / sol.lower.CT:.2f}. The "
            f"upper tip vortices contract to r = {sol.wake_contraction:.3f} R where they cross the lower rotor's plane "
            f"(paper: about 0.80; 0.82 used for the BEMT) and pass inside the lower rotor's wake, helicoidal "
            f"structure preserved. Geometry also as VTK PolyData ({vtk.name}) for ParaView.",
            png, csv, vtk=vtk)


SPANWISE = (
    ("inflow", "inflow_ratio", r"Inflow ratio, $\lambda$", "inflow"),
    ("dCT_dr", "dCT_dr", r"Thrust gradient, $dC_T/dr$", "thrust"),
    ("dCQ_dr", "dCQ_dr", r"Torque gradient, $dC_Q/dr$", "torque"),
    ("cl", "cl", r"Lift coefficient, $C_l$", "lift coefficient"),
)


def figs_12_19(ctx: _Ctx):
    """Figs. 12-19: spanwise inflow, dCT/dr, dCQ/dr and cl of the upper and lower rotor at
    CT = 0.004, BEMT against FVM (Harrington rotor 1, torque balance).

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.
    """
    save_figure, write_csv, provenance_lines = _writers()
    plt = _plt()
    from ..plotting import fvm as P

    co, sol, bemt = harrington_ct0004(ctx)
    number = 12
    for fvm_key, bemt_key, ylabel, word in SPANWISE:
        for name in ("upper", "lower"):
            f, b = getattr(sol, name), getattr(bemt, name)
            fig, ax = plt.subplots(figsize=(6.4, 4.6))
            P.spanwise_curves(
                [(b.r, getattr(b, bemt_key), f"BEMT (CT{name[0]} = {b.CT:.5f})", dict(color="k", lw=1.5)),
                 (f.r, getattr(f, fvm_key), f"FVM (CT{name[0]} = {f.CT:.5f})",
                  dict(color=P.ROTOR_COLORS[0 if name == "upper" else 1], marker="o", ms=3, lw=1.2))],
                ylabel, ax=ax, vlines=(co.wake_contraction,) if name == "lower" else (),
                title=f"Fig. {number}: {word}, {name} rotor, Harrington rotor 1, CT = 0.004, torque balance",
            )  # fmt: skip
            if fvm_key != "cl":  # from zero, or below it where a curve goes negative (root of Fig. 14)
                lowest = min(float(np.nanmin(getattr(f, fvm_key))), float(np.nanmin(getattr(b, bemt_key))))
                top = max(float(np.nanmax(getattr(f, fvm_key))), float(np.nanmax(getattr(b, bemt_key))))
                ax.set_ylim(bottom=min(0.0, lowest - 0.05 * (top - lowest)))
            stem = f"fvm_fig{number}_{name}_{fvm_key}"
            png = save_figure(fig, ctx.out / f"{stem}.png")
            plt.close(fig)
            rows = [["FVM", float(r), float(v)] for r, v in zip(f.r, getattr(f, fvm_key))]
            rows += [["BEMT", float(r), float(v)] for r, v in zip(b.r, getattr(b, bemt_key))]
            csv = write_csv(ctx.out / f"{stem}.csv", ["method", "r", fvm_key], rows, provenance_lines())
            ctx.add(f"Fig. {number}", f"Spanwise {word} of the {name} rotor: BEMT and FVM",
                    f"Harrington rotor 1 coaxial at system CT = 0.004 with torque balance (paper Figs. 12-19). FVM "
                    f"time averaged over the last revolution, trimmed in the free wake (collectives "
                    f"{math.degrees(sol.upper.collective):.2f} / {math.degrees(sol.lower.collective):.2f} deg); BEMT "
                    f"with the paper's settings (r_c = {co.wake_contraction:.2f}, Prandtl tip loss, one-way coupling; "
                    f"the dotted line marks r_c on the lower rotor). Same blades for both (measured taper, root "
                    f"cut-out 0.133, thick-section drag).", png, csv)
            number += 1


# ----------------------------------------------------------------------------------------- Figs. 10-11
def figs_10_11(ctx: _Ctx):
    """Figs. 10-11: FVM trimmed to Harrington's measured thrusts against the measured CT-CP,
    rotors 1 and 2, coaxial (torque balance) and the lower rotor alone, with the RMS CP error.

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.
    """
    save_figure, write_csv, provenance_lines = _writers()
    plt = _plt()
    from ..cases.harrington import harrington_rotor, load_measurements, operating_point, usable_measurements
    from ..plotting import fvm as P

    for number, fig_no in ((1, 10), (2, 11)):
        co = harrington_rotor(number, "best")
        meas = usable_measurements(number)
        rows, curves, measured, summary = [], {}, [], []
        for config, running, system, color in (("coaxial", "upper+lower", co, P.COLORS["coaxial"]),
                                               ("single", "lower only", co.lower, P.COLORS["lower only"])):
            pts = sorted((m for m in meas if m.configuration == config and m.rotors_running == running and m.CT > 0.001),
                         key=lambda m: m.CT)  # fmt: skip
            if ctx.quick:  # four points spread over the measured range
                pts = [pts[i] for i in np.unique(np.linspace(0, len(pts) - 1, 4).round().astype(int))]
            ctx.say(f"Fig. {fig_no}: {config} sweep over {len(pts)} points")
            sols = trim_sweep_fvm(system, operating_point(pts[0].tip_speed_ft_s), [m.CT for m in pts], ctx.settings())
            errs = []
            for m, s in zip(pts, sols):
                err = s.CP / m.CP - 1.0
                errs.append(err)
                rows.append([config, running, m.tip_speed_ft_s, m.CT, m.CP, s.CT, s.CP, err, int(s.converged),
                             math.degrees(s.rotors[0].collective),
                             math.degrees(s.rotors[1].collective) if s.is_coaxial else float("nan")])
            rms = float(np.sqrt(np.mean(np.square(errs))))
            summary.append(f"{config} {100 * rms:.1f}% RMS over {len(errs)} points")
            curves[f"FVM, {'coaxial (torque balance)' if config == 'coaxial' else 'single rotor'}"] = (
                sols, dict(color=color, marker="s", ms=4, lw=1.2))
        for m_set in ((("coaxial", "upper+lower"), "o", P.COLORS["coaxial"]), (("single", "lower only"), "^", P.COLORS["lower only"]),
                      (("single", "upper only"), "v", P.COLORS["upper only"])):  # fmt: skip
            (config, running), marker, color = m_set
            all_pts = [m for m in load_measurements(number) if m.configuration == config and m.rotors_running == running]
            if all_pts:
                measured.append((np.array([m.CT for m in all_pts]), np.array([m.CP for m in all_pts]),
                                 f"Harrington {running}, {all_pts[0].tip_speed_ft_s:g} ft/s", marker, color))
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        P.performance_polar(curves, measured, ax=ax,
                            title=f"Fig. {fig_no}: FVM against measured thrust and power, Harrington rotor {number}")
        png = save_figure(fig, ctx.out / f"fvm_fig{fig_no}_harrington{number}_ct_cp.png")
        plt.close(fig)
        csv = write_csv(ctx.out / f"fvm_fig{fig_no}_harrington{number}_ct_cp.csv",
                        ["configuration", "rotors_running", "tip_speed_ft_s", "CT_measured", "CP_measured", "CT_fvm",
                         "CP_fvm", "CP_relative_error", "trim_converged", "collective_upper_or_single_deg",
                         "collective_lower_deg"], rows, provenance_lines())
        ctx.add(f"Fig. {fig_no}", f"FVM against Harrington's measured CT-CP, rotor {number}",
                f"The FVM trimmed to each measured thrust as flown (torque balance for the coaxial, the lower rotor "
                f"alone for the single-rotor set; the upper-only set is the same rotor) and its power compared: "
                f"{'; '.join(summary)}. Harrington's 'best' model (measured planform, root cut-out, thick-section "
                f"drag fitted once per rotor). {'Quick settings (15 deg steps, 6 revolutions of wake).' if ctx.quick else ''}",
                png, csv)


# ----------------------------------------------------------------------------------------- Figs. 40-41
def figs_40_41(ctx: _Ctx):
    """Figs. 40-41: the free-vortex wake of the MTR coaxial proprotor in hover (CT = 0.016)
    and axial flight (CT = 0.008, lambda_inf = 0.5), at the ideal designs' BEMT collectives.

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.
    """
    save_figure, write_csv, provenance_lines = _writers()
    plt = _plt()
    from ..cases import mtr
    from ..plotting import fvm as P

    _, hover_design, axial_design = mtr.hybrid()
    cases = (
        (40, "hover", hover_design, mtr.hover_operating(), {}),
        (41, "axial flight", axial_design, mtr.axial_operating(mtr.AXIAL_CLIMB_RATIO),
         dict(wake_revolutions=4.0 if ctx.quick else 6.0, free_wake_revolutions=3.0 if ctx.quick else 4.0)),
    )  # fmt: skip
    for fig_no, name, design, op, changes in cases:
        ctx.say(f"Fig. {fig_no}: MTR {name}")
        co = design.coaxial
        sol = solve_fvm(co, op, (design.collective_upper, design.collective_lower), ctx.settings(**changes))
        imbalance = (sol.upper.CQ - sol.lower.CQ) / (0.5 * (sol.upper.CQ + sol.lower.CQ))
        fig = plt.figure(figsize=(12, 6.0))
        grid = fig.add_gridspec(1, 2, width_ratios=(1.0, 1.0), wspace=0.25)
        ax1 = fig.add_subplot(grid[0, 0], projection="3d")
        P.wake_3d(sol.wake, ax=ax1, title="tip and inboard vortices, blades (free wake)")
        ax2 = fig.add_subplot(grid[0, 1])
        # one blade's tip vortex per rotor, radius against descent: the contraction and the spacing
        # of the turns stay readable with 5 blades per rotor (all blades' markers bunch into rings)
        # hover: the first two revolutions of age (older turns of a 2 x 5-bladed hover wake pair and
        # break up, which the 3-D view shows); axial flight: the whole free wake
        revs = 2.0 if fig_no == 40 else None
        P.tip_vortex_trajectory(sol.wake, ax=ax2, one_blade=True, revolutions=revs, legend_loc="below",
                                title="tip-vortex trajectories: radius against descent ("
                                + ("first 2 revolutions of age)" if revs else "free wake)"))
        fig.suptitle(f"Fig. {fig_no}: FVM wake of the MTR coaxial proprotor in {name} "
                     f"(CT = {sol.CT:.4f}, lambda_inf = {sol.climb_ratio:.2f})", fontsize=10)
        stem = f"fvm_fig{fig_no}_mtr_{name.split()[0]}_wake"
        png = save_figure(fig, ctx.out / f"{stem}.png")
        plt.close(fig)
        csv = write_csv(ctx.out / f"{stem}.csv", WAKE_HEADER, _wake_rows(sol.wake),
                        provenance_lines(extra={"case": f"MTR ideal design for {name}, CT {design.target_CT}",
                                                "contraction_at_lower_rotor": f"{sol.wake_contraction:.4f}"}))
        vtk = write_wake_vtk(sol.wake, ctx.out / f"{stem}.vtp")
        ctx.add(f"Fig. {fig_no}", f"MTR coaxial proprotor wake in {name} (FVM)",
                f"Representative FVM wake of the MTR's coaxial proprotor: the design module's ideal blades for this "
                f"condition (coaxrotor.cases.mtr: {'hover, CT 0.016, r_c 0.82' if fig_no == 40 else 'axial flight, CT 0.008, lambda_inf 0.5, r_c 0.95'}; "
                f"5 blades per rotor, net solidity 0.129, root cut-out 0.2, R = 5 m, Omega R = 206 m/s, separation "
                f"0.1 R) flown at the BEMT design collectives ({math.degrees(design.collective_upper):.1f} / "
                f"{math.degrees(design.collective_lower):.1f} deg): FVM CT = {sol.CT:.4f} (CTu {sol.upper.CT:.4f}, CTl "
                f"{sol.lower.CT:.4f}), torque imbalance {100 * imbalance:+.1f}%, {sol.message}. Upper wake radius at the "
                f"lower rotor {sol.wake_contraction:.3f} R, developed {sol.far_wake_contraction:.3f} R (paper: 0.82 in "
                f"hover, 0.95 in axial flight; momentum theory gives about 0.99 at lambda_inf = 0.5). VTK: {vtk.name}.",
                png, csv, vtk=vtk)


# ----------------------------------------------------------------------------------------- verification
def wake_length_study(rotor, operating, collectives, lengths, settings: FVMSettings):
    """CT and CP against the wake length (total revolutions), with and without a far wake.

    Parameters
    ----------
    rotor : Rotor or CoaxialRotor
        The rotor.
    operating : OperatingPoint
        Rotor speed and air.
    collectives : float or tuple of float
        Collective(s) [rad] (upper, lower for a coaxial), held fixed.
    lengths : sequence of float
        Free-wake lengths [revolutions]; each is run without a far wake and with a prescribed far
        wake of as many revolutions again.
    settings : FVMSettings
        The base settings (wake lengths and revolution limits replaced).

    Returns
    -------
    list of list
        Rows (free revolutions, total revolutions, CT, CP, wake contraction r_c, converged 0/1).
    """
    rows = []
    for n_free in lengths:
        for far in (0.0, float(n_free)):
            st = settings.replace(free_wake_revolutions=float(n_free), wake_revolutions=float(n_free) + far,
                                  min_revolutions=max(settings.effective_min_revolutions, n_free + far + 1.0),
                                  max_revolutions=max(settings.max_revolutions, n_free + far + 3.0))
            sol = solve_fvm(rotor, operating, collectives, st)
            rows.append([float(n_free), float(n_free + far), sol.CT, sol.CP, sol.wake_contraction, int(sol.converged)])
    return rows


def fvm_a_wake_length(ctx: _Ctx):
    """FVM-A: CT and CP of Harrington coaxial rotor 1 (fixed at its CT = 0.004 collectives)
    against the free-wake length, with and without a prescribed far wake (:func:`wake_length_study`).

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.
    """
    save_figure, write_csv, provenance_lines = _writers()
    plt = _plt()
    from ..cases.harrington import harrington_rotor, operating_point

    co = harrington_rotor(1, "best")
    _, sol, _ = harrington_ct0004(ctx)
    coll = (sol.upper.collective, sol.lower.collective)
    lengths = (1, 2, 4) if ctx.quick else (1, 2, 4, 6, 8)
    ctx.say("FVM-A: wake-length study")
    rows = wake_length_study(co, operating_point(500), coll, lengths, ctx.settings())
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for far, style, label in ((False, dict(color="tab:red", marker="o"), "truncated free wake"),
                              (True, dict(color="tab:blue", marker="s"), "free wake + prescribed far wake of equal length")):
        sel = [r for r in rows if (r[1] > r[0]) == far]
        ax[0].plot([r[0] for r in sel], [r[2] for r in sel], label=label, **style)
        ax[1].plot([r[0] for r in sel], [r[3] for r in sel], label=label, **style)
    for a, yl in zip(ax, (r"system $C_T$", r"system $C_P$")):
        a.set_xlabel("free-wake length [revolutions]")
        a.set_ylabel(yl)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("FVM-A: wake-length study, Harrington coaxial rotor 1 at fixed collectives", fontsize=10)
    png = save_figure(fig, ctx.out / "fvm_wake_length.png")
    plt.close(fig)
    csv = write_csv(ctx.out / "fvm_wake_length.csv", ["free_revolutions", "total_revolutions", "CT", "CP",
                                                       "contraction", "converged"], rows, provenance_lines())
    ctx.add("FVM-A", "Wake-length study",
            f"Harrington coaxial rotor 1 at the collectives that trim CT = 0.004 "
            f"({math.degrees(coll[0]):.2f}/{math.degrees(coll[1]):.2f} deg). A truncated wake loses the induced "
            f"velocity of the missing vortex cylinder and its end rolls up like a starting vortex; the prescribed far "
            f"wake (helix frozen in shape, descending at the momentum slipstream speed V + 2 v_i) supplies the rest of "
            f"the cylinder, so CT and CP settle with a shorter free wake.", png, csv)


def pc2b_step_refinement(steps_per_rev=(18, 36, 72, 144), schemes=None):
    """Maximum marker error after one revolution on the canonical problem for each scheme.

    The problem is :class:`~coaxrotor.fvm.canonical.PrescribedFieldProblem` (markers released at
    R = 1 m in an analytic field, exact solution known).

    Parameters
    ----------
    steps_per_rev : sequence of int, optional
        Steps per revolution of each run (step 360/n deg).
    schemes : dict, optional
        label -> callable returning a fresh integrator (None: Euler and the predictor-correctors
        PC2B c = 1/8, 1/16, PC2C, inertial and rotating frame).

    Returns
    -------
    tuple
        (step sizes [deg] as numpy.ndarray, {label: maximum marker position errors [m]}).
    """
    if schemes is None:
        schemes = {"Euler": lambda: make_integrator("euler"),
                   "PC2B c = 1/8 (published), inertial": lambda: PredictorCorrector(1 / 8),
                   "PC2B c = 1/16, inertial": lambda: PredictorCorrector(1 / 16),
                   "PC2C (c = 0), inertial": lambda: PredictorCorrector(0.0),
                   "PC2B c = 1/16, rotating frame": lambda: PredictorCorrector(1 / 16, "rotating"),
                   "PC2C, rotating frame (default)": lambda: PredictorCorrector(0.0, "rotating")}
    out = {}
    for label, make in schemes.items():
        errs = []
        for n in steps_per_rev:
            d = 2.0 * math.pi / n
            pb = PrescribedFieldProblem(d, 2 * n + 1)
            integ = make()
            integ.initialize([pb.exact(0)], [[pb.exact(-1)], [pb.exact(-2)]])
            for k in range(1, n + 1):
                integ.step(pb, k)
            errs.append(float(np.max(np.linalg.norm(integ.positions[0] - pb.exact(n), axis=-1))))
        out[label] = np.array(errs)
    return np.array([360.0 / n for n in steps_per_rev]), out


def fvm_b_step_refinement(ctx: _Ctx):
    """FVM-B: order of accuracy of the time-marching schemes from :func:`pc2b_step_refinement`
    (error against step on log axes, observed orders in the caption).

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag, ``progress`` callback, the figure
        entries collected (``items``) and a cache shared by the studies.
    """
    save_figure, write_csv, provenance_lines = _writers()
    plt = _plt()
    from ..plotting import fvm as P

    steps, errs = pc2b_step_refinement()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    P.refinement(steps, errs, ax=ax, title="FVM-B: step refinement on the canonical (psi, zeta) problem")
    png = save_figure(fig, ctx.out / "fvm_step_refinement.png")
    plt.close(fig)
    rows = [[label, float(s), float(e)] for label, es in errs.items() for s, e in zip(steps, es)]
    csv = write_csv(ctx.out / "fvm_step_refinement.csv", ["scheme", "step_deg", "max_error_m"], rows, provenance_lines())
    orders = {k: float(np.log2(v[-2] / v[-1])) for k, v in errs.items()}
    ctx.add("FVM-B", "Order of accuracy of the time-marching schemes",
            "Markers released from two points rotating at R = 1 m and convected by an analytic contracting, "
            "accelerating, swirling field (coaxrotor.fvm.canonical.PrescribedFieldProblem), one revolution, exact "
            "answer from the ODE along each characteristic. Observed orders at the finest pair: "
            + ", ".join(f"{k} {v:.2f}" for k, v in orders.items())
            + ". Every predictor-corrector is second order. In the inertial frame (as published) the fixed-age "
            "differences carry the blades' rotation, so PC2B (c = 1/8) and its c = 1/16 variant are less accurate than "
            "Euler at practical steps; taken in the rotating frame they are 55-430 times more accurate than Euler. "
            "The default, PC2C in the rotating frame, has no parasitic modes; the published c = 1/8 leaves "
            "a parasitic mode on the unit circle (docs/fvm.md).", png, csv)


#: the parts of :func:`reproduce_figures`, in index order (FVM-A last: reproduce runs it beside the
#: others, ``coaxrotor.reproduce.FVM_PARTS_BESIDE``, and its entries follow theirs)
PARTS = (("Fig. 9", fig_9), ("Figs. 12-19", figs_12_19), ("Figs. 10-11", figs_10_11), ("Figs. 40-41", figs_40_41),
         ("FVM-B", fvm_b_step_refinement), ("FVM-A", fvm_a_wake_length))  # fmt: skip


def reproduce_figures(out_dir: Path, quick: bool = True, progress: Callable[[str], None] | None = None,
                      parts=None) -> list[dict]:
    """Write the FVM figures (PNG + CSV, wake geometry also as VTK) into ``out_dir``; returns one dict
    per figure with keys figure, title, caption, png, csv (and vtk where written). ``quick`` uses
    ``FVMSettings.quick()`` and fewer sweep points (about 50 s on a 2-core machine).

    Parameters
    ----------
    out_dir : str or path-like
        The output folder (created if missing).
    quick : bool, optional
        Quick settings and fewer sweep points.
    progress : callable, optional
        Receives one line (str) per finished part (None: silent).
    parts : sequence of str, optional
        The names (:data:`PARTS`) of the parts to run (None: all).

    Returns
    -------
    list of dict
        One dict per figure: figure, title, caption, png, csv (and vtk where written).
    """
    known = [name for name, _ in PARTS]
    for name in parts or ():
        if name not in known:
            raise ValueError(f"parts: {name!r} is not one of {', '.join(known)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ctx = _Ctx(out, bool(quick), progress)
    for name, fn in PARTS:
        if parts is not None and name not in parts:
            continue
        t0 = time.perf_counter()
        fn(ctx)
        ctx.say(f"{name}: {time.perf_counter() - t0:.1f} s")
    return list(ctx.items)
