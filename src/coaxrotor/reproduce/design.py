"""The paper's design studies (Figs. 23-39, 42-53), written as PNG + CSV for ``coaxrotor reproduce``.

:func:`reproduce_figures` is the entry point (:func:`coaxrotor.reproduce.reproduce` calls it). Each
figure's CSV holds the data behind it, with a provenance header (package version, time and the
parameters used). The parameters the paper leaves open are those of :mod:`coaxrotor.cases.mtr`
and are repeated in each caption where they matter.

Harrington rotor 2 (Figs. 23-30): the paper's BEMT settings (untapered blades of solidity 0.076,
no root cut-out, lift slope 2 pi, Cd0 = 0.011, small-angle form, Prandtl tip loss), torque balance,
design CT = 0.008 (the paper gives both 0.016 and 0.008 for this design; 0.008 is the value quoted
with its performance results and lies inside Harrington's measured range). The paper designs with
the ideal contraction r_c = 0.707; the design and the analysis here use the paper's BEMT value
r_c = 0.82 (Figs. 6-7, 20-22), with which the net induced power factor falls from 1.49 to 1.38,
close to the paper's 1.45 -> 1.37; designed and analysed at r_c = 0.707 the ideal rotor is no better
than the untwisted one (see Fig. 30 and its caption): the paper's "uniform disk loading" premise
is not the minimum-power loading for a lower rotor in a non-uniform incoming flow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..analysis import sweep_coaxial
from ..bemt import BEMTSettings
from ..cases import harrington as H
from ..cases import mtr
from ..design.ideal import hybrid_design, ideal_coaxial
from ..design.performance import axial_map, balanced_sweep, isolated_map
from ..io.writers import provenance_lines, save_figure, write_csv
from ..metrics import (
    coaxial_figures_of_merit,
    figure_of_merit_coleman,
    figure_of_merit_thrust_sharing,
)
from ..trim import trim_coaxial


@dataclass
class _Ctx:
    out: Path
    quick: bool
    items: list = field(default_factory=list)
    notes: dict = field(default_factory=dict)


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _emit(ctx: _Ctx, number, title, caption, fig, header, rows, extra=None):
    """Write figure ``number`` (PNG + CSV) and record its index entry."""
    plt = _plt()
    stem = f"fig{number:02d}"
    png = ctx.out / f"{stem}.png"
    csv = ctx.out / f"{stem}.csv"
    save_figure(fig, png)
    plt.close(fig)
    write_csv(csv, header, rows, provenance_lines(extra=extra))
    ctx.items.append({"figure": f"Fig. {number}", "title": f"Fig. {number}: {title}", "caption": caption,
                      "png": str(png), "csv": str(csv)})


def _deg(x):
    return np.degrees(np.asarray(x, dtype=float))


# =============================================================================================
# Harrington rotor 2: baseline against the ideal coaxial (Figs. 23-30)
# =============================================================================================
HARRINGTON_DESIGN_CT = 0.008
HARRINGTON_TIP_SPEED_FT_S = 327.0


def _kappa_net(res):
    return res.CP_induced / (max(res.CT, 0.0) ** 1.5 / 2.0)


def harrington_study(ctx: _Ctx):
    """Figs. 23-30: the ideal coaxial rotor (Eqs. 15, 18-19) for Harrington rotor 2 against the
    untwisted baseline at CT = 0.008, torque balance, r_c = 0.82 (module docstring): inflow, thrust,
    twist, torque and lift distributions (Figs. 23-27), performance polar (Fig. 28), figure of merit
    (Fig. 29) and induced power factor (Fig. 30, also designed and analysed at r_c = 0.707).

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag (coarser grids), the figure entries
        collected (``items``) and notes shared by the studies.
    """
    from ..plotting import COLORS, new_axes, performance_polar
    from ..plotting.design import fm_curves, spanwise_curves

    settings = BEMTSettings()
    op = H.operating_point(HARRINGTON_TIP_SPEED_FT_S)
    co = H.harrington_rotor(2, "paper", wake_contraction=0.82)
    ct = HARRINGTON_DESIGN_CT
    base = trim_coaxial(co, op, ct, "torque-balance", settings)
    design = ideal_coaxial(co, op, ct, "torque-balance", 0.82, settings)
    opt = design.performance
    co707 = H.harrington_rotor(2, "paper", wake_contraction=0.707)
    design707 = ideal_coaxial(co707, op, ct, "torque-balance", 0.707, settings)
    base707 = trim_coaxial(co707, op, ct, "torque-balance", settings)
    r = design.r
    U, L = COLORS["upper"], COLORS["lower"]
    bs = dict(ls="--")
    params = {"rotor": "Harrington rotor 2, paper settings (sigma 0.076/rotor, 2 pi, Cd0 0.011, no root cut-out)",
              "design": f"CT = {ct}, torque balance, r_c = 0.82, uniform disk loading (uniform inflow), Prandtl tip loss",
              "design_message": design.message}
    note = (f"design CT = {ct}, torque balance, r_c = 0.82 (design and analysis); dashed: the untwisted baseline "
            f"trimmed to the same CT. Thrust split CTu/CTl: optimum {opt.upper.CT / opt.lower.CT:.3f}, baseline "
            f"{base.upper.CT / base.lower.CT:.3f}.")
    spans = [
        (23, "inflow_ratio", r"Inflow ratio, $\lambda$", "inflow on the upper and lower rotors, optimum vs baseline",
         "Uniform inflow on the upper rotor and, on the lower rotor, two uniform values inside and outside the upper "
         "wake boundary r_c (the lower rotor's inner part sees the upper slipstream). "),
        (24, "dCT_dr", r"Thrust gradient, $dC_T/dr$", "thrust distribution on the upper and lower rotors",
         "Uniform disk loading: dCT/dr = F k r (linear, reduced near the tip by the Prandtl factor F). The upper rotor "
         "carries more thrust to balance the torque. "),
        (26, "dCQ_dr", r"Torque gradient, $dC_Q/dr$", "torque distribution on the upper and lower rotors",
         "The lower rotor's steeper torque gradient inside r_c is offset outside it: the areas are equal (CQu = CQl). "),
        (27, "cl", r"Local lift coefficient, $C_l$", "local lift coefficient on the upper and lower rotors",
         "The upper rotor works at the higher mean lift coefficient. Constant chord with uniform disk loading gives cl "
         "proportional to 1/r: the ideal cannot be met at the innermost stations (cl > Cl_max of the paper's "
         "section), where the pitch is held at the section's maximum lift. "),
    ]
    for num, attr, ylabel, title, cap in spans:
        fig, ax = new_axes()
        curves = [(r, getattr(opt.upper, attr), "optimum upper", dict(color=U)),
                  (r, getattr(opt.lower, attr), "optimum lower", dict(color=L)),
                  (base.upper.r, getattr(base.upper, attr), "baseline upper", dict(color=U, **bs)),
                  (base.lower.r, getattr(base.lower, attr), "baseline lower", dict(color=L, **bs))]
        ylim = None
        values = np.concatenate([np.asarray(c[1], dtype=float) for c in curves])
        values = values[np.isfinite(values)]
        if attr == "cl":
            # the ideal's cl rises as 1/r towards the root: keep the scale readable, say what is off it,
            # and show the baseline's negative lift inboard and at the wake boundary
            top = min(float(values.max()), 2.5) * 1.08
            ylim = (min(0.0, float(values.min())) - 0.05, top)
        if attr == "inflow_ratio":
            inner = np.concatenate([np.asarray(c[1], dtype=float)[np.asarray(c[0]) < 0.95] for c in curves])
            ylim = (min(0.0, float(np.nanmin(inner))), max(float(np.nanmax(inner)), 0.05) * 1.15)
        spanwise_curves(curves, ylabel, f"Fig. {num}: {title} (Harrington rotor 2)", ax, ylim=ylim,
                        vlines=[(0.82, "r_c = 0.82")])
        if attr == "cl" and values.max() > ylim[1]:
            off = r[np.asarray(opt.upper.cl) > ylim[1]]
            ax.annotate(f"optimum cl off scale inboard of r = {off.max():.2f}\n(ideal loading: cl ~ 1/r; "
                        f"up to {values.max():.1f})", xy=(off.max(), ylim[1]), xytext=(0.25, 0.8 * ylim[1]),
                        fontsize=7, arrowprops=dict(arrowstyle="->", lw=0.6))
        if attr == "cl":
            ax.axhline(0.0, color="k", lw=0.5)
        rows = [[x, a, b, c, d] for x, a, b, c, d in zip(r, getattr(opt.upper, attr), getattr(opt.lower, attr),
                                                         getattr(base.upper, attr), getattr(base.lower, attr))]
        _emit(ctx, num, title + " (Harrington rotor 2 baseline)", cap + note, ax.figure,
              ["r", f"{attr}_optimum_upper", f"{attr}_optimum_lower", f"{attr}_baseline_upper",
               f"{attr}_baseline_lower"], rows, params)
    # Fig. 25: pitch
    fig, ax = new_axes()
    curves = [(r, _deg(design.pitch_upper), "optimum upper (hyperbolic)", dict(color=U)),
              (r, _deg(design.pitch_lower), "optimum lower (double hyperbolic)", dict(color=L)),
              (r, np.full(r.size, math.degrees(base.upper.collective)), "baseline upper (untwisted)", dict(color=U, **bs)),
              (r, np.full(r.size, math.degrees(base.lower.collective)), "baseline lower (untwisted)", dict(color=L, **bs))]
    spanwise_curves(curves, "Blade pitch [deg]", "Fig. 25: blade pitch for the optimum coaxial (Harrington rotor 2)",
                    ax, ylim=(0, 40), vlines=[(0.82, "r_c = 0.82")])
    theta_r = design.pitch_upper * r
    ok = (design.upper.station_flags == 0) & (r < 0.8)
    _emit(ctx, 25, "blade twist on the upper and lower rotors for the optimum coaxial",
          "Hyperbolic pitch on the upper rotor and a double-valued hyperbolic pitch on the lower rotor with its break at "
          f"r_c. Upper theta*r = {np.mean(theta_r[ok]):.5f} rad, constant to {np.ptp(theta_r[ok]) / np.mean(theta_r[ok]):.1e} "
          "(relative) over 0 < r < 0.8 where the tip loss factor is near 1 (exactly constant without tip loss, see the "
          "tests). The pitch rises steeply inboard (beyond the axis for r < 0.13); at the innermost stations "
          f"(r < {r[~(design.upper.station_flags == 0)].max() if np.any(design.upper.station_flags) else 0:.3f}) the "
          "target loading needs cl beyond the section's limit and the pitch is held at the largest lift. " + note,
          ax.figure, ["r", "pitch_optimum_upper_deg", "pitch_optimum_lower_deg", "pitch_baseline_upper_deg",
                      "pitch_baseline_lower_deg", "design_flag_upper", "design_flag_lower"],
          [[x, a, b, math.degrees(base.upper.collective), math.degrees(base.lower.collective), int(fu), int(fl)]
           for x, a, b, fu, fl in zip(r, _deg(design.pitch_upper), _deg(design.pitch_lower),
                                      design.upper.station_flags, design.lower.station_flags)], params)
    # Figs. 28-30: sweeps over CT
    cts = np.linspace(0.001, 0.016, 16 if ctx.quick else 31)
    sw = {}
    for key, rotor in (("baseline", co), ("optimum", design.coaxial), ("baseline707", co707),
                       ("optimum707", design707.coaxial)):
        sw[key] = sweep_coaxial(rotor, op, cts, "torque-balance", settings)

    def vals(key, fn):
        return sw[key].values(fn)

    meas = [(p.CT, p.CP) for p in H.load_measurements(2) if p.configuration == "coaxial"]
    mct, mcp = np.array(meas).T
    fig, ax = new_axes()
    curves = [(vals("optimum", lambda x: x.CP), vals("optimum", lambda x: x.CT), "BEMT optimum (ideal twist)",
               dict(color=COLORS["coaxial"])),
              (vals("baseline", lambda x: x.CP), vals("baseline", lambda x: x.CT), "BEMT baseline (untwisted)",
               dict(color=COLORS["coaxial"], ls="--"))]
    performance_polar(curves, [(mct, mcp, "Harrington rotor 2 coaxial (measured)", "o", "k")], ax,
                      "Fig. 28: performance polar, optimum vs baseline Harrington rotor 2")
    rows = [[c, a, b] for c, a, b in zip(cts, vals("optimum", lambda x: x.CP), vals("baseline", lambda x: x.CP))]
    _emit(ctx, 28, "performance polar of the optimal coaxial rotor relative to the baseline Harrington rotor 2",
          f"Torque-balanced BEMT at each CT (r_c = 0.82). At the design point CP falls from {base.CP:.4e} to "
          f"{opt.CP:.4e} ({100 * (1 - opt.CP / base.CP):.1f} %). Measured points (TN 2318) of the baseline for "
          "reference.", ax.figure, ["CT", "CP_optimum", "CP_baseline"], rows, params)
    fig, ax = new_axes()
    fm = {k: vals(k, lambda x: figure_of_merit_thrust_sharing(x.upper.CT, x.lower.CT, x.CP)) for k in sw}
    fmc = {k: vals(k, lambda x: figure_of_merit_coleman(x.CT, x.CP)) for k in sw}
    curves = [(cts, fm["optimum"], "optimum, Eq. 30", dict(color=COLORS["coaxial"])),
              (cts, fm["baseline"], "baseline, Eq. 30", dict(color=COLORS["coaxial"], ls="--")),
              (cts, fmc["optimum"], "optimum, Coleman Eq. 23", dict(color="tab:purple")),
              (cts, fmc["baseline"], "baseline, Coleman Eq. 23", dict(color="tab:purple", ls="--"))]
    fm_curves(curves, r"System thrust coefficient, $C_T$",
              "Fig. 29: figure of merit, optimum vs baseline Harrington rotor 2", ax)
    f_opt = coaxial_figures_of_merit(opt)
    f_base = coaxial_figures_of_merit(base)
    _emit(ctx, 29, "figure of merit of the optimal coaxial rotor relative to the baseline Harrington rotor 2",
          f"At the design point FM (Eq. 30) {f_base.thrust_sharing:.3f} -> {f_opt.thrust_sharing:.3f}; the gain holds at "
          "higher CT and turns into a loss well below the design CT (the hyperbolic twist is a point design).",
          ax.figure, ["CT", "FM30_optimum", "FM30_baseline", "FM23_optimum", "FM23_baseline"],
          [[c, a, b, d, e] for c, a, b, d, e in zip(cts, fm["optimum"], fm["baseline"], fmc["optimum"],
                                                    fmc["baseline"])], params)
    fig, ax = new_axes()
    kn = {k: vals(k, _kappa_net) for k in sw}
    curves = [(cts, kn["optimum"], "optimum (r_c = 0.82)", dict(color=COLORS["coaxial"])),
              (cts, kn["baseline"], "baseline (r_c = 0.82)", dict(color=COLORS["coaxial"], ls="--")),
              (cts, kn["optimum707"], "optimum designed and analysed at r_c = 0.707", dict(color="tab:gray")),
              (cts, kn["baseline707"], "baseline at r_c = 0.707", dict(color="tab:gray", ls="--"))]
    from ..plotting import xy_curves

    xy_curves(curves, (), ax, r"System thrust coefficient, $C_T$", r"Net induced power factor, $\kappa_{int}\kappa$",
              "Fig. 30: induced power factor, optimum vs baseline Harrington rotor 2", legend_loc="upper right")
    ax.axhline(1.219 * 1.1, color="k", lw=0.7, ls=":")
    ax.text(0.0012, 1.219 * 1.1 + 0.005, "1.22 x 1.1 = 1.34 (paper's momentum estimate)", fontsize=7)
    ax.set_ylim(1.2, 1.8)
    k_b, k_o = _kappa_net(base), _kappa_net(opt)
    k_b7, k_o7 = _kappa_net(base707), _kappa_net(design707.performance)
    ctx.notes["harrington_kappa"] = (k_b, k_o, k_b7, k_o7)
    _emit(ctx, 30, "induced power factor of the optimal coaxial rotor relative to the baseline Harrington rotor 2",
          f"kappa_int*kappa = CP_i / (CW^1.5/2) (two isolated rotors at CW/2). At the design CT = {ct}: baseline "
          f"{k_b:.3f} -> optimum {k_o:.3f} with r_c = 0.82 (paper: about 1.45 -> 1.37, momentum estimate 1.34). "
          f"With the paper's stated ideal contraction r_c = 0.707 in design and analysis: {k_b7:.3f} -> {k_o7:.3f}, "
          "i.e. no gain: uniform disk loading is not the minimum-power loading of a lower rotor whose inner part sits "
          "in the slipstream.", ax.figure,
          ["CT", "kappa_net_optimum", "kappa_net_baseline", "kappa_net_optimum_rc0707", "kappa_net_baseline_rc0707"],
          [[c, a, b, d, e] for c, a, b, d, e in zip(cts, kn["optimum"], kn["baseline"], kn["optimum707"],
                                                    kn["baseline707"])], params)


# =============================================================================================
# MTR: hover optimum, axial flight, axial optimum, hybrid (Figs. 31-53)
# =============================================================================================
def _hover_sweep(design_coaxial, settings, quick):
    th = np.radians(np.arange(4.0, 32.0, 1.0 if quick else 0.5))
    pts = balanced_sweep(design_coaxial.with_wake_contraction(mtr.HOVER_WAKE_CONTRACTION), mtr.hover_operating(), th,
                         settings)
    rows = []
    for p in pts:
        r = p.result
        if not p.ok or r.upper.CT <= 0 or r.lower.CT <= 0:
            continue
        f = coaxial_figures_of_merit(r)
        rows.append([math.degrees(p.mean_collective), r.CT, r.upper.CT, r.lower.CT, r.CP, r.upper.CP, r.lower.CP,
                     r.CT / (r.upper.solidity + r.lower.solidity), r.upper.CT / r.upper.solidity,
                     r.lower.CT / r.lower.solidity, f.thrust_sharing, f.coleman, f.upper, f.lower,
                     _stalled(r.upper), _stalled(r.lower)])
    header = ["mean_collective_deg", "CT", "CT_upper", "CT_lower", "CP", "CP_upper", "CP_lower", "CT_over_sigma_net",
              "CT_over_sigma_upper", "CT_over_sigma_lower", "FM30_system", "FM23_system", "FM_upper", "FM_lower",
              "stalled_span_upper", "stalled_span_lower"]
    return header, np.array(rows) if rows else np.zeros((0, len(header)))


_SEC = mtr.mtr_section()
_MACH = np.linspace(0.0, 0.99, 100)
_ALPHA_S = np.array([_SEC.stall_angles(float(m))[0] for m in _MACH])


def _stalled(rr) -> float:
    """Fraction of the lifting span beyond the MTR section's stall angle."""
    bad = rr.angle_of_attack > np.interp(rr.mach, _MACH, _ALPHA_S)
    return float(np.sum(rr.dr[bad]) / np.sum(rr.dr))


def _load_onset(collective, thrust, loading) -> float:
    """Stall onset from the loads: the blade loading at which the thrust gained per unit collective,
    dCT/dtheta_0, stops growing (the inflection of CT(theta_0)); below it more pitch buys more lift
    per degree (the inflow grows slower than the pitch), beyond it stall spreading along the span
    takes lift away faster. Root stall present at every thrust does not move it."""
    th = np.asarray(collective, dtype=float)
    ct = np.asarray(thrust, dtype=float)
    load = np.asarray(loading, dtype=float)
    if th.size < 4:
        return math.nan
    kmax = int(np.argmax(load))
    slope = np.gradient(ct, th)[: kmax + 1]
    # past the low-thrust start (a rotor barely lifting has a spurious slope): from the smallest slope
    # of the first half of the sweep
    k0 = int(np.argmin(slope[: max(kmax // 2, 1)]))
    return float(load[k0 + int(np.argmax(slope[k0:]))])


def _onset(stalled, loading, level=0.10) -> float:
    """Blade loading where the stalled span first reaches ``level`` above its minimum along a sweep."""
    k0 = int(np.argmin(stalled))
    for k in range(k0, stalled.size):
        if stalled[k] >= level:
            return float(loading[k])
    return math.nan


def _params():
    return {"parameters": mtr.MTRParameters().describe()}


def _lambda_grid(quick):
    return np.round(np.arange(0.0, 1.0001, 0.05 if quick else 0.025), 4)


def _collective_grid(quick):
    return np.radians(np.arange(10.0, 50.01, 5.0 if quick else 2.5))


def _map_figures(ctx, m: "object", numbers, label, design_text):
    """Figures of one axial map: (thrust, system eta, upper eta, lower eta) numbers (None = skip)."""
    from ..plotting.design import map_curves

    header, rows = m.rows()
    specs = [("CT", r"System thrust coefficient, $C_T$", "system thrust", None),
             ("eta", r"Propulsive efficiency, $\eta$ (Eq. 31)", "system propulsive efficiency", (0, 1)),
             ("eta_upper", r"Upper rotor propulsive efficiency, $\eta_u$ (Eq. 32)", "upper rotor propulsive efficiency",
              (0, 1)),
             ("eta_lower", r"Lower rotor propulsive efficiency, $\eta_l$ (Eq. 33)", "lower rotor propulsive efficiency",
              (0, 1))]
    for num, (attr, ylabel, what, ylim) in zip(numbers, specs):
        if num is None:
            continue
        plt = _plt()
        fig, ax = plt.subplots(figsize=(7.6, 4.6))
        map_curves(m.climb_ratio, getattr(m, attr), m.mean_collective, ylabel,
                   f"Fig. {num}: {what} vs tip speed ratio, {label}", ax, ylim=ylim, legend_loc="outside")
        if attr == "CT":
            ax.set_ylim(bottom=0)
        best = np.nanmax(m.eta) if np.any(np.isfinite(m.eta)) else math.nan
        cap = (f"{design_text} Torque balance at every point (differential collective), r_c = 0.95, ISA 20,000 ft, "
               f"Omega R = {mtr.TIP_SPEED:g} m/s; theta_0 = mean 0.75R collective of the two rotors; gaps: stall "
               "beyond the torque-balance range, negative thrust, or no torque balance. "
               f"Best system efficiency on the map {best:.3f}.")
        _emit(ctx, num, f"{what} vs tip speed ratio, {label}", cap, fig, header, rows, _params())


def mtr_studies(ctx: _Ctx):
    """The MTR proprotor studies (:mod:`coaxrotor.cases.mtr`, Omega R = 206 m/s): the hover optimum
    (twist Fig. 31, hover FM Figs. 32-33, axial maps Figs. 34-37, its isolated upper rotor Figs.
    38-39), the axial-flight optimum (pitch Fig. 42, maps Figs. 43-45, hover FM Fig. 46), the hybrid
    blade (pitch Fig. 47, hover FM Fig. 48, maps Figs. 49-51, cl with taper Fig. 52) and its
    composite efficiency (Eq. 35, Fig. 53).

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag (coarser grids), the figure entries
        collected (``items``) and notes shared by the studies.
    """
    from ..plotting import COLORS, new_axes
    from ..plotting.design import fm_curves, map_curves, spanwise_curves

    plt = _plt()
    st = mtr.mtr_settings()
    U, L, S = COLORS["upper"], COLORS["lower"], COLORS["system"]
    hover_op = mtr.hover_operating()
    axial_op = mtr.axial_operating(mtr.AXIAL_CLIMB_RATIO)
    # ---- hover optimum (Figs. 31-33) ----
    base = mtr.mtr_coaxial(mtr.ROOT_CUTOUT)
    hov = ideal_coaxial(base, hover_op, mtr.HOVER_CT, "torque-balance", mtr.HOVER_WAKE_CONTRACTION, st,
                        design_lift="linear")
    r = hov.r
    fig, ax = new_axes()
    spanwise_curves([(r, _deg(hov.pitch_upper), "upper rotor", dict(color=U)),
                     (r, _deg(hov.pitch_lower), "lower rotor", dict(color=L))], "Blade pitch [deg]",
                    "Fig. 31: optimum hover pitch, MTR (CT = 0.016, torque balance)", ax, xlim=(0, 1),
                    vlines=[(mtr.HOVER_WAKE_CONTRACTION, "r_c = 0.82")])
    tw_u = float(np.ptp(_deg(hov.pitch_upper)))
    tw_l = float(np.ptp(_deg(hov.pitch_lower)))
    ctx.notes["mtr_twist"] = (tw_u, tw_l)
    _emit(ctx, 31, "optimized blade twist for the upper and lower rotors of the MTR at its design point",
          f"Ideal (uniform disk loading) pitch at CT = {mtr.HOVER_CT}, torque balance, r_c = 0.82, root cut-out 0.2, "
          f"designed with the attached-flow lift curve (2 pi with Prandtl-Glauert). Twist root to tip: upper "
          f"{tw_u:.1f} deg, lower {tw_l:.1f} deg (paper: approaching 40 deg on the lower rotor). Thrust split CTu/CTl "
          f"= {hov.CT_upper / hov.CT_lower:.3f}.", ax.figure,
          ["r", "pitch_upper_deg", "pitch_lower_deg"], [[a, b, c] for a, b, c in
                                                       zip(r, _deg(hov.pitch_upper), _deg(hov.pitch_lower))], _params())
    header, arr = _hover_sweep(hov.coaxial, st, ctx.quick)
    col = {h: i for i, h in enumerate(header)}
    fig, ax = new_axes()
    # up to the thrust maximum the curves are single-valued in CT; beyond it (stall) the system thrust
    # wanders by a few percent while the power rises and the curves double back: drawn thin with
    # markers so that the path (in collective order) reads as such
    kmax = int(np.argmax(arr[:, col["CT"]]))
    pre, post = arr[: kmax + 1], arr[kmax:]
    specs = [("FM30_system", "system, Eq. 30 (thrust sharing)", dict(color=S)),
             ("FM23_system", "system, Eq. 23 (Coleman, system thrust)", dict(color=S, ls="--")),
             ("FM_upper", "upper rotor", dict(color=U)), ("FM_lower", "lower rotor", dict(color=L))]
    fm_curves([(pre[:, col["CT"]], pre[:, col[k]], lab, sty) for k, lab, sty in specs],
              r"System thrust coefficient, $C_T$", "Fig. 32: FM vs CT, optimum hover MTR rotor", ax)
    for j, (k, lab, sty) in enumerate(specs):
        ax.plot(post[:, col["CT"]], post[:, col[k]], color=sty["color"], lw=0.6, marker=".", markersize=3,
                label="beyond the thrust maximum (stall; collective rising)" if j == 0 else None)
    ax.legend(fontsize=8, loc="lower right")
    ax.axvline(mtr.HOVER_CT, color="grey", lw=0.7, ls=":")
    fm30max = float(np.max(arr[:, col["FM30_system"]]))
    fm23max = float(np.max(arr[:, col["FM23_system"]]))
    k = int(np.argmax(arr[:, col["FM30_system"]]))
    ctx.notes["mtr_fm"] = (fm30max, fm23max, float(arr[k, col["CT"]]))
    _emit(ctx, 32, "figure of merit versus thrust coefficient for the optimized MTR rotor in hovering flight",
          f"Torque-balanced sweep of the mean collective at ISA sea level, r_c = 0.82, carried past stall (the curves "
          f"double back as thrust is lost). Max system FM (Eq. 30) {fm30max:.3f} at CT = {arr[k, col['CT']]:.4f} "
          f"(paper: about 0.62); on the system-thrust definition (Eq. 23) {fm23max:.3f}, fictitiously high as the "
          "paper says.", ax.figure, header, arr.tolist(), _params())
    fig, ax = new_axes()
    fm_curves([(arr[:, col["CT_over_sigma_net"]], arr[:, col["FM30_system"]], r"system, Eq. 30 vs $C_T/\sigma_{net}$",
                dict(color=S)),
               (arr[:, col["CT_over_sigma_upper"]], arr[:, col["FM_upper"]], r"upper rotor vs $C_{T_u}/\sigma_u$",
                dict(color=U)),
               (arr[:, col["CT_over_sigma_lower"]], arr[:, col["FM_lower"]], r"lower rotor vs $C_{T_l}/\sigma_l$",
                dict(color=L))], r"Blade loading coefficient, $C_T/\sigma$",
              "Fig. 33: FM vs blade loading, optimum hover MTR rotor", ax)
    ku = int(np.argmax(arr[:, col["CT_over_sigma_upper"]]))
    kl = int(np.argmax(arr[:, col["CT_over_sigma_lower"]]))
    th0 = np.radians(arr[:, col["mean_collective_deg"]])
    on_u = _load_onset(th0, arr[:, col["CT_upper"]], arr[:, col["CT_over_sigma_upper"]])
    on_l = _load_onset(th0, arr[:, col["CT_lower"]], arr[:, col["CT_over_sigma_lower"]])
    span_u = _onset(arr[:, col["stalled_span_upper"]], arr[:, col["CT_over_sigma_upper"]])
    span_l = _onset(arr[:, col["stalled_span_lower"]], arr[:, col["CT_over_sigma_lower"]])
    for on, k in ((on_u, "upper"), (on_l, "lower")):
        if math.isfinite(on):
            ax.axvline(on, color=U if k == "upper" else L, lw=0.8, ls=":", label=f"stall onset, {k} (from the loads)")
    ax.legend(fontsize=8, loc="lower right")
    ctx.notes["mtr_stall"] = (float(arr[ku, col["CT_over_sigma_upper"]]), float(arr[kl, col["CT_over_sigma_lower"]]))
    _emit(ctx, 33, "figure of merit versus blade loading coefficient for the optimized MTR rotor in hovering flight",
          f"Each rotor against its own CT/sigma. Stall begins at the root (cl proportional to 1/r on an ideal untapered "
          f"blade; the root is also stalled at low thrust, where the large inboard pitch meets little inflow) and "
          f"spreads outwards. Stall onset from the loads (dotted: where the thrust gained per degree of collective "
          f"stops growing, the inflection of CT(theta_0)) at CTu/sigma = {on_u:.3f} (upper) and CTl/sigma = {on_l:.3f} "
          f"(lower) (paper: stall onset at about 0.14 and 0.155); 10 % of the span is past the stall angle at "
          f"{span_u:.3f} and {span_l:.3f} (a span measure that the root, stalled at every thrust, makes early); "
          "the thrust peaks at CTu/sigma = "
          f"{arr[ku, col['CT_over_sigma_upper']]:.3f} and CTl/sigma = {arr[kl, col['CT_over_sigma_lower']]:.3f}. The "
          "upper rotor, at the higher blade loading, sets the system's stall margin.", ax.figure,
          header, arr.tolist(), _params())
    # ---- axial flight of the hover optimum (Figs. 34-39) ----
    lam = _lambda_grid(ctx.quick)
    ths = _collective_grid(ctx.quick)
    m_hov = axial_map(hov.coaxial.with_wake_contraction(mtr.AXIAL_WAKE_CONTRACTION), mtr.axial_operating, ths, lam, st)
    _map_figures(ctx, m_hov, (34, 35, 36, 37), "hover-optimum MTR rotor",
                 "Rotor designed for hover (Fig. 31).")
    upper_rotor = hov.coaxial.upper
    iso = isolated_map(upper_rotor, mtr.axial_operating, ths, lam, st)
    h_iso, rows_iso = iso.rows()
    for num, attr, ylabel, what, ylim in ((38, "CT", r"Thrust coefficient, $C_T$", "thrust", None),
                                          (39, "eta", r"Propulsive efficiency, $\eta$", "propulsive efficiency", (0, 1))):
        fig, ax = plt.subplots(figsize=(7.6, 4.6))
        map_curves(lam, getattr(iso, attr), ths, ylabel, f"Fig. {num}: isolated upper rotor, {what}", ax, ylim=ylim,
                   label_fmt=r"$\theta_{{0.75}}$ = {:.0f}$^\circ$", legend_loc="outside")
        if attr == "CT":
            ax.set_ylim(bottom=0)
        _emit(ctx, num, f"{what} vs tip speed ratio, isolated upper rotor of the hover-optimum MTR",
              "The upper rotor of Fig. 31 alone at fixed collective (no torque balance to meet), ISA 20,000 ft. "
              f"Best efficiency {np.nanmax(iso.eta):.3f}; compare Fig. 36 (coupled to the lower rotor).", fig,
              h_iso, rows_iso, _params())
    # ---- axial-flight optimum (Figs. 42-46) ----
    ax_d = ideal_coaxial(base, axial_op, mtr.AXIAL_CT, "torque-balance", mtr.AXIAL_WAKE_CONTRACTION, st,
                         design_lift="linear")
    fig, ax = new_axes()
    spanwise_curves([(r, _deg(ax_d.pitch_upper), "axial ideal, upper", dict(color=U)),
                     (r, _deg(ax_d.pitch_lower), "axial ideal, lower", dict(color=L)),
                     (r, _deg(hov.pitch_upper), "hover ideal, upper", dict(color=U, ls="--")),
                     (r, _deg(hov.pitch_lower), "hover ideal, lower", dict(color=L, ls="--"))],
                    "Blade pitch [deg]", "Fig. 42: ideal pitch, axial flight vs hover (MTR)", ax,
                    vlines=[(0.82, "0.82"), (0.95, "0.95")])
    jump_h = _jump(hov)
    jump_a = _jump(ax_d)
    _emit(ctx, 42, "optimal (ideal) distribution of blade pitch in axial flight (CT = 0.008, tip speed ratio 0.5)",
          f"Axial ideal: CT = {mtr.AXIAL_CT}, lambda_inf = {mtr.AXIAL_CLIMB_RATIO}, r_c = 0.95, ISA 20,000 ft; hover "
          f"ideal of Fig. 31 dashed (r_c = 0.82). The lower rotor's pitch drop at r_c is {jump_a:.1f} deg in axial "
          f"flight against {jump_h:.1f} deg in hover (smaller induced velocity). The two rotors' pitch is more alike "
          "in axial flight.", ax.figure,
          ["r", "axial_upper_deg", "axial_lower_deg", "hover_upper_deg", "hover_lower_deg"],
          [[a, b, c, d, e] for a, b, c, d, e in zip(r, _deg(ax_d.pitch_upper), _deg(ax_d.pitch_lower),
                                                    _deg(hov.pitch_upper), _deg(hov.pitch_lower))], _params())
    m_ax = axial_map(ax_d.coaxial.with_wake_contraction(mtr.AXIAL_WAKE_CONTRACTION), mtr.axial_operating, ths, lam, st)
    _map_figures(ctx, m_ax, (None, 43, 44, 45), "axial-flight-optimum MTR rotor",
                 f"Rotor designed for axial flight (CT = {mtr.AXIAL_CT}, lambda_inf = 0.5).")
    h46, a46 = _hover_sweep(ax_d.coaxial, st, ctx.quick)
    c46 = {h: i for i, h in enumerate(h46)}
    fig, ax = new_axes()
    fm_curves([(a46[:, c46["CT"]], a46[:, c46["FM30_system"]], "axial-flight optimum, Eq. 30", dict(color=S)),
               (arr[:, col["CT"]], arr[:, col["FM30_system"]], "hover optimum (Fig. 32), Eq. 30",
                dict(color="grey", ls="--"))],
              r"System thrust coefficient, $C_T$", "Fig. 46: hover FM of the axial-flight-optimum rotor", ax)
    _emit(ctx, 46, "hovering system figure of merit for the coaxial rotor system optimized for forward flight",
          f"Max FM (Eq. 30) {np.max(a46[:, c46['FM30_system']]):.3f} against {fm30max:.3f} for the hover optimum; the "
          f"largest thrust reached falls from CT = {np.max(arr[:, col['CT']]):.4f} to {np.max(a46[:, c46['CT']]):.4f} "
          "(reduced stall margin).", ax.figure, h46, a46.tolist(), _params())
    ctx.notes["axial_fm"] = float(np.max(a46[:, c46["FM30_system"]]))
    # ---- hybrid (Figs. 47-53), root cut-out 0.15 ----
    hybrids = {}
    for taper in (1.0, 1.5, 2.0):
        b = mtr.mtr_coaxial(mtr.HYBRID_ROOT_CUTOUT, taper)
        hd = ideal_coaxial(b, hover_op, mtr.HOVER_CT, "torque-balance", mtr.HOVER_WAKE_CONTRACTION, st,
                           design_lift="linear")
        ad = ideal_coaxial(b, axial_op, mtr.AXIAL_CT, "torque-balance", mtr.AXIAL_WAKE_CONTRACTION, st,
                           design_lift="linear")
        hybrids[taper] = (hd, ad, hybrid_design(hd, ad, 0.5, mtr.HOVER_WAKE_CONTRACTION))
    hd, ad, hy = hybrids[1.0]
    rh = hy.r
    fig, ax = new_axes()
    spanwise_curves([(rh, _deg(hy.pitch_upper), "hybrid, upper", dict(color=U)),
                     (rh, _deg(hy.pitch_lower), "hybrid, lower", dict(color=L)),
                     (rh, _deg(hd.pitch_upper), "hover ideal, upper", dict(color=U, ls="--", lw=0.8)),
                     (rh, _deg(hd.pitch_lower), "hover ideal, lower", dict(color=L, ls="--", lw=0.8)),
                     (rh, _deg(ad.pitch_upper), "axial ideal, upper", dict(color=U, ls=":", lw=0.8)),
                     (rh, _deg(ad.pitch_lower), "axial ideal, lower", dict(color=L, ls=":", lw=0.8))],
                    "Blade pitch [deg]", "Fig. 47: hybrid blade pitch (MTR, equal weights)", ax,
                    vlines=[(0.82, "0.82"), (0.95, "0.95")])
    rate = lambda p: float(np.polyfit(rh, _deg(p), 1)[0])
    _emit(ctx, 47, "distribution of local blade pitch for the hybrid coaxial rotor system",
          "Equally weighted average of the hover ideal (CT 0.016, r_c 0.82) and the axial ideal (CT 0.008, "
          "lambda_inf 0.5, r_c 0.95), root cut-out 0.15, untapered. Mean twist rate (least-squares slope) upper: "
          f"hybrid {rate(hy.pitch_upper):.1f} deg/R against hover {rate(hd.pitch_upper):.1f} deg/R; the lower rotor has "
          "two smaller steps (at 0.82 and 0.95) instead of one.", ax.figure,
          ["r", "hybrid_upper_deg", "hybrid_lower_deg", "hover_upper_deg", "hover_lower_deg", "axial_upper_deg",
           "axial_lower_deg"],
          [[a, b, c, d, e, f, g] for a, b, c, d, e, f, g in zip(rh, _deg(hy.pitch_upper), _deg(hy.pitch_lower),
                                                              _deg(hd.pitch_upper), _deg(hd.pitch_lower),
                                                              _deg(ad.pitch_upper), _deg(ad.pitch_lower))], _params())
    h48, a48 = _hover_sweep(hy.coaxial, st, ctx.quick)
    h48h, a48h = _hover_sweep(hd.coaxial, st, ctx.quick)
    h48a, a48a = _hover_sweep(ad.coaxial, st, ctx.quick)
    c48 = {h: i for i, h in enumerate(h48)}
    fig, ax = new_axes()
    fm_curves([(a48[:, c48["CT"]], a48[:, c48["FM30_system"]], "hybrid", dict(color=S)),
               (a48h[:, c48["CT"]], a48h[:, c48["FM30_system"]], "hover ideal", dict(color="grey", ls="--")),
               (a48a[:, c48["CT"]], a48a[:, c48["FM30_system"]], "axial ideal", dict(color="grey", ls=":"))],
              r"System thrust coefficient, $C_T$", "Fig. 48: hover FM (Eq. 30) of the hybrid blade", ax)
    fm_h = [float(np.max(a[:, c48["FM30_system"]])) for a in (a48, a48h, a48a)]
    ctx.notes["hybrid_fm"] = fm_h
    _emit(ctx, 48, "hovering system figure of merit for the coaxial rotor system with the hybrid blade design",
          f"Root cut-out 0.15, untapered. Max FM (Eq. 30): hybrid {fm_h[0]:.3f}, hover ideal {fm_h[1]:.3f}, axial "
          f"ideal {fm_h[2]:.3f} - a small loss against the hover design, much better than the axial design.",
          ax.figure, ["design"] + h48, [["hybrid"] + list(x) for x in a48] + [["hover_ideal"] + list(x) for x in a48h]
          + [["axial_ideal"] + list(x) for x in a48a], _params())
    m_hy = axial_map(hy.coaxial.with_wake_contraction(mtr.AXIAL_WAKE_CONTRACTION), mtr.axial_operating, ths, lam, st)
    _map_figures(ctx, m_hy, (None, 49, 50, 51), "hybrid-blade MTR rotor", "Hybrid blade of Fig. 47.")
    ctx.notes["hybrid_eta"] = float(np.nanmax(m_hy.eta))
    # Fig. 52: cl in hover for the tapers
    fig, ax = new_axes()
    curves, rows = [], []
    styles = {1.0: "-", 1.5: "--", 2.0: ":"}
    peak = {}
    for taper, (hd_t, ad_t, hy_t) in hybrids.items():
        res = trim_coaxial(hy_t.coaxial, hover_op, mtr.HOVER_CT, "torque-balance", st)
        peak[taper] = (_stalled(res.upper), _stalled(res.lower), res.converged)
        curves += [(res.upper.r, res.upper.cl, f"{taper:g}:1 upper", dict(color=U, ls=styles[taper])),
                   (res.lower.r, res.lower.cl, f"{taper:g}:1 lower", dict(color=L, ls=styles[taper]))]
        rows += [[taper, x, a, b] for x, a, b in zip(res.upper.r, res.upper.cl, res.lower.cl)]
    spanwise_curves(curves, r"Local lift coefficient, $C_l$", "Fig. 52: hover lift coefficient, hybrid blade, tapers",
                    ax, ylim=(0, 2.0))
    ax.axhline(mtr.CL_MAX, color="k", lw=0.8, ls=":")
    ax.text(0.16, mtr.CL_MAX + 0.02, "Cl_max = 1.65", fontsize=7)
    ctx.notes["taper_cl"] = peak
    _emit(ctx, 52, "spanwise lift coefficient of the hybrid blade in hover with 1:1, 1.5:1 and 2:1 taper",
          f"Hover at CT = {mtr.HOVER_CT}, torque balance; linear taper c(0.15)/c(1) at the same thrust-weighted "
          "solidity (0.0645 per rotor), each hybrid redesigned for its planform; root cut-out 0.15, Cl_max 1.65 (Viterna "
          "post-stall: the lift falls inboard of the peak). Stalled span fraction "
          + ", ".join(f"{t:g}:1 upper {100 * p[0]:.0f} % / lower {100 * p[1]:.0f} %" for t, p in peak.items())
          + ". Taper lowers the inboard cl and shrinks the stalled region, but unlike the paper's Fig. 52 a 2:1 taper "
          "does not remove it: an ideal-loaded blade needs cl = 4 CT/(sigma r), i.e. sigma(0.15) about 2.4 times the "
          "mean, to stay below Cl_max at the root. The upper rotor runs at the higher cl and sets the stall margin.",
          ax.figure, ["taper_ratio", "r", "cl_upper", "cl_lower"], rows, _params())
    # Fig. 53: composite efficiency
    fig, ax = plt.subplots(figsize=(7.6, 4.6))
    map_curves(m_hy.climb_ratio, m_hy.eta_composite, m_hy.mean_collective, r"Composite efficiency, $\eta_c$ (Eq. 35)",
               "Fig. 53: composite efficiency, hybrid blade", ax, ylim=(0, 1), legend_loc="outside")
    h53, r53 = m_hy.rows()
    _emit(ctx, 53, "composite efficiency versus tip speed ratio for the coaxial rotor system with the hybrid blade",
          "Eq. 35 with Eqs. 36-37 on the torque-balanced map of Figs. 49-51 (ISA 20,000 ft, r_c = 0.95): it tends to the "
          "thrust-sharing FM at lambda_inf -> 0 and to the propulsive efficiency at high lambda_inf.", fig, h53, r53,
          _params())


# =============================================================================================
# Beyond the paper: the multi-point optimiser against the hybrid blades
# =============================================================================================
OPT_HOVER_WEIGHT = 0.1


def _emit_named(ctx: _Ctx, key, stem, title, caption, fig, header, rows, extra=None):
    plt = _plt()
    png = ctx.out / f"{stem}.png"
    csv = ctx.out / f"{stem}.csv"
    save_figure(fig, png)
    plt.close(fig)
    write_csv(csv, header, rows, provenance_lines(extra=extra))
    ctx.items.append({"figure": key, "title": f"{key}: {title}", "caption": caption, "png": str(png), "csv": str(csv)})


def optimiser_study(ctx: _Ctx):
    """Two-point optimum (hover FM at CT 0.016 + cruise efficiency at CT 0.008, lambda 0.5) against
    the paper's hybrid blades (1:1 and 2:1 taper), its trade-off front, and the composite efficiency
    along a thrust schedule.

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag (coarser grids), the figure entries
        collected (``items``) and notes shared by the studies.
    """
    from ..plotting import COLORS, new_axes
    from ..plotting.design import design_comparison, efficiency_comparison
    from ..design.optimize import DesignCondition, Parameterisation, condition_performance, optimise, optimise_multistart

    plt = _plt()
    st = mtr.mtr_settings()
    hy1, hd1, ad1 = mtr.hybrid(1.0)
    hy2, _, _ = mtr.hybrid(2.0)
    template = mtr.mtr_coaxial(mtr.HYBRID_ROOT_CUTOUT, 1.0)
    par = Parameterisation(n_twist=8, n_chord=6, chord_min=0.4, chord_max=2.5, solidity_split=True,
                           monotone_chord=True)
    conds = mtr.two_point_conditions(OPT_HOVER_WEIGHT)
    res = optimise(template, conds, hy1.coaxial, st, par, cl_margin=0.1, max_iterations=300, require_improvement=True)
    res2 = optimise(template, mtr.two_point_conditions(0.3), hy2.coaxial, st, par, cl_margin=0.1, max_iterations=300,
                    require_improvement=True)
    alpha_tab = _alpha_table(0.1)
    p_h2 = [condition_performance(hy2.coaxial, c, st, alpha_tab) for c in conds]
    stall = {}
    for name, co in (("hybrid 1:1", hy1.coaxial), ("hybrid 2:1", hy2.coaxial), ("optimum A", res.coaxial),
                     ("optimum B", res2.coaxial)):
        tr = trim_coaxial(co, conds[0].operating, conds[0].CT, "torque-balance", st)
        stall[name] = (_stalled(tr.upper), _stalled(tr.lower))
    ctx.notes["optimiser"] = {"A": res, "B": res2, "hybrid2": p_h2, "stall": stall}
    extra = {"problem": "hover FM (Eq. 30) at CT 0.016 (ISA SL, r_c 0.82) and cruise eta (Eq. 31) at CT 0.008, "
                        "lambda_inf 0.5 (ISA 20,000 ft, r_c 0.95); torque balance and thrust at both; alpha <= "
                        "alpha(cl = 1.55); net thrust-weighted solidity 0.129; chord 0.4-2.5 x reference, "
                        "non-increasing; 8 twist + 6 chord B-spline coefficients per rotor",
             "optimum_A": f"start hybrid 1:1, weights 0.1/0.9, every metric >= the start's: {res.message}",
             "optimum_B": f"start hybrid 2:1, weights 0.3/0.7, every metric >= the start's: {res2.message}"}
    # Opt. 1 / Opt. 2: geometry and cl at hover and at cruise
    for key, stem, ci in (("Opt. 1", "opt01", 0), ("Opt. 2", "opt02", 1)):
        c = conds[ci]
        designs, rows = [], []
        for label, co, style in (("hybrid 1:1", hy1.coaxial, dict(ls="--")), ("optimum A", res.coaxial, dict())):
            tr = trim_coaxial(co.with_wake_contraction(c.wake_contraction), c.operating, c.CT, "torque-balance", st)
            r = tr.upper.r
            R = co.radius
            cu, cl = co.upper.blade.chord_at(r) / R, co.lower.blade.chord_at(r) / R
            designs.append({"label": label, "style": style, "pitch_upper": tr.upper.pitch, "pitch_lower": tr.lower.pitch,
                            "chord_upper": cu, "chord_lower": cl, "cl_upper": tr.upper.cl, "cl_lower": tr.lower.cl})
            rows += [[label, a, math.degrees(b), math.degrees(d), e, f, g, h] for a, b, d, e, f, g, h in
                     zip(r, tr.upper.pitch, tr.lower.pitch, cu, cl, tr.upper.cl, tr.lower.cl)]
        fig = design_comparison(r, designs, [(mtr.CL_MAX, "Cl_max = 1.65"), (mtr.CL_MAX - 0.1, "limit 1.55")],
                                f"{key}: hybrid 1:1 vs two-point optimum, pitch and cl at {c.name}", c.name)
        po, ps = res.performance[ci], res.start_performance[ci]
        what = (f"FM (Eq. 30) {ps.value:.4f} -> {po.value:.4f}" if c.metric == "FM" else
                f"eta (Eq. 31) {ps.value:.4f} -> {po.value:.4f}")
        extra_text = ("" if c.metric == "FM" else " In cruise the upper rotor's large inboard chord runs at negative lift "
                      "near the root: the price of the stall-free hover.")
        cap = (f"Trimmed at the {c.name} condition (CT = {c.CT}). {what}.{extra_text} Hybrid 1:1 hover stall: "
               f"{100 * stall['hybrid 1:1'][0]:.0f} % (upper) / {100 * stall['hybrid 1:1'][1]:.0f} % (lower) of the span "
               f"past stall; optimum: {100 * stall['optimum A'][0]:.0f} % / {100 * stall['optimum A'][1]:.0f} %. The "
               "optimum moves the upper rotor's blade area inboard (strong taper, higher solidity: "
               f"sigma_u = {res.coaxial.upper.solidity:.4f}, sigma_l = {res.coaxial.lower.solidity:.4f}), so the "
               "inboard sections stay below Cl_max - 0.1 in hover with less pitch, and unloads the upper tip where the "
               "tip loss makes lift expensive; the lower rotor carries relatively more load outside the upper wake.")
        _emit_named(ctx, key, stem, f"pitch, chord and lift coefficient at {c.name}, hybrid vs optimum", cap, fig,
                    ["design", "r", "pitch_upper_deg", "pitch_lower_deg", "chord_upper_over_R", "chord_lower_over_R",
                     "cl_upper", "cl_lower"], rows, extra)
    # Opt. 3: trade-off front
    # each weight optimised from both hybrid starts (the optimiser's multi-start: SLSQP is local, and
    # one start alone leaves points that another start dominates); the front is the non-dominated set
    # of every feasible optimum found, optima A and B included
    weights = (0.03, 0.3) if ctx.quick else (0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9)
    found = []
    for w in weights:
        for rr in optimise_multistart(template, mtr.two_point_conditions(w), [hy1.coaxial, hy2.coaxial], st, par,
                                      cl_margin=0.1, max_iterations=300):
            if rr.feasible:
                found.append((w, rr.performance[0].value, rr.performance[1].value))
    for rr, w in ((res, OPT_HOVER_WEIGHT), (res2, 0.3)):
        if rr.feasible:
            found.append((w, rr.performance[0].value, rr.performance[1].value))
    front = sorted({(w, a, b) for w, a, b in found
                    if not any(a2 >= a and b2 >= b and (a2 > a or b2 > b) for _, a2, b2 in found)},
                   key=lambda t: t[2])
    fig, ax = new_axes()
    if found:
        fa = np.array(found)
        ax.plot(fa[:, 2], fa[:, 1], ".", color="tab:gray", markersize=4, label="every optimum found (both starts)")
    if front:
        fr = np.array(front)
        ax.plot(fr[:, 2], fr[:, 1], "o-", color=COLORS["coaxial"], label="optimiser front: non-dominated optima")
        for w, fmv, etav in front:
            ax.annotate(f"{w:g}", (etav, fmv), fontsize=7, textcoords="offset points", xytext=(3, 3))
    rows = [["front", w, a, b, math.nan, math.nan] for w, a, b in front]
    pts = [("hybrid 1:1", hy1.coaxial, "s", "tab:red"), ("hybrid 1.5:1", mtr.hybrid(1.5)[0].coaxial, "s", "tab:orange"),
           ("hybrid 2:1", hy2.coaxial, "s", "tab:brown"), ("hover ideal", hd1.coaxial, "^", "tab:gray"),
           ("axial ideal", ad1.coaxial, "v", "tab:gray")]
    for label, co, mk, colr in pts:
        pp = [condition_performance(co, c, st, alpha_tab) for c in conds]
        tr = trim_coaxial(co, conds[0].operating, conds[0].CT, "torque-balance", st)
        su = _stalled(tr.upper)
        ax.plot(pp[1].value, pp[0].value, mk, color=colr, label=f"{label} ({100 * su:.0f} % of upper span stalled in hover)")
        rows.append([label, math.nan, pp[0].value, pp[1].value, su, _stalled(tr.lower)])
    for lab, rr, mk in (("optimum A (from hybrid 1:1)", res, "*"), ("optimum B (from hybrid 2:1)", res2, "P")):
        ax.plot(rr.performance[1].value, rr.performance[0].value, mk, color="k", markersize=10, label=lab)
        rows.append([lab, math.nan, rr.performance[0].value, rr.performance[1].value, 0.0, 0.0])
    ax.set_xlabel(r"Cruise propulsive efficiency $\eta$ (Eq. 31), CT = 0.008, $\lambda_\infty$ = 0.5")
    ax.set_ylabel("Hover FM (Eq. 30), CT = 0.016")
    ax.set_title("Opt. 3: hover/cruise trade-off of stall-free optimum blades vs the hybrid blades", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6.5, loc="lower left")
    _emit_named(ctx, "Opt. 3", "opt03", "trade-off between hover FM and cruise efficiency",
                "Each front point is a non-dominated optimum for a weight on hover FM (annotated; 1 - weight on cruise "
                "eta), optimised from both hybrid starts (grey: every optimum found), all "
                "stall-free in hover (alpha below the angle of cl = 1.55) at the same net solidity. The paper's "
                "hybrid blades lie below the front but are stalled over a large part of the upper rotor in hover; "
                "a stall-free hover costs cruise efficiency, which is why the optimum's cruise gain over the "
                "untapered hybrid is small while its hover gain is large.", fig,
                ["design", "hover_weight", "FM30_hover", "eta_cruise", "stalled_span_upper_hover",
                 "stalled_span_lower_hover"], rows, extra)
    # Opt. 4: composite efficiency along a thrust schedule
    lam = np.round(np.arange(0.0, 0.6001, 0.05), 3)
    curves, rows = [], []
    sched = lambda l: mtr.HOVER_CT + (mtr.AXIAL_CT - mtr.HOVER_CT) * min(l / mtr.AXIAL_CLIMB_RATIO, 1.0)
    for label, co, style in (("hybrid 1:1", hy1.coaxial, dict(color="tab:red", ls="--", marker="s", markersize=4)),
                             ("hybrid 2:1", hy2.coaxial, dict(color="tab:orange", ls="--", marker="^", markersize=4)),
                             ("optimum A", res.coaxial, dict(color="k", marker="o", markersize=4)),
                             ("optimum B", res2.coaxial, dict(color="tab:blue", ls=":", marker="D", markersize=4))):
        vals = []
        for l in lam:
            c = DesignCondition("s", sched(float(l)), mtr.hover_operating() if l == 0 else mtr.axial_operating(float(l)),
                                "composite", 1.0, 0.82 if l == 0 else 0.95)
            vals.append(condition_performance(co, c, st).value)
        curves.append((lam, np.array(vals), label, style))
        rows += [[label, float(l), sched(float(l)), v] for l, v in zip(lam, vals)]
    ctx.notes["composite_schedule"] = {c[2]: c[1] for c in curves}
    fig, (ax, dax) = plt.subplots(2, 1, figsize=(6.6, 7.4), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    efficiency_comparison(lam, curves, r"Composite efficiency $\eta_c$ (Eq. 35)",
                          "Opt. 4: composite efficiency along the thrust schedule", ax, ylim=(0.5, 1.0),
                          reference=0, diff_ax=dax)
    ax.set_xlabel("")
    fig.tight_layout()
    _emit_named(ctx, "Opt. 4", "opt04", "composite efficiency along a thrust schedule, hybrids vs optima",
                "Torque-balanced at CT falling linearly from 0.016 (hover, r_c 0.82) to 0.008 at lambda_inf = 0.5 (r_c 0.95; "
                "constant beyond). Mean over the schedule: " + ", ".join(
                    f"{c[2]} {np.nanmean(c[1]):.4f}" for c in curves) + ". Largest loss along the schedule: optimum A "
                f"against the 1:1 hybrid {_largest_loss(curves[2][1], curves[0][1]):.4f}, optimum B against the 2:1 "
                f"hybrid {_largest_loss(curves[3][1], curves[1][1]):.4f} (between lambda_inf = 0.05 and 0.25, not a "
                "design point). The two-point optima win at their design points; a gain over the whole speed range "
                "needs conditions in between (metric 'composite' at intermediate lambda_inf in the design case).",
                fig, ["design", "climb_ratio", "CT", "eta_composite"], rows, extra)


def mtr_tip_speed_study(ctx: _Ctx):
    """The MTR's unstated tip speed: the hover and axial optima designed and mapped at 206 m/s (this
    project's choice) and 240 m/s; the best torque-balanced system efficiency at each tip speed ratio
    (the envelope over the mean collective) for each design and tip speed.

    Parameters
    ----------
    ctx : _Ctx
        The study context: output folder ``out``, ``quick`` flag (coarser grids), the figure entries
        collected (``items``) and notes shared by the studies.
    """
    from ..plotting import new_axes

    st = mtr.mtr_settings()
    lam = _lambda_grid(ctx.quick)
    ths = _collective_grid(ctx.quick)
    base = mtr.mtr_coaxial(mtr.ROOT_CUTOUT)
    fig, ax = new_axes()
    rows, summary = [], {}
    styles = {mtr.TIP_SPEED: "-", mtr.ALTERNATIVE_TIP_SPEED: "--"}
    for vt in (mtr.TIP_SPEED, mtr.ALTERNATIVE_TIP_SPEED):
        for name, ct, rc, op, colr in (
                ("hover optimum", mtr.HOVER_CT, mtr.HOVER_WAKE_CONTRACTION, mtr.hover_operating(vt), "tab:blue"),
                ("axial optimum", mtr.AXIAL_CT, mtr.AXIAL_WAKE_CONTRACTION,
                 mtr.axial_operating(mtr.AXIAL_CLIMB_RATIO, vt), "tab:red")):
            d = ideal_coaxial(base, op, ct, "torque-balance", rc, st, design_lift="linear")
            m = axial_map(d.coaxial.with_wake_contraction(mtr.AXIAL_WAKE_CONTRACTION),
                          lambda l, vt=vt: mtr.axial_operating(float(l), vt), ths, lam, st)
            env = np.array([np.nanmax(m.eta[:, j]) if np.any(np.isfinite(m.eta[:, j])) else np.nan
                            for j in range(lam.size)])
            ax.plot(lam, env, styles[vt], color=colr, marker=".", label=f"{name}, Omega R = {vt:g} m/s")
            ok = np.isfinite(env)
            jbest = int(np.nanargmax(env)) if ok.any() else 0
            # the highest tip speed ratio still within 0.02 of the best efficiency
            hold = float(lam[ok & (env >= np.nanmax(env) - 0.02)].max()) if ok.any() else math.nan
            summary[(name, vt)] = (float(lam[jbest]), float(np.nanmax(env)) if ok.any() else math.nan, hold)
            rows += [[name, vt, float(l), e] for l, e in zip(lam, env)]
    ax.set_xlabel(r"Tip speed ratio, $\lambda_\infty = V_\infty/\Omega R$")
    ax.set_ylabel(r"Best system propulsive efficiency, $\eta$ (Eq. 31)")
    ax.set_ylim(0, 1)
    ax.set_xlim(left=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right", handlelength=3.5)
    ax.set_title("MTR: best torque-balanced efficiency at two tip speeds", fontsize=10)
    text = "; ".join(f"{n} at {v:g} m/s peaks at lambda {a:.2f} (eta {b:.3f}), within 0.02 of it up to {c:.2f}"
                     for (n, v), (a, b, c) in summary.items())
    ctx.notes["mtr_tip_speed"] = summary
    _emit_named(ctx, "MTR tip speed", "mtr_tip_speed", "the MTR studies at 206 and 240 m/s tip speed",
                "The paper does not state the MTR's tip speed; the studies use 206 m/s. Each design (ideal twist, "
                "torque balance, r_c 0.82 hover / 0.95 axial) and its map are recomputed at each tip speed: higher "
                "Mach numbers at the same tip speed ratio raise the compressible lift slope and the drag rise. "
                + text + ". The paper's statements (the hover optimum's efficiency peaks near lambda 0.35-0.40 and "
                "falls beyond; the axial optimum holds to about 0.65 and degrades above 0.7) are read against these "
                "numbers in docs/design.md.", fig, ["design", "tip_speed_m_s", "climb_ratio", "eta_best"], rows,
                _params())


def _largest_loss(a, b) -> float:
    d = np.asarray(b) - np.asarray(a)
    d = d[np.isfinite(d)]
    return float(max(np.max(d), 0.0)) if d.size else math.nan


def _alpha_table(margin):
    from ..design.optimize import _alpha_limit_table

    return _alpha_limit_table(_SEC, mtr.CL_MAX - margin)


def _jump(design) -> float:
    """Largest drop of the lower rotor's pitch between adjacent stations [deg] (the break at r_c)."""
    return float(np.max(-np.diff(_deg(design.pitch_lower))))


def reproduce_figures(out_dir: Path, quick: bool = True) -> list[dict]:
    """Write Figs. 23-39 and 42-53 (PNG + CSV) and the optimiser comparison (Opt. 1-4) into
    ``out_dir``, with the MTR tip-speed comparison.

    Parameters
    ----------
    out_dir : str or path-like
        The output folder (created if missing).
    quick : bool, optional
        Coarser sweep grids and a shorter trade-off front (well under a minute).

    Returns
    -------
    list of dict
        One dict per figure with keys figure, title, caption, png, csv.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ctx = _Ctx(out, bool(quick))
    harrington_study(ctx)
    mtr_studies(ctx)
    mtr_tip_speed_study(ctx)
    optimiser_study(ctx)
    return list(ctx.items)
