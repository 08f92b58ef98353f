"""Momentum theory and BEMT against Harrington's rotors: the paper's Table 1, Figs. 4-8 and 20-22,
the stall sweep and the validation error table, for :func:`coaxrotor.reproduce.reproduce`.

Each study writes its PNG (with the data behind it as CSV) or table (CSV and Markdown) into the
report's folder and adds its entry to the :class:`~coaxrotor.reproduce.report.Report`.
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis import compare_with_measurements, interference_factors, sweep_coaxial, sweep_single
from ..bemt import BEMTSettings
from ..cases import harrington as H
from ..io.writers import atomic_write_text, provenance_lines, save_figure, write_csv
from ..metrics import (
    figure_of_merit,
    figure_of_merit_coleman,
    figure_of_merit_equal_sharing,
    figure_of_merit_thrust_sharing,
    induced_power_factor,
)
from ..momentum import fit_power_polars, power_coaxial_eq22, power_single, table1
from ..plotting import COLORS, new_axes, performance_polar, xy_curves
from .report import Item, Report, markdown_table


def _measured(rotor):
    pts = H.load_measurements(rotor)
    sets = {}
    for p in pts:
        sets.setdefault((p.configuration, p.rotors_running, p.tip_speed_ft_s), []).append(p)
    return {k: (np.array([p.CT for p in v]), np.array([p.CP for p in v])) for k, v in sets.items()}


MARKERS = {"upper+lower": "o", "lower only": "^", "upper only": "v"}


def _set_label(key):
    conf, running, ts = key
    name = "coaxial" if conf == "coaxial" else running
    return f"Harrington {name}, {ts:g} ft/s"


def _set_color(key):
    conf, running, _ = key
    return COLORS["coaxial"] if conf == "coaxial" else COLORS.get(running, "tab:orange")


# ---------------------------------------------------------------------------------------------
def table_1(rep: Report):
    """The paper's Table 1: minimum induced power factors of a coaxial from the appendix equations (A1-A25).

    Writes table1.csv and table1.md.

    Parameters
    ----------
    rep : Report
        The report: files are written into ``rep.out`` and the entry added to it.
    """
    rows = table1()
    header = ["case", "description", "v_l/v_u", "kappa_int (Table 1, appendix ratio)",
              "P_i/(2 P_i iso at W/2)", "P_i/(P_i iso at own thrusts)", "CTu/CTl"]
    data = [[r.case, r.description, r.lower_inflow_ratio, r.kappa_int, r.kappa_int_half_thrust,
             r.kappa_int_own_thrusts, r.thrust_sharing] for r in rows]
    write_csv(rep.out / "table1.csv", header, data, provenance_lines())
    md = markdown_table(header, data)
    atomic_write_text(rep.out / "table1.md", md + "\n")
    rep.add(Item("table1", "Table 1: minimum induced power factors of a coaxial (momentum theory)",
                 "Computed from the appendix equations (A1-A25). The paper's values 1.414, 1.414, 1.281, 1.219 are "
                 "the appendix ratio; the two power ratios show that for Case 4 the printed 1.219 is an average of "
                 "the rotors' induced velocities, not a power ratio (see coaxrotor.momentum).",
                 csv="table1.csv", markdown=md))


def figs_4_5(rep: Report):
    """Figs. 4-5: momentum theory (Eqs. 21-22) against Harrington rotors 1 and 2, with the paper's
    constants (kappa 1.1, kappa_int 1.26, Cd0 0.011) and constants fitted to each rotor's data.

    Writes fig04/fig05 .png and .csv and a note with the fitted constants.

    Parameters
    ----------
    rep : Report
        The report: files are written into ``rep.out`` and the entry added to it.
    """
    for fig_no, rotor in ((4, 1), (5, 2)):
        sets = _measured(rotor)
        sigma = H.SOLIDITY[rotor]
        single = [v for k, v in sets.items() if k[0] == "single"]
        coax = [v for k, v in sets.items() if k[0] == "coaxial"]
        sct = np.concatenate([s[0] for s in single]); scp = np.concatenate([s[1] for s in single])
        cct = np.concatenate([c[0] for c in coax]); ccp = np.concatenate([c[1] for c in coax])
        fit = fit_power_polars(sct, scp, cct, ccp, sigma)
        ct_s = np.linspace(0, max(sct.max(), 1e-4) * 1.1, 60)
        ct_c = np.linspace(0, cct.max() * 1.1, 60)
        paper = dict(kappa=1.1, kappa_int=1.26, cd0=0.011)
        cp_s_p = power_single(ct_s, paper["kappa"], paper["cd0"], sigma)
        cp_c_p = power_coaxial_eq22(ct_c, paper["kappa"], paper["kappa_int"], paper["cd0"], sigma)
        cp_s_f = power_single(ct_s, fit.kappa, fit.cd0, sigma)
        cp_c_f = power_coaxial_eq22(ct_c, fit.kappa, fit.kappa_int, fit.cd0, sigma)
        fig, ax = new_axes()
        curves = [
            (cp_s_p, ct_s, r"Eq. 21 single, $\kappa$=1.1, $C_{d0}$=0.011", dict(color=COLORS["single"])),
            (cp_c_p, ct_c, r"Eq. 22 coaxial, $\kappa_{int}$=1.26", dict(color=COLORS["coaxial"])),
            (cp_s_f, ct_s, f"fit: $\\kappa$={fit.kappa:.3f}, $C_{{d0}}$={fit.cd0:.4f}", dict(color=COLORS["single"], ls="--")),
            (cp_c_f, ct_c, f"fit: $\\kappa_{{int}}$={fit.kappa_int:.3f} "
             f"($\\times\\sqrt{{2}}$ = {fit.kappa_int * math.sqrt(2.0):.3f} vs two isolated rotors)",
             dict(color=COLORS["coaxial"], ls="--")),
        ]
        pts = [(v[0], v[1], _set_label(k), MARKERS.get(k[1], "s"), _set_color(k)) for k, v in sets.items()]
        performance_polar(curves, pts, ax, f"Fig. {fig_no}: momentum theory vs Harrington rotor {rotor}")
        save_figure(ax.figure, rep.out / f"fig{fig_no:02d}.png")
        rows = [["Eq21_paper", c, p] for c, p in zip(ct_s, cp_s_p)] + [["Eq22_paper", c, p] for c, p in zip(ct_c, cp_c_p)]
        rows += [["Eq21_fit", c, p] for c, p in zip(ct_s, cp_s_f)] + [["Eq22_fit", c, p] for c, p in zip(ct_c, cp_c_f)]
        for k, v in sets.items():
            rows += [["measured " + _set_label(k), c, p] for c, p in zip(*v)]
        write_csv(rep.out / f"fig{fig_no:02d}.csv", ["series", "CT", "CP"], rows,
                  provenance_lines(extra={"fit": f"kappa={fit.kappa:.4f} kappa_int={fit.kappa_int:.4f} Cd0={fit.cd0:.5f} "
                                                 f"rms={fit.rms_relative_error:.4f}"}))
        rep.add(Item(f"fig{fig_no}", f"Fig. {fig_no}: simple momentum theory vs Harrington rotor {rotor}",
                     f"Eqs. 21-22 with the paper's kappa = 1.1, kappa_int = 1.26, Cd0 = 0.011 (solid) and with our "
                     f"least-squares fit to this rotor's data (dashed): kappa = {fit.kappa:.3f}, kappa_int = "
                     f"{fit.kappa_int:.3f}, Cd0 = {fit.cd0:.4f} (RMS CP error {100 * fit.rms_relative_error:.1f}%). "
                     "kappa_int uses Eq. 22's printed normalisation (one rotor carrying W): a value below 1 does "
                     "not mean that the coaxial beats two isolated rotors. Against two isolated rotors each carrying "
                     f"W/2 (Table 1's base) the interference factor is sqrt 2 larger, {fit.kappa_int * math.sqrt(2.0):.3f} "
                     "(a loss), and against one rotor of the same disk area carrying W it is "
                     f"{fit.kappa_int:.3f}.",
                     png=f"fig{fig_no:02d}.png", csv=f"fig{fig_no:02d}.csv"))
        rep.notes.append(f"Fig. {fig_no} fit: kappa={fit.kappa:.3f}, kappa_int={fit.kappa_int:.3f}, Cd0={fit.cd0:.4f}")


def _bemt_curves(rotor_no, fidelity, settings):
    co = H.harrington_rotor(rotor_no, fidelity)
    settings = H.bemt_settings(fidelity, n_stations=settings.n_stations)
    sets = _measured(rotor_no)
    curves = {}
    for key, (ct, cp) in sets.items():
        op = H.operating_point(key[2])
        targets = np.linspace(max(ct.min(), 1e-4), ct.max() * 1.05, 24)
        if key[0] == "coaxial":
            sw = sweep_coaxial(co, op, targets, "torque-balance", settings)
        else:
            rot = co.lower if "lower" in key[1] else co.upper
            sw = sweep_single(rot, op, targets, settings)
        curves[key] = sw
    return co, sets, curves


def figs_6_7_20_21_22(rep: Report, settings: BEMTSettings):
    """Figs. 6-7 (CT against CP) and 20-21 (FM, Coleman's Eq. 23) of BEMT against Harrington rotors 1
    and 2 for both fidelities ("paper" and "best"), and Fig. 22 (FM on the thrust-sharing Eq. 30, rotor 2).

    Parameters
    ----------
    rep : Report
        The report: files are written into ``rep.out`` and the entry added to it.
    settings : BEMTSettings
        Only its ``n_stations`` is used (the fidelities' own presets give the rest).
    """
    for rotor_no, fig_polar, fig_fm in ((1, 6, 20), (2, 7, 21)):
        data = {fid: _bemt_curves(rotor_no, fid, settings) for fid in ("paper", "best")}
        _, sets, _ = data["paper"]
        # polar
        fig, ax = new_axes()
        curves, rows = [], []
        for fid, ls in (("paper", "-"), ("best", "--")):
            co, _, sw = data[fid]
            for key, s in sw.items():
                cp = s.values(lambda r: r.CP)
                ct = s.values(lambda r: r.CT)
                name = "coaxial" if key[0] == "coaxial" else key[1]
                curves.append((cp, ct, f"BEMT ({fid}) {name}", dict(color=_set_color(key), ls=ls)))
                rows += [[fid, _set_label(key).replace("Harrington ", ""), a, b] for a, b in zip(ct, cp)]
        pts = [(v[0], v[1], _set_label(k), MARKERS.get(k[1], "s"), _set_color(k)) for k, v in sets.items()]
        for k, v in sets.items():
            rows += [["measured", _set_label(k), a, b] for a, b in zip(*v)]
        performance_polar(curves, pts, ax, f"Fig. {fig_polar}: BEMT vs Harrington rotor {rotor_no}")
        save_figure(ax.figure, rep.out / f"fig{fig_polar:02d}.png")
        write_csv(rep.out / f"fig{fig_polar:02d}.csv", ["model", "series", "CT", "CP"], rows, provenance_lines())
        rep.add(Item(f"fig{fig_polar}", f"Fig. {fig_polar}: BEMT vs Harrington rotor {rotor_no} (thrust vs power)",
                     "Solid: the paper's settings (lift slope 2 pi, Cd0 = 0.011, untapered, no root cutout, r_c = 0.82, "
                     "Prandtl tip loss); dashed: best physics (real planform and root cutout, thickness- and "
                     "Reynolds-dependent drag, the lower rotor's induced inflow at the upper rotor, general-angle form "
                     "with swirl). Coaxial "
                     "trimmed to torque balance at each thrust.",
                     png=f"fig{fig_polar:02d}.png", csv=f"fig{fig_polar:02d}.csv"))
        # FM, Coleman (Eq. 23), against CT/sigma
        fig, ax = new_axes()
        curves, rows, pts = [], [], []
        for fid, ls in (("paper", "-"), ("best", "--")):
            co, _, sw = data[fid]
            for key, s in sw.items():
                ct = s.values(lambda r: r.CT)
                cp = s.values(lambda r: r.CP)
                sig = co.solidity if key[0] == "coaxial" else co.upper.solidity
                fm = figure_of_merit_coleman(ct, cp)
                name = "coaxial" if key[0] == "coaxial" else key[1]
                curves.append((ct / sig, fm, f"BEMT ({fid}) {name}", dict(color=_set_color(key), ls=ls)))
                rows += [[fid, _set_label(key).replace("Harrington ", ""), a, b, c] for a, b, c in zip(ct / sig, ct, fm)]
        for k, (ct, cp) in sets.items():
            sig = H.SOLIDITY[rotor_no] * (2 if k[0] == "coaxial" else 1)
            fm = figure_of_merit_coleman(ct, cp)
            pts.append((ct / sig, fm, _set_label(k), MARKERS.get(k[1], "s"), _set_color(k)))
            rows += [["measured", _set_label(k), a, b, c] for a, b, c in zip(ct / sig, ct, fm)]
        xy_curves(curves, pts, ax, r"Blade loading coefficient, $C_T/\sigma$", "Figure of merit (Coleman, Eq. 23)",
                  f"Fig. {fig_fm}: FM (Coleman) - Harrington rotor {rotor_no}", legend_loc="lower right")
        ax.set_ylim(0, 0.8)
        ax.set_xlim(left=0)
        save_figure(ax.figure, rep.out / f"fig{fig_fm:02d}.png")
        write_csv(rep.out / f"fig{fig_fm:02d}.csv", ["model", "series", "CT_over_sigma", "CT", "FM_coleman"], rows,
                  provenance_lines())
        rep.add(Item(f"fig{fig_fm}", f"Fig. {fig_fm}: figure of merit by Coleman's definition, Harrington rotor {rotor_no}",
                     "FM = CW^1.5 / (sqrt 2 CP) against CT/sigma (sigma of the rotors running: 2 sigma for the "
                     "coaxial). On this definition the coaxial appears at least as efficient as the single rotor.",
                     png=f"fig{fig_fm:02d}.png", csv=f"fig{fig_fm:02d}.csv"))
        if rotor_no == 2:
            _fig22(rep, data, sets)


def _fig22(rep, data, sets):
    fig, ax = new_axes()
    curves, rows, pts = [], [], []
    co, _, sw = data["paper"]
    for key, s in sw.items():
        if key[0] == "coaxial":
            ctu = s.values(lambda r: r.upper.CT)
            ctl = s.values(lambda r: r.lower.CT)
            cpu = s.values(lambda r: r.upper.CP)
            cpl = s.values(lambda r: r.lower.CP)
            cw, cp = ctu + ctl, cpu + cpl
            x = cw / co.solidity
            fm_sys = figure_of_merit_thrust_sharing(ctu, ctl, cp)
            fm_eq = figure_of_merit_equal_sharing(cw, cp)
            fm_u = figure_of_merit(ctu, cpu)
            fm_l = figure_of_merit(ctl, cpl)
            curves += [(x, fm_sys, "BEMT coaxial system (Eq. 30)", dict(color=COLORS["coaxial"])),
                       (x, fm_eq, "BEMT coaxial, equal sharing (Eq. 27)", dict(color=COLORS["coaxial"], ls=":")),
                       (x, fm_u, "BEMT upper rotor", dict(color=COLORS["upper"])),
                       (x, fm_l, "BEMT lower rotor", dict(color=COLORS["lower"]))]
            rows += [["BEMT", a, b, c, d, e, f] for a, b, c, d, e, f in zip(x, cw, fm_sys, fm_eq, fm_u, fm_l)]
        else:
            ct = s.values(lambda r: r.CT)
            cp = s.values(lambda r: r.CP)
            x = ct / co.upper.solidity
            fm = figure_of_merit(ct, cp)
            curves.append((x, fm, f"BEMT single ({key[1]})", dict(color=COLORS["single"])))
            rows += [["BEMT single", a, b, c, math.nan, math.nan, math.nan] for a, b, c in zip(x, ct, fm)]
    for k, (ct, cp) in sets.items():
        if k[0] == "coaxial":
            x = ct / (2 * H.SOLIDITY[2])
            fm = figure_of_merit_equal_sharing(ct, cp)
            pts.append((x, fm, "Harrington coaxial (Eq. 27: split not measured)", "o", COLORS["coaxial"]))
            rows += [["measured coaxial Eq27", a, b, math.nan, c, math.nan, math.nan] for a, b, c in zip(x, ct, fm)]
        else:
            x = ct / H.SOLIDITY[2]
            fm = figure_of_merit(ct, cp)
            pts.append((x, fm, f"Harrington single ({k[1]}, {k[2]:g} ft/s)", "^", COLORS["single"]))
            rows += [["measured single", a, b, c, math.nan, math.nan, math.nan] for a, b, c in zip(x, ct, fm)]
    xy_curves(curves, pts, ax, r"Blade loading coefficient, $C_T/\sigma$", "Figure of merit",
              "Fig. 22: FM on the thrust-sharing definition - Harrington rotor 2", legend_loc="lower right")
    ax.set_ylim(0, 0.8)
    ax.set_xlim(left=0)
    save_figure(ax.figure, rep.out / "fig22.png")
    write_csv(rep.out / "fig22.csv", ["series", "CT_over_sigma", "CT", "FM_thrust_sharing_eq30", "FM_equal_sharing_eq27",
                                      "FM_upper", "FM_lower"], rows, provenance_lines())
    rep.add(Item("fig22", "Fig. 22: figure of merit on the thrust-sharing definition (Eq. 30), Harrington rotor 2",
                 "Paper settings, torque balance. The upper rotor works at a good FM, the lower rotor (in the upper "
                 "slipstream) at a much lower one; on Eq. 30 the system FM lies between them and below the single "
                 "rotor's, unlike Coleman's definition (Fig. 21).",
                 png="fig22.png", csv="fig22.csv"))


def fig_8(rep: Report, settings: BEMTSettings):
    """Fig. 8: induced power factors of Harrington rotor 1 (paper fidelity, 500 ft/s) against CT/sigma,
    single and coaxial (torque balance), with and without Prandtl tip loss.

    Parameters
    ----------
    rep : Report
        The report: files are written into ``rep.out`` and the entry added to it.
    settings : BEMTSettings
        The BEMT settings; the tip loss is set to "prandtl" and "none" in turn.
    """
    co = H.harrington_rotor(1, "paper")
    op = H.operating_point(500)
    sigma = co.upper.solidity
    cts = np.linspace(0.02, 0.14, 13)
    rows, curves = [], []
    for tip, ls in (("prandtl", "-"), ("none", "--")):
        st = BEMTSettings(**{**settings.__dict__, "tip_loss": tip})
        single = sweep_single(co.upper, op, cts * sigma, st)
        k_single = single.values(induced_power_factor)
        coax = sweep_coaxial(co, op, 2 * cts * sigma, "torque-balance", st)
        k_int, k_net = [], []
        for r, ok in zip(coax.results, coax.converged):
            f = interference_factors(co, op, r, st) if ok else None
            k_int.append(f.kappa_int if f else math.nan)
            k_net.append(f.kappa_net if f else math.nan)
        label = "with tip loss" if tip == "prandtl" else "no tip loss"
        curves += [(cts, k_single, rf"single rotor $\kappa$, {label}", dict(color=COLORS["single"], ls=ls)),
                   (cts, np.array(k_int), rf"coaxial $\kappa_{{int}}$, {label}", dict(color=COLORS["lower"], ls=ls)),
                   (cts, np.array(k_net), rf"coaxial net $\kappa_{{int}}\kappa$, {label}", dict(color=COLORS["coaxial"], ls=ls))]
        rows += [[tip, a, b, c, d] for a, b, c, d in zip(cts, k_single, k_int, k_net)]
    from ..momentum import coaxial_momentum

    k_mt = coaxial_momentum(0.005, "torque-balance", wake_contraction=co.wake_contraction).kappa_int_own_thrusts
    curves.append((cts, np.full(cts.size, k_mt), rf"momentum theory $\kappa_{{int}}$, torque balance, $r_c$ = "
                   f"{co.wake_contraction:g}", dict(color="grey", ls=":")))
    fig, ax = new_axes()
    xy_curves(curves, (), ax, r"Blade loading coefficient, $C_T/\sigma$ (per rotor)", "Induced power factor",
              "Fig. 8: induced power factors - Harrington rotor 1 (BEMT)", legend_loc="upper center")
    ax.set_ylim(0.95, 1.85)
    save_figure(ax.figure, rep.out / "fig08.png")
    write_csv(rep.out / "fig08.csv", ["tip_loss", "CT_over_sigma", "kappa_single", "kappa_int", "kappa_net"], rows,
              provenance_lines(extra={"momentum theory kappa_int (torque balance, same r_c, own thrusts)": f"{k_mt:.4f}"}))
    mask = (cts >= 0.04) & (cts <= 0.12)
    with_tip = [r for r in rows if r[0] == "prandtl"]
    ks = np.array([r[2] for r in with_tip])[mask]
    ki = np.array([r[3] for r in with_tip])[mask]
    kn = np.array([r[4] for r in with_tip])[mask]
    rep.notes.append(f"Fig. 8 (with tip loss, CT/sigma 0.04-0.12): kappa = {ks.mean():.3f} "
                     f"({ks.min():.3f}-{ks.max():.3f}), kappa_int = {ki.mean():.3f}, net = {kn.mean():.3f}")
    rep.add(Item("fig8", "Fig. 8: induced power factors, single and coaxial, with and without tip losses",
                 f"Paper settings, torque balance; per-rotor CT/sigma. With tip loss over CT/sigma 0.04-0.12: single "
                 f"kappa {ks.mean():.3f}, interference kappa_int {ki.mean():.3f}, net {kn.mean():.3f} (paper: about "
                 "1.10, 1.28 and 1.38).", png="fig08.png", csv="fig08.csv"))


def stall_sweep(rep: Report, settings: BEMTSettings):
    """Hover FM of a coaxial through stall: torque balance at each upper collective (issue: stall).

    Harrington rotor 2 (paper planform) with NACA 0012 tables, general-form BEMT, 327 ft/s, upper
    collectives 3-41 deg.

    Parameters
    ----------
    rep : Report
        The report: files are written into ``rep.out`` and the entry added to it.
    settings : BEMTSettings
        Only its ``n_stations`` is used (the fidelities' own presets give the rest).
    """
    import warnings

    from ..airfoils import naca0012
    from ..analysis import torque_balanced_collective_sweep

    co = H.harrington_rotor(2, "paper", section=naca0012())
    st = BEMTSettings(form="general", n_stations=settings.n_stations)
    op = H.operating_point(327)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # inboard Reynolds numbers below the table: reported in the caption
        res = [r for r in torque_balanced_collective_sweep(co, op, np.radians(np.arange(3.0, 42.0, 1.0)), st)
               if r.converged and r.lower.CT > 0]
    sig = co.upper.solidity
    ctu = np.array([r.upper.CT for r in res])
    ctl = np.array([r.lower.CT for r in res])
    cpu = np.array([r.upper.CP for r in res])
    cpl = np.array([r.lower.CP for r in res])
    cw, cp = ctu + ctl, cpu + cpl
    fm_sys = figure_of_merit_thrust_sharing(ctu, ctl, cp)
    fm_u, fm_l = figure_of_merit(ctu, cpu), figure_of_merit(ctl, cpl)
    cols = np.degrees([r.upper.collective for r in res])
    k_max = int(np.argmax(cw))
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    a1.plot(cw, fm_sys, color=COLORS["coaxial"], marker=".", label="system (Eq. 30) vs system CT")
    a1.plot(ctu, fm_u, color=COLORS["upper"], marker=".", label="upper rotor vs its CT")
    a1.plot(ctl, fm_l, color=COLORS["lower"], marker=".", label="lower rotor vs its CT")
    a1.set_xlabel(r"Thrust coefficient, $C_T$")
    a1.set_ylabel("Figure of merit")
    a2.plot(cw / (2 * sig), fm_sys, color=COLORS["coaxial"], marker=".", label=r"system vs $C_W/2\sigma$")
    a2.plot(ctu / sig, fm_u, color=COLORS["upper"], marker=".", label=r"upper vs $C_{T_u}/\sigma$")
    a2.plot(ctl / sig, fm_l, color=COLORS["lower"], marker=".", label=r"lower vs $C_{T_l}/\sigma$")
    a2.set_xlabel(r"Blade loading coefficient, $C_T/\sigma$")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.set_ylim(0, 0.8)
        a.set_xlim(left=0)
        a.legend(fontsize=8, loc="lower center")
    fig.suptitle("Stall-limited hover of a torque-balanced coaxial (Harrington rotor 2 planform, NACA 0012 table)",
                 fontsize=10)
    save_figure(fig, rep.out / "stall_sweep.png")
    plt.close(fig)
    rows = [[a, b, c, d, e, f, g, h] for a, b, c, d, e, f, g, h in zip(cols, np.degrees([r.lower.collective for r in res]),
                                                                       ctu, ctl, cp, fm_sys, fm_u, fm_l)]
    write_csv(rep.out / "stall_sweep.csv", ["collective_upper_deg", "collective_lower_deg", "CT_upper", "CT_lower",
                                            "CP", "FM_system_eq30", "FM_upper", "FM_lower"], rows, provenance_lines())
    rep.notes.append(f"Stall sweep: maximum system CT {cw[k_max]:.4f} at upper collective {cols[k_max]:.0f} deg; "
                     f"beyond it thrust falls and the FM curves fold back")
    rep.add(Item("stall", "Hover figure of merit through stall (torque balance at each collective)",
                 "Harrington rotor 2 planform with the shipped NACA 0012 table (Reynolds and Mach number per "
                 "station; the innermost stations lie below the table's Re range and are held at its edge), "
                 "general-angle BEMT, 327 ft/s; the upper collective is swept and the lower collective set for "
                 "CQu = CQl at each point. Past maximum thrust the curves double back, as in the paper's Figs. "
                 "32-33; the upper rotor, carrying more thrust, stalls first.",
                 png="stall_sweep.png", csv="stall_sweep.csv"))


def validation_table(rep: Report, settings: BEMTSettings):
    """The validation error table: RMS and largest CP error [%] of each model against each of
    Harrington's data sets (all points and the certain markers only), both rotors.

    Models: paper settings, best physics (fitted drag level), best physics unfitted, and best
    physics with NeuralFoil sections. Writes validation_errors.csv and .md.

    Parameters
    ----------
    rep : Report
        The report: files are written into ``rep.out`` and the entry added to it.
    settings : BEMTSettings
        Only its ``n_stations`` is used (the fidelities' own presets give the rest).
    """
    header = ["rotor", "model", "points", "configuration", "rotors_running", "tip_speed_ft_s", "n",
              "rms_error_percent", "max_abs_error_percent"]
    rows = []
    from ..airfoils import naca4_family

    models = (("paper", "paper settings", {}), ("best", "best physics", {}),
              ("best", "best physics, unfitted drag level", {"fit_drag_level": False}),
              ("best", "best physics, NeuralFoil sections (tripped, nothing fitted)",
               {"section": naca4_family("tripped")}))
    for rotor in (1, 2):
        for fid, label, kw in models:
            for which, pts in (("all", H.load_measurements(rotor)), ("certain markers", H.usable_measurements(rotor))):
                cmp = compare_with_measurements(H.harrington_rotor(rotor, fid, **kw), pts,
                                                H.bemt_settings(fid, n_stations=settings.n_stations))
                for s in cmp.summary:
                    rows.append([rotor, label, which, s.configuration, s.rotors_running, s.tip_speed_ft_s, s.n,
                                 100 * s.rms_error, 100 * s.max_abs_error])
    write_csv(rep.out / "validation_errors.csv", header, rows, provenance_lines())
    md = markdown_table(header, rows, "{:.2f}")
    atomic_write_text(rep.out / "validation_errors.md", md + "\n")
    rep.add(Item("validation", "Validation: BEMT power against Harrington's measurements",
                 "Each measured point: the model trimmed to the measured thrust as flown (torque balance for the "
                 "coaxial) and the relative CP error; RMS per data set. 'certain markers' leaves out the points "
                 "the digitizer flagged 'overlap' (identity uncertain). The best-physics zero-lift drag level is "
                 f"fitted once per rotor to its profile-dominated points (levels {H.profile_drag_level(1):.3f}, "
                 f"{H.profile_drag_level(2):.3f} of Hoerner's turbulent value). The NeuralFoil rows use the tripped "
                 "NeuralFoil NACA 00xx family at each station's thickness, Reynolds and Mach number instead "
                 "(issue 3's realistic sections; docs/airfoils.md).",
                 csv="validation_errors.csv", markdown=md))
