"""Propeller studies for ``coaxrotor reproduce`` and the validation report (issue 6).

:func:`reproduce_figures` writes, when the shared reference data are present (else it returns an
empty list): the comparison with the UIUC APC 10x7 SF and NACA Report 658 measurements (CT, CP,
efficiency against J, measured points and predicted curves), the RMS-error table, the effect of the
physics switches, the contra-rotating NACA 658 pair against the single propeller at the same total
thrust with and without the front rotor's swirl reaching the rear rotor, and the shape check
against the second-hand NACA Report 747 curves. Each figure comes with the CSV of its data.

:func:`validation_comparisons` and :func:`contra_study` return the numbers (used by the tests and
the CLI); nothing here prints.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..airfoils.tables import TableRangeWarning
from ..bemt import solve_coaxial, solve_rotor
from ..bemt.solver import prepare_coaxial, prepare_rotor
from ..cases.propellers import builtin_propeller, naca658_blade
from ..io.writers import provenance_lines, save_figure, write_csv
from ..io import propeller_data as ref
from ..propeller.conventions import CT_PROP_PER_CT, operating_point
from ..propeller.models import PAIR_OPTIONS, PropellerPhysics, contra_rotating_pair
from ..propeller.solver import sweep_advance_ratio
from ..propeller.validation import FLOOR_CT, FLOOR_CP, FLOOR_ETA, PropellerComparison, compare_propeller
from ..trim import CollectiveRange, trim_coaxial

VALIDATION_SETS = (("apc10x7sf", ref.UIUC_APC10X7SF_AXIAL), ("naca658", ref.NACA658_DATA))
FLOOR_GROUPS = {"naca658": ("beta=15deg", "beta=25deg", "beta=35deg")}  # apc10x7sf: every run
PAIR_COLLECTIVES = CollectiveRange(math.radians(-5.0), math.radians(80.0))  # propeller blade angles at 0.75 R
CONTRA_SEPARATION = 0.2  # z/R of the contra-rotating pair (an assumption; Report 747 spacing not at hand)


def data_available() -> bool:
    """Whether the shared measurement files of :data:`VALIDATION_SETS` are present.

    Returns
    -------
    bool
        True when every file is found (``shared/validation/reference``).
    """
    return all(ref.reference_file(f, required=False) for _, f in VALIDATION_SETS)


def validation_comparisons(physics: PropellerPhysics = PropellerPhysics(), names=None) -> dict[str, PropellerComparison]:
    """{name: comparison} for the built-in propellers with shared measurements.

    Parameters
    ----------
    physics : PropellerPhysics, optional
        Physics switches of the propeller models (default: the best model).
    names : iterable of str, optional
        Only these of "apc10x7sf", "naca658" (None: both).

    Returns
    -------
    dict of str to PropellerComparison
        The comparison of each propeller with its measurement file.
    """
    out = {}
    for name, fname in VALIDATION_SETS:
        if names is not None and name not in names:
            continue
        model = builtin_propeller(name, physics)
        out[name] = compare_propeller(model, ref.read_propeller_measurements(ref.reference_file(fname)))
    return out


# Diagnostic perturbations of the sensitivity study (docs/propeller.md, "What the misses come from"):
# (label, propeller, PropellerPhysics changes, uniform blade-angle offset [deg]). None of these is a
# model: each asks "what would it take", for the note of issue 6.
SENSITIVITY_CASES = (
    ("model as written", "apc10x7sf", {}, 0.0),
    ("pitch +1 deg (uniform)", "apc10x7sf", {}, 1.0),
    ("pitch +2 deg (uniform)", "apc10x7sf", {}, 2.0),
    ("free transition (n_crit 9)", "apc10x7sf", {"transition": "free"}, 0.0),
    ("Reynolds fixed at 1e5", "apc10x7sf", {"reynolds": 1e5}, 0.0),
    ("model as written", "naca658", {}, 0.0),
    ("lift x 0.90 about alpha_0", "naca658", {"lift_scale": 0.90}, 0.0),
    ("lift x 0.85 about alpha_0", "naca658", {"lift_scale": 0.85}, 0.0),
    ("incompressible sections", "naca658", {"mach": "incompressible"}, 0.0),
    ("free transition (n_crit 9)", "naca658", {"transition": "free"}, 0.0),
    ("pitch -0.5 deg (uniform)", "naca658", {}, -0.5),
    ("lift x 0.90 and pitch -0.5 deg", "naca658", {"lift_scale": 0.90}, -0.5),
)


def sensitivity_study(cases=SENSITIVITY_CASES) -> list[dict]:
    """RMS errors of the validation data sets under the diagnostic perturbations ``cases`` (label,
    propeller, PropellerPhysics changes, uniform blade-angle offset [deg]): one row per case and
    data set (NACA 658: the floored 15, 25, 35 deg). Evidence for the validation note, not a model.

    Parameters
    ----------
    cases : sequence of tuple, optional
        (label, propeller name, PropellerPhysics changes, blade-angle offset [deg]); default
        :data:`SENSITIVITY_CASES`.

    Returns
    -------
    list of dict
        Rows with keys case, propeller, data_set, n_used, rms_CT, rms_CP (relative [-]),
        rms_efficiency (absolute [-]), bias_CT, bias_CP and floors_met.
    """
    from dataclasses import replace

    rows = []
    files = dict(VALIDATION_SETS)
    for label, name, changes, dbeta in cases:
        physics = PropellerPhysics(**changes)
        pts = ref.read_propeller_measurements(ref.reference_file(files[name]))
        if name == "naca658":
            models = [builtin_propeller(f"naca658-{b}deg", physics) for b in (15, 25, 35)]
        else:
            models = [builtin_propeller(name, physics)]
        for model in models:
            model = replace(model, collective=model.collective + math.radians(dbeta))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", TableRangeWarning)
                cmp = compare_propeller(model, pts)
            for s_ in cmp.summary:
                rows.append({"case": label, "propeller": name, "data_set": s_.group, "n_used": s_.n_used,
                             "rms_CT": s_.rms_CT, "rms_CP": s_.rms_CP, "rms_efficiency": s_.rms_efficiency,
                             "bias_CT": s_.bias_CT, "bias_CP": s_.bias_CP, "floors_met": s_.meets_floors()})
    return rows


def sensitivity_table(rows=None) -> str:
    """Plain-text table of :func:`sensitivity_study` (and the NACA 658 reading resolution).

    Parameters
    ----------
    rows : list of dict, optional
        Rows of :func:`sensitivity_study` (None: computed).

    Returns
    -------
    str
        The table, RMS errors of CT and CP in %.
    """
    rows = sensitivity_study() if rows is None else rows
    lines = [f"{'case':>32s} {'data set':>36s} {'n':>3s} {'CT rms%':>8s} {'CP rms%':>8s} {'eta rms':>8s} floors"]
    for r in rows:
        lines.append(f"{r['case']:>32s} {r['data_set']:>36s} {r['n_used']:3d} {100 * r['rms_CT']:8.2f} "
                     f"{100 * r['rms_CP']:8.2f} {r['rms_efficiency']:8.4f} {'met' if r['floors_met'] else 'NOT':>6s}")
    res = reading_resolution(ref.read_propeller_measurements(ref.reference_file(ref.NACA658_DATA)))
    lines.append("NACA 658 reading resolution (CT, CP to 0.001): RMS bounds over the floor points")
    for g, (ct, cp, eta) in res.items():
        lines.append(f"{'':>32s} {g:>36s} {'':>3s} {100 * ct:8.2f} {100 * cp:8.2f} {eta:8.4f}")
    return "\n".join(lines)


def reading_resolution(points, resolution: float = 0.001,
                       efficiency_threshold: float = 0.3) -> dict[str, tuple[float, float, float]]:
    """{data set: (RMS CT, RMS CP, RMS efficiency)} that the QUANTISATION of the tabulated values
    alone implies over the floor points (measured efficiency > threshold, CT, CP > 0). The NACA 658
    file gives CT and CP to ``resolution`` = 0.001 (readings of the report's faired curves), so
    each may be off by d = resolution/2: relative d/CT and d/CP, and efficiency J CT/CP by
    eta (d/CT + d/CP) to first order. These are bounds (for uniformly distributed reading errors
    the RMS is 1/sqrt(3) of them): a model reproducing the true curve exactly would still show
    errors of this order against the readings.

    Parameters
    ----------
    points : iterable of MeasuredPropellerPoint
        The measured points.
    resolution : float, optional
        Resolution of the tabulated CT and CP [-].
    efficiency_threshold : float, optional
        Only points with measured efficiency above this [-] (the floor points).

    Returns
    -------
    dict of str to tuple of float
        Per data set: (RMS relative CT, RMS relative CP, RMS absolute efficiency) bounds [-].
    """
    d = 0.5 * float(resolution)
    groups: dict[str, list] = {}
    for p in points:
        if p.measured_efficiency > efficiency_threshold and p.CT_prop > 0 and p.CP_prop > 0:
            groups.setdefault(p.group, []).append(p)
    out = {}
    for g, ps in groups.items():
        et = [d / p.CT_prop for p in ps]
        ep = [d / p.CP_prop for p in ps]
        ee = [p.efficiency_from_coefficients * (d / p.CT_prop + d / p.CP_prop) for p in ps]
        out[g] = tuple(float(np.sqrt(np.mean(np.square(x)))) for x in (et, ep, ee))
    return out


def floor_rows(comparisons: dict[str, PropellerComparison]) -> list[dict]:
    """One row per data set with the floors of issue 6 (APC 10x7 SF every run; NACA 658 15/25/35 deg).

    Parameters
    ----------
    comparisons : dict of str to PropellerComparison
        The comparisons of :func:`validation_comparisons`.

    Returns
    -------
    list of dict
        Rows with the data set, rpm, blade angle [deg], points used, RMS and bias of CT, CP
        (relative) and efficiency (absolute), full-scale RMS, whether a floor applies and whether
        it is met (None where none applies).
    """
    rows = []
    for name, cmp in comparisons.items():
        for s in cmp.summary:
            floored = name not in FLOOR_GROUPS or s.group in FLOOR_GROUPS[name]
            rows.append({"propeller": name, "data_set": s.group, "rpm": s.rpm,
                         "beta075_deg": math.degrees(s.beta075) if math.isfinite(s.beta075) else math.nan,
                         "n_used": s.n_used, "rms_CT": s.rms_CT, "rms_CP": s.rms_CP, "rms_efficiency": s.rms_efficiency,
                         "bias_CT": s.bias_CT, "bias_CP": s.bias_CP, "bias_efficiency": s.bias_efficiency,
                         "rms_CT_fullscale": s.rms_CT_fullscale, "rms_CP_fullscale": s.rms_CP_fullscale,
                         "floor_applies": floored, "floors_met": s.meets_floors() if floored else None})
    return rows


def _rpm_classes(points):
    groups: dict[int, list] = {}
    for p in points:
        groups.setdefault(int(round(p.rpm / 1000.0) * 1000), []).append(p)
    return dict(sorted(groups.items()))


def _fig_apc(out: Path, cmp: PropellerComparison, physics, quick) -> dict:
    import matplotlib.pyplot as plt

    from ..plotting.propeller import MARKERS, PALETTE, performance_panels

    model = builtin_propeller("apc10x7sf", physics)
    pts = ref.read_propeller_measurements(ref.reference_file(ref.UIUC_APC10X7SF_AXIAL))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    sweeps, measured, rows = [], [], []
    for k, (cls, ps) in enumerate(_rpm_classes(pts).items()):
        rpm = float(np.mean([p.rpm for p in ps]))
        J = np.linspace(0.05, max(p.J for p in ps) + 0.03, 24 if quick else 60)
        sw = sweep_advance_ratio(model, J, rpm)
        c = PALETTE[k % len(PALETTE)]
        sweeps.append((sw, f"BEMT {rpm:.0f} rpm", c))
        measured.append((ps, f"UIUC {cls} rpm", c, MARKERS[k % len(MARKERS)]))
        rows += [["model", rpm, j, ct, cp, e] for j, ct, cp, e in zip(sw.J, sw.CT_prop, sw.CP_prop, sw.efficiency)]
        rows += [["measured", p.rpm, p.J, p.CT_prop, p.CP_prop, p.measured_efficiency] for p in ps]
    performance_panels(axes, sweeps, measured, title="APC 10x7 SF (UIUC): measured points, BEMT curves")
    png = out / "propeller_apc10x7sf.png"
    csv = out / "propeller_apc10x7sf.csv"
    save_figure(fig, png)
    plt.close(fig)
    write_csv(csv, ["source", "rpm", "J", "CT_prop", "CP_prop", "efficiency"], rows,
              provenance_lines(extra={"model": model.description, "physics": physics.describe(),
                                      "data": "shared/validation/reference/" + ref.UIUC_APC10X7SF_AXIAL}))
    worst = max(cmp.summary, key=lambda s: s.rms_CT)
    return {"figure": "propeller-apc10x7sf", "title": "Propeller mode: UIUC APC 10x7 SF, CT, CP and efficiency against J",
            "caption": (f"Measured (UIUC wind tunnel, open symbols) and predicted (general-angle BEMT with swirl, Prandtl "
                        f"tip and hub loss, NeuralFoil E63 polars at the local Reynolds and Mach numbers; "
                        f"{physics.describe()}). RMS errors over points with measured efficiency > 0.3 are in "
                        f"propeller_validation.csv; largest CT error {100 * worst.rms_CT:.0f}% ({worst.group})."),
            "png": str(png), "csv": str(csv)}


def _fig_naca658(out: Path, cmp: PropellerComparison, physics, quick) -> dict:
    import matplotlib.pyplot as plt

    from ..plotting.propeller import MARKERS, PALETTE, performance_panels

    pts = ref.read_propeller_measurements(ref.reference_file(ref.NACA658_DATA))
    groups: dict[float, list] = {}
    for p in pts:
        groups.setdefault(round(math.degrees(p.beta075), 3), []).append(p)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    sweeps, measured, rows = [], [], []
    for k, (b, ps) in enumerate(sorted(groups.items())):
        model = builtin_propeller(f"naca658-{b:g}deg", physics)
        rpm = float(np.median([p.rpm for p in ps]))
        J = np.linspace(0.0, max(p.J for p in ps) + 0.05, 26 if quick else 70)
        sw = sweep_advance_ratio(model, J, rpm)
        c = PALETTE[k % len(PALETTE)]
        sweeps.append((sw, f"BEMT {b:g} deg", c))
        measured.append((ps, f"NACA 658, {b:g} deg", c, MARKERS[k % len(MARKERS)]))
        rows += [["model", b, rpm, j, ct, cp, e] for j, ct, cp, e in zip(sw.J, sw.CT_prop, sw.CP_prop, sw.efficiency)]
        rows += [["measured", b, p.rpm, p.J, p.CT_prop, p.CP_prop, p.measured_efficiency] for p in ps]
    performance_panels(axes, sweeps, measured, title="NACA Report 658 propeller 5868-9: measured, BEMT")
    png = out / "propeller_naca658.png"
    csv = out / "propeller_naca658.csv"
    save_figure(fig, png)
    plt.close(fig)
    write_csv(csv, ["source", "beta075_deg", "rpm", "J", "CT_prop", "CP_prop", "efficiency"], rows,
              provenance_lines(extra={"physics": physics.describe(),
                                      "data": "shared/validation/reference/" + ref.NACA658_DATA}))
    return {"figure": "propeller-naca658", "title": "Propeller mode: NACA Report 658 propeller 5868-9 at 15, 25, 35, 55 deg",
            "caption": ("Faired NACA data (open symbols; pyavia readings of the report) and the general-angle BEMT "
                        "(Clark Y NeuralFoil family, blade angle on the flat face, local Reynolds and Mach numbers, "
                        "swirl, Prandtl tip and hub loss). The rpm of each curve is the median test rpm."),
            "png": str(png), "csv": str(csv)}


def _table_validation(out: Path, comparisons) -> dict:
    rows = floor_rows(comparisons)
    header = list(rows[0].keys())
    csv = out / "propeller_validation.csv"
    write_csv(csv, header, [[r[h] for h in header] for r in rows],
              provenance_lines(extra={"floors": f"CT, CP RMS <= {FLOOR_CT:.0%}, efficiency RMS <= {FLOOR_ETA}",
                                      "metric": "RMS over points with measured efficiency > 0.3; CT, CP relative, "
                                                "efficiency absolute"}))
    import matplotlib.pyplot as plt

    from ..plotting.propeller import error_bars

    names = [f"APC 10x7 SF {r['rpm']:.0f} rpm" if r["propeller"] == "apc10x7sf" else
             f"NACA 658 {r['beta075_deg']:.0f} deg" + ("" if r["floor_applies"] else " (no floor)") for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    error_bars(axes[0], names, [100 * r["rms_CT"] for r in rows], 100 * FLOOR_CT, "RMS CT error [%]")
    error_bars(axes[1], names, [100 * r["rms_CP"] for r in rows], 100 * FLOOR_CP, "RMS CP error [%]", color="tab:orange")
    error_bars(axes[2], names, [r["rms_efficiency"] for r in rows], FLOOR_ETA, "RMS efficiency error",
               color="tab:green")
    png = out / "propeller_validation.png"
    save_figure(fig, png)
    plt.close(fig)
    n_met = sum(1 for r in rows if r["floors_met"])
    n_floor = sum(1 for r in rows if r["floor_applies"])
    return {"figure": "propeller-validation", "title": "Propeller mode: RMS errors per data set against the issue 6 floors",
            "caption": (f"RMS errors over the points with measured efficiency > 0.3 (CT, CP relative; efficiency "
                        f"absolute). Floors met on {n_met} of {n_floor} data sets they apply to (APC 10x7 SF every run, "
                        "NACA 658 at 15, 25, 35 deg); see docs/propeller.md for what the misses come from."),
            "png": str(png), "csv": str(csv)}


SWITCH_CASES = (
    ("best (general, swirl, tip+hub loss, Re, M)", {}),
    ("no swirl", {"swirl": False}),
    ("small-angle form (paper)", {"form": "small-angle", "swirl": False, "tip_loss": "prandtl", "hub_loss": "none"}),
    ("no tip loss", {"tip_loss": "none"}),
    ("no hub loss", {"hub_loss": "none"}),
    ("fixed Re = 1e6", {"reynolds": 1e6}),
    ("incompressible", {"mach": "incompressible"}),
    ("free transition", {"transition": "free"}),
)


def switch_study(beta075_deg: float = 35.0, physics: PropellerPhysics = PropellerPhysics(), quick: bool = True):
    """NACA 658 at one blade angle with each physics switch of :data:`SWITCH_CASES` flipped (and the
    blade angle taken on the chord line instead of the flat face).

    Parameters
    ----------
    beta075_deg : float, optional
        Blade angle at 0.75R [deg] (one of the measured settings).
    physics : PropellerPhysics, optional
        The base switches.
    quick : bool, optional
        26 advance ratios instead of 60.

    Returns
    -------
    tuple
        ([(label, PropellerSweep, GroupSummary)], the measured points at that blade angle).
    """
    pts = [p for p in ref.read_propeller_measurements(ref.reference_file(ref.NACA658_DATA))
           if abs(math.degrees(p.beta075) - beta075_deg) < 1e-6]
    rpm = float(np.median([p.rpm for p in pts]))
    J = np.linspace(0.0, max(p.J for p in pts) + 0.05, 26 if quick else 60)
    out = []
    for label, changes in SWITCH_CASES:
        ph = physics.replace(**changes)
        m = builtin_propeller(f"naca658-{beta075_deg:g}deg", ph)
        with warnings.catch_warnings():
            if ph.reynolds != "local" or ph.mach != "local":
                # the fixed-Reynolds / incompressible tables are out of "range" by design here
                warnings.simplefilter("ignore", TableRangeWarning)
            out.append((label, sweep_advance_ratio(m, J, rpm), compare_propeller(m, pts).summary[0]))
    ff = builtin_propeller(f"naca658-{beta075_deg:g}deg", physics, blade_angle_reference="chord")
    out.append(("blade angle on the chord line", sweep_advance_ratio(ff, J, rpm), compare_propeller(ff, pts).summary[0]))
    return out, pts


def _fig_switches(out: Path, physics, quick) -> dict:
    import matplotlib.pyplot as plt

    from ..plotting.propeller import PALETTE, curve_family

    beta = 35.0
    cases, pts = switch_study(beta, physics, quick)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8))
    curves_ct, curves_eta, rows = [], [], []
    styles = ["-", "--", "-.", ":", "--", "-.", ":", "--", "-"]
    for k, (label, sw, s) in enumerate(cases):
        st = {"color": PALETTE[k % len(PALETTE)] if k < len(PALETTE) else "k", "ls": styles[k % len(styles)], "lw": 1.4}
        lab = f"{label}: CT {100 * s.rms_CT:.0f}%, CP {100 * s.rms_CP:.0f}%, eta {s.rms_efficiency:.3f}"
        curves_ct.append((sw.J, sw.CT_prop, lab, st))
        curves_eta.append((sw.J, np.where(sw.CT_prop > 0, sw.efficiency, np.nan), label, st))
        rows += [[label, j, ct, cp, e, s.rms_CT, s.rms_CP, s.rms_efficiency]
                 for j, ct, cp, e in zip(sw.J, sw.CT_prop, sw.CP_prop, sw.efficiency)]
    meas_ct = [(np.array([p.J for p in pts]), np.array([p.CT_prop for p in pts]), "NACA 658 (faired)", "o", "k")]
    meas_eta = [(np.array([p.J for p in pts]), np.array([p.measured_efficiency for p in pts]), "NACA 658 (faired)", "o", "k")]
    curve_family(axes[0], curves_ct, meas_ct, "Advance ratio J", r"$C_T = T/(\rho n^2 D^4)$",
                 f"NACA 658 at {beta:g} deg: physics switches (legend: RMS errors, eta > 0.3)")
    curve_family(axes[1], curves_eta, meas_eta, "Advance ratio J", r"Efficiency $\eta$")
    axes[0].legend(fontsize=6)
    axes[1].set_ylim(0, 1)
    png = out / "propeller_switches.png"
    csv = out / "propeller_switches.csv"
    save_figure(fig, png)
    plt.close(fig)
    write_csv(csv, ["case", "J", "CT_prop", "CP_prop", "efficiency", "rms_CT", "rms_CP", "rms_efficiency"], rows,
              provenance_lines(extra={"base physics": physics.describe()}))
    return {"figure": "propeller-switches", "title": f"Propeller mode: physics switches, NACA 658 at {beta:g} deg",
            "caption": "Each curve flips one switch of the best model; legend: RMS errors against the faired data.",
            "png": str(png), "csv": str(csv)}


def contra_study(beta075_deg: float, advance_ratios, rpm: float = 800.0, separation_over_radius: float = CONTRA_SEPARATION,
                 physics: PropellerPhysics = PropellerPhysics()) -> list[dict]:
    """Single NACA 658 propeller at ``beta075_deg`` against the contra-rotating pair of the same
    blades (equal rpm, torque balance by differential pitch) at the same total thrust, with and
    without the front rotor's swirl at the rear rotor.

    Parameters
    ----------
    beta075_deg : float
        Blade angle of the single propeller at 0.75R [deg].
    advance_ratios : iterable of float
        Advance ratios J = V/(nD) [-].
    rpm : float, optional
        Rotor speed of both propellers [rpm].
    separation_over_radius : float, optional
        Axial spacing of the pair over R [-].
    physics : PropellerPhysics, optional
        Physics switches of the propeller models (default: the best model).

    Returns
    -------
    list of dict
        One dict per J (NaN where a trim fails): the single propeller's CT, CT_prop, CP and
        efficiency, and for the pair with and without swirl (``_swirl``, ``_noswirl``) its
        efficiency, front and rear collectives [deg], swirl power CP_swirl and convergence.
    """
    rot = naca658_blade(physics)
    cs_on = physics.bemt_settings(**PAIR_OPTIONS)
    cs_off = physics.bemt_settings(**(PAIR_OPTIONS | {"lower_swirl": "none"}))
    pair = prepare_coaxial(contra_rotating_pair(rot, separation=separation_over_radius * rot.radius), cs_on)
    radius = rot.radius
    rot = pair.upper
    rows = []
    for J in advance_ratios:
        op = operating_point(float(J), rpm, 2 * radius)
        single = solve_rotor(rot, op, math.radians(beta075_deg), cs_on)
        row = {"J": float(J), "beta075_deg": beta075_deg, "CT": single.CT, "CT_prop": single.CT * CT_PROP_PER_CT,
               "eta_single": single.CT * single.climb_ratio / single.CP if single.CT > 0 else math.nan,
               "CP_single": single.CP}
        for tag, cs in (("swirl", cs_on), ("noswirl", cs_off)):
            if not single.CT > 0:
                row |= {f"eta_contra_{tag}": math.nan, f"collective_front_{tag}": math.nan,
                        f"collective_rear_{tag}": math.nan, f"CP_swirl_{tag}": math.nan, f"converged_{tag}": False}
                continue
            tr = trim_coaxial(pair, op, single.CT, "torque-balance", cs, PAIR_COLLECTIVES)
            row |= {f"eta_contra_{tag}": tr.efficiency if tr.converged else math.nan,
                    f"collective_front_{tag}": math.degrees(tr.upper.collective),
                    f"collective_rear_{tag}": math.degrees(tr.lower.collective),
                    f"CP_swirl_{tag}": tr.CP_swirl, f"converged_{tag}": tr.converged}
        row["CP_swirl_single"] = float(np.sum(single.inflow_ratio * (2 * single.swirl_factor * single.r) ** 2
                                              * single.r * single.dr))
        rows.append(row)
    return rows


def _fig_contra(out: Path, physics, quick) -> dict:
    import matplotlib.pyplot as plt

    from ..plotting.propeller import PALETTE, contra_swirl, efficiency_comparison

    betas = (35.0, 55.0)
    J = {35.0: np.linspace(0.6, 1.8, 7 if quick else 16), 55.0: np.linspace(1.4, 3.4, 7 if quick else 16)}
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6))
    rows = []
    curves = []
    for k, b in enumerate(betas):
        rs = contra_study(b, J[b], physics=physics)
        rows += rs
        x = np.array([r["J"] for r in rs])
        c = PALETTE[k]
        curves += [(x, [r["eta_single"] for r in rs], f"single, {b:g} deg", {"color": c, "ls": "-", "marker": "o", "ms": 3}),
                   (x, [r["eta_contra_swirl"] for r in rs], f"contra, same thrust, swirl reaches rear",
                    {"color": c, "ls": "--", "marker": "s", "ms": 3}),
                   (x, [r["eta_contra_noswirl"] for r in rs], f"contra, same thrust, axial slipstream only",
                    {"color": c, "ls": ":", "marker": "^", "ms": 3})]
    efficiency_comparison(curves, axes[0], title="NACA 658 blades: single propeller against\na contra-rotating pair (equal rpm, torque balance)",
                          ylim=(0.25, 1.0))  # room below the curves for the legend
    # swirl recovery: the efficiency gained by letting the front swirl reach the rear rotor
    for k, b in enumerate(betas):
        rb = [r for r in rows if r["beta075_deg"] == b]
        x = np.array([r["J"] for r in rb])
        axes[1].plot(x, [100 * (r["eta_contra_swirl"] - r["eta_contra_noswirl"]) for r in rb], "-o", ms=3,
                     color=PALETTE[k], label=f"{b:g} deg: swirl recovery (front swirl on - off)")
        axes[1].plot(x, [100 * (r["eta_contra_swirl"] - r["eta_single"]) for r in rb], "--s", ms=3,
                     color=PALETTE[k], label=f"{b:g} deg: contra - single")
    axes[1].axhline(0, color="k", lw=0.5)
    axes[1].set_xlabel("Advance ratio J = V/(nD)")
    axes[1].set_ylabel("Efficiency difference [points]")
    axes[1].set_title("Efficiency gained by the pair and by\nits swirl recovery", fontsize=10)
    axes[1].grid(True, alpha=0.3)
    lo, hi = axes[1].get_ylim()
    axes[1].set_ylim(lo, hi + 0.3 * (hi - lo))  # headroom: the legend sits above the curves
    axes[1].legend(fontsize=7, loc="upper right")
    # spanwise swirl at one point
    rot = naca658_blade(physics)
    pair = contra_rotating_pair(rot, separation=CONTRA_SEPARATION * rot.radius)
    b = 55.0
    Jp = 2.4
    op = operating_point(Jp, 800.0, 2 * rot.radius)
    cs = physics.bemt_settings(**PAIR_OPTIONS)
    single = solve_rotor(rot, op, math.radians(b), cs)
    tr = trim_coaxial(pair, op, single.CT, "torque-balance", cs, PAIR_COLLECTIVES)
    contra_swirl(tr, axes[2], title=f"Swirl of the torque-balanced pair at the thrust of\nthe single {b:g} deg propeller, J = {Jp}")
    png = out / "propeller_contra.png"
    csv = out / "propeller_contra.csv"
    save_figure(fig, png)
    plt.close(fig)
    header = list(rows[0].keys())
    write_csv(csv, header, [[r[h] for h in header] for r in rows],
              provenance_lines(extra={"pair": f"NACA 658 blades front and rear, z/R = {CONTRA_SEPARATION}, equal rpm 800",
                                      "physics": physics.describe()}))
    gain = [r["eta_contra_swirl"] - r["eta_contra_noswirl"] for r in rows if np.isfinite(r["eta_contra_swirl"])
            and np.isfinite(r["eta_contra_noswirl"])]
    return {"figure": "propeller-contra",
            "title": "Contra-rotating NACA 658 pair in axial flight: swirl recovery by the rear rotor",
            "caption": (f"Single propeller at 35 and 55 deg and the torque-balanced contra-rotating pair of the same blades "
                        f"at the same total thrust (z/R = {CONTRA_SEPARATION}). With the front rotor's swirl arriving at the "
                        f"rear rotor the pair gains {100 * min(gain):.1f} to {100 * max(gain):.1f} efficiency points over "
                        "the axial-slipstream-only model; the residual swirl behind the pair nearly vanishes (right)."),
            "png": str(png), "csv": str(csv)}


def _zero_crossing_blade_angle(f, lam0, lo=5.0, hi=75.0) -> float:
    """Blade angle [deg] at which f(beta, lam0) changes sign (scan, then Brent to 0.01 deg); NaN if none."""
    from ..controls import bracketed_root, find_brackets

    found, _ = find_brackets(lambda b: f(b, lam0), lo, hi, 11)
    if not found:
        return math.nan
    return bracketed_root(lambda x: f(x, lam0), *found[0], xtol=1e-2)[0]


def naca747_curve_ends(curves) -> dict:
    """{(configuration, quantity, curve): (x_max, points)} of the second-hand Report 747 curves
    (x_max is where the curve reaches zero: the zero-thrust or zero-power tip speed ratio).

    Parameters
    ----------
    curves : iterable of CurvePoint
        The digitized curve points (``coaxrotor.io.propeller_data``; curve index < 0 skipped).

    Returns
    -------
    dict
        (configuration, quantity, curve) -> (largest tip speed ratio x [-], the points sorted by x).
    """
    out = {}
    for c in curves:
        if c.curve < 0:
            continue
        out.setdefault((c.configuration, c.quantity, c.curve), []).append(c)
    return {k: (max(p.x for p in v), sorted(v, key=lambda p: p.x)) for k, v in out.items()}


def naca747_shape(curves, physics: PropellerPhysics = PropellerPhysics(), n: int = 14,
                  separation_over_radius: float = CONTRA_SEPARATION):
    """The NACA 658 blades at the blade angles that reproduce the end points of the second-hand
    Report 747 curves (single: zero-thrust tip speed ratio of each CT curve; dual: zero-power tip
    speed ratio of each CP curve, both rotors at the same blade angle), and the predicted CT/sigma,
    CP/sigma (rotor form, sigma of ONE propeller) and efficiency along lambda = V/(Omega R).

    Parameters
    ----------
    curves : iterable of CurvePoint
        The second-hand Report 747 curve points.
    physics : PropellerPhysics, optional
        Physics switches of the propeller models (default: the best model).
    n : int, optional
        Tip speed ratios per curve.
    separation_over_radius : float, optional
        Axial spacing of the contra-rotating pair over R [-].

    Returns
    -------
    tuple
        ([(config, curve, beta [deg], lambda, CT/sigma, CP/sigma, eta)], sigma), config "single"
        or "contra".
    """
    blade = naca658_blade(physics)
    sigma = blade.solidity
    cs = physics.bemt_settings(**PAIR_OPTIONS)
    pair = prepare_coaxial(contra_rotating_pair(blade, separation=separation_over_radius * blade.radius), cs)
    rot = pair.upper
    ends = naca747_curve_ends(curves)

    def op(lam):
        return operating_point(float(lam * math.pi), 800.0, 2 * blade.radius)

    def f_single(b, lam):
        return solve_rotor(rot, op(lam), math.radians(b), cs).CT

    def f_pair(b, lam):
        return solve_coaxial(pair, op(lam), math.radians(b), math.radians(b), cs).CP

    out = []
    for (conf, qty, k), (xmax, _) in sorted(ends.items()):
        if conf == "single_rotating" and qty == "CT_over_sigma":
            b = _zero_crossing_blade_angle(f_single, xmax)
            kind = "single"
        elif conf == "dual_rotating_3+3" and qty == "CP_over_sigma":
            b = _zero_crossing_blade_angle(f_pair, xmax)
            kind = "contra"
        else:
            continue
        if not math.isfinite(b):
            continue
        for lam in np.linspace(0.08, xmax * 1.02, n):
            if kind == "single":
                r = solve_rotor(rot, op(lam), math.radians(b), cs)
                ct, cp = r.CT, r.CP
            else:
                r = solve_coaxial(pair, op(lam), math.radians(b), math.radians(b), cs)
                ct, cp = r.CT, r.CP
            out.append((kind, k, b, float(lam), ct / sigma, cp / sigma, ct * lam / cp if cp > 0 else math.nan))
    return out, sigma


def naca747_single_efficiency(curves) -> list[tuple]:
    """Efficiency of the second-hand single-rotating curves, lambda CT/CP with CP interpolated to
    the CT points of the same curve (CT and CP curves pair by index).

    Parameters
    ----------
    curves : iterable of CurvePoint
        The second-hand Report 747 curve points.

    Returns
    -------
    list of tuple
        (curve, lambda, eta) [-].
    """
    ends = naca747_curve_ends(curves)
    out = []
    for (conf, qty, k), (_, pts) in sorted(ends.items()):
        if conf != "single_rotating" or qty != "CT_over_sigma" or (conf, "CP_over_sigma", k) not in ends:
            continue
        cp_pts = ends[(conf, "CP_over_sigma", k)][1]
        xs = np.array([p.x for p in cp_pts])
        ys = np.array([p.y for p in cp_pts])
        for p in pts:
            if xs[0] <= p.x <= xs[-1]:
                cp = float(np.interp(p.x, xs, ys))
                if cp > 0:
                    out.append((k, p.x, p.x * p.y / cp))
    return out


def _fig_747(out: Path, physics, quick) -> dict | None:
    f = ref.reference_file(ref.NACA747_CURVES, required=False)
    if f is None:
        return None
    import matplotlib.pyplot as plt

    curves747 = ref.read_naca747_curves(f)
    pred, sigma = naca747_shape(curves747, physics=physics.replace(n_stations=30) if quick else physics,
                                n=8 if quick else 24)
    fig, axes = plt.subplots(1, 3, figsize=(17, 4.8))
    for ax, qty, k in ((axes[0], "CT_over_sigma", 4), (axes[1], "CP_over_sigma", 5)):
        for conf, color, mk in (("single_rotating", "tab:red", "o"), ("dual_rotating_3+3", "tab:blue", "s")):
            pts = [c for c in curves747 if c.configuration == conf and c.quantity == qty]
            ax.plot([c.x for c in pts], [c.y for c in pts], mk, color=color, ms=3, mfc="none", alpha=0.6,
                    label=f"NACA 747 (second-hand), {conf.replace('_', ' ')}")
        for conf, color, ls in (("single", "tab:red", "-"), ("contra", "tab:blue", "--")):
            first = True
            for key in sorted({(r[1], r[2]) for r in pred if r[0] == conf}):
                rr = [r for r in pred if r[0] == conf and (r[1], r[2]) == key]
                ax.plot([r[3] for r in rr], [r[k] for r in rr], ls, color=color, lw=1.0,
                        label=(f"BEMT NACA 658 blades, {conf}, end points matched" if first else None))
                first = False
        ax.set_xlabel(r"$\lambda = V/(\Omega R)$")
        ax.set_ylabel(qty.replace("_over_", "/"))
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=6)
    eff = naca747_single_efficiency(curves747)
    axes[2].plot([e[1] for e in eff], [e[2] for e in eff], "o", color="tab:red", ms=3, mfc="none",
                 label="NACA 747 single (second-hand, CT/CP paired by curve)")
    first = True
    for key in sorted({(r[1], r[2]) for r in pred if r[0] == "single"}):
        rr = [r for r in pred if r[0] == "single" and (r[1], r[2]) == key and r[4] > 0]
        axes[2].plot([r[3] for r in rr], [r[6] for r in rr], "-", color="tab:red", lw=1.0,
                     label="BEMT single, same end points" if first else None)
        first = False
    first = True
    for key in sorted({(r[1], r[2]) for r in pred if r[0] == "contra"}):
        rr = [r for r in pred if r[0] == "contra" and (r[1], r[2]) == key and r[4] > 0]
        axes[2].plot([r[3] for r in rr], [r[6] for r in rr], "--", color="tab:blue", lw=1.0,
                     label="BEMT contra pair (equal blade angles)" if first else None)
        first = False
    axes[2].set_ylim(0, 1)
    axes[2].set_xlabel(r"$\lambda = V/(\Omega R)$")
    axes[2].set_ylabel(r"Efficiency $\lambda C_T / C_P$")
    axes[2].grid(True, alpha=0.3)
    axes[2].legend(fontsize=6)
    axes[0].set_title("Shape check against NACA Report 747 (other blades; sigma of one propeller)", fontsize=9)
    png = out / "propeller_naca747_shape.png"
    csv = out / "propeller_naca747_shape.csv"
    save_figure(fig, png)
    plt.close(fig)
    write_csv(csv, ["configuration", "curve_747", "beta075_deg", "lambda", "CT_over_sigma", "CP_over_sigma", "efficiency"],
              [list(r) for r in pred], provenance_lines(extra={"sigma (one NACA 658 propeller)": f"{sigma:.5f}",
                                                               "pair": f"z/R = {CONTRA_SEPARATION}, equal collectives"}))
    return {"figure": "propeller-naca747", "title": "Contra-rotating axial flight: shape check against NACA Report 747",
            "caption": ("Second-hand NACA Report 747 curves (Hamilton Standard 3155-6 blades, blade angles unlabelled, "
                        "conventions unverified) and the BEMT for the NACA 658 blades at the blade angles that reproduce "
                        "each curve's end point (single: zero thrust; dual: zero power, both rotors at one blade angle); "
                        "normalised by one propeller's solidity. A loose shape check only."),
            "png": str(png), "csv": str(csv)}


def reproduce_figures(out_dir: Path, quick: bool = True) -> list[dict]:
    """Write the propeller figures and tables into ``out_dir`` (see the module docstring); empty
    list when the shared reference data are absent.

    Parameters
    ----------
    out_dir : str or path-like
        The output folder (created if missing).
    quick : bool, optional
        Fewer advance ratios per curve.

    Returns
    -------
    list of dict
        One dict per figure or table with keys figure, title, caption, png, csv.
    """
    if not data_available():
        return []
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    physics = PropellerPhysics()
    comps = validation_comparisons(physics)
    items = [_fig_apc(out, comps["apc10x7sf"], physics, quick), _fig_naca658(out, comps["naca658"], physics, quick),
             _table_validation(out, comps), _fig_switches(out, physics, quick), _fig_contra(out, physics, quick)]
    f747 = _fig_747(out, physics, quick)
    if f747:
        items.append(f747)
    return items

