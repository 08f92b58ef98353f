"""`coaxrotor design CASE.toml`: multi-point optimisation of a coaxial proprotor blade.

The case file is a `coaxrotor run` case ([case], [blade] with its [blade.section], [coaxial],
[solver]) plus a [design] table and one [[design.condition]] table per flight condition (see
:data:`TEMPLATE`, written by ``coaxrotor design --init PATH``). The command

* builds the starting design (default: the paper's hybrid blade for the case's planform),
* runs the optimiser (:func:`coaxrotor.design.optimize.optimise`) with a progress bar,
* prints the start and optimum at every condition and the gains,
* writes into the output folder: ``designed.toml`` (the optimum as a case file for `coaxrotor run`,
  trimmed at the first condition) and ``designed_<condition>.toml`` for every condition,
  ``blade.csv`` (twist and chord of both rotors), ``comparison.csv``, ``design_geometry.png``
  (pitch, chord and lift coefficient against the start) and ``design_history.png``.

An infeasible request (thrust beyond stall, no torque balance, bounds that exclude every design)
writes the best (or least infeasible) design found and ends with one line saying why, exit status 1.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

TEMPLATE = """\
# coaxrotor design case (TOML): the MTR coaxial proprotor of Leishman & Ananthan (2006), two-point design.
# Units: SI unless the key says otherwise (_deg, _ft, _ft_s, _rpm). Run:  coaxrotor design this_file.toml

[case]
name = "MTR coaxial proprotor, hover + cruise"
type = "coaxial"

[blade]                      # planform family of both rotors (the design replaces twist and chord)
radius = 5.0                 # [m]
n_blades = 5                 # per rotor
chord = 0.2026               # reference chord [m]: sigma = N_b c / (pi R) = 0.0645 per rotor (net 0.129)
root_cutout = 0.15

[blade.section]              # 2 pi + Prandtl-Glauert, cd = 0.008 + 0.4 alpha^2, Cl_max 1.65, Korn drag rise
model = "analytic"
lift_slope = 6.283185307
d0 = 0.008
d2 = 0.40
cl_max = 1.65
cl_min = -1.2
stall = "viterna"
compressibility = "prandtl-glauert"
drag_rise = "korn"
thickness = 0.09

[coaxial]
separation = 0.5             # [m] (not used by the BEMT)

[solver]
form = "general"             # large inflow angles in axial flight
tip_loss = "prandtl"
n_stations = 100

[design]
start = "hybrid"             # "hybrid" (the paper's average of the hover and axial ideals), "ideal", "template"
hybrid_weight = 0.5          # weight of the hover ideal in the hybrid
n_twist = 8                  # B-spline coefficients of the twist, per rotor (>= 4)
n_chord = 6                  # B-spline coefficients of the chord, per rotor (>= 4)
twist_limit_deg = 60.0       # bound on the twist coefficients (relative to the 0.75R pitch)
chord_min = 0.4              # chord bounds, times the reference chord
chord_max = 2.5
monotone_chord = true        # chord non-increasing from root to tip (tapered planform)
solidity_split = true        # let the solidity differ between the rotors (net solidity held)
cl_margin = 0.1              # section cl <= cl_max - cl_margin on every annulus at every condition
require_improvement = true   # every condition's metric at least the start design's
max_iterations = 300

[[design.condition]]
name = "hover"
CT = 0.016                   # system thrust coefficient (one rotor's disk area)
metric = "FM"                # "FM" (Eq. 30), "eta" (Eq. 31) or "composite" (Eq. 35)
weight = 0.1
wake_contraction = 0.82
tip_speed = 206.0            # [m/s] (or tip_speed_ft_s, rotor_speed_rpm)
altitude = 0.0               # ISA [m] (or density [kg/m^3])
climb_ratio = 0.0            # V / (Omega R) (or climb_speed [m/s])

[[design.condition]]
name = "cruise"
CT = 0.008
metric = "eta"
weight = 0.9
wake_contraction = 0.95
tip_speed = 206.0
altitude = 6096.0
climb_ratio = 0.5
"""

DESIGN_KEYS = {"start", "hybrid_weight", "n_twist", "n_chord", "twist_limit_deg", "chord_min", "chord_max", "monotone_chord",
               "solidity_split", "cl_max", "cl_margin", "require_improvement", "max_iterations", "solidity",
               "condition"}
CONDITION_KEYS = {"name", "CT", "metric", "weight", "wake_contraction"}
OPERATING_KEYS = {"tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed", "climb_speed", "climb_ratio",
                  "altitude", "density", "viscosity", "speed_of_sound", "max_tip_mach"}
TOP_KEYS = {"case", "blade", "coaxial", "solver", "design"}


def add_parser(subparsers):
    p = subparsers.add_parser("design", help="multi-point optimisation of twist and chord of a coaxial proprotor")
    p.add_argument("case", nargs="?", help="design case file (TOML); see --init")
    p.add_argument("--out", help="output folder (default: the case file's name without .toml, plus _design)")
    p.add_argument("--init", metavar="PATH", help="write an annotated example design case (the MTR) and stop")
    p.add_argument("--force", action="store_true", help="with --init: overwrite an existing file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_design)
    return p


# ---------------------------------------------------------------------------------------------
def load_design_case(path):
    """Parse a design case: returns a dict with template, settings, conditions, options and the raw tables."""
    from .._validation import InputError
    from ..design.optimize import DesignCondition, Parameterisation
    from ..geometry import CoaxialRotor, Rotor
    from ..io.case import (MAX_CT, CaseError, _err, check_keys, operating_point, parse_blade, parse_number,
                           parse_solver, read_toml, table_of)
    from ..operating import FT

    path = str(path)
    raw = read_toml(path)
    check_keys(path, raw, TOP_KEYS, "")
    case_t = table_of(path, raw, "case")
    check_keys(path, case_t, {"name", "type"}, "case.")
    if case_t.get("type", "coaxial") != "coaxial":
        raise CaseError(f"{path}: case.type = {case_t.get('type')!r}: expected \"coaxial\" for a design case")
    blade_t = raw.get("blade")
    if not isinstance(blade_t, dict):
        raise CaseError(f"{path}: missing table [blade] (the planform family and section of both rotors)")
    from ..io.case import BLADE_KEYS

    check_keys(path, blade_t, BLADE_KEYS, "blade.")
    blade = parse_blade(path, "blade.", blade_t)
    co_t = table_of(path, raw, "coaxial")
    check_keys(path, co_t, {"separation", "separation_ft"}, "coaxial.")
    r_max = 100 * blade.radius
    sep = float(parse_number(path, "coaxial.separation", co_t["separation"], low=0.0, high=r_max, unit="m")) \
        if "separation" in co_t else float(parse_number(path, "coaxial.separation_ft", co_t.get("separation_ft", 0.0),
                                                         low=0.0, high=float(f"{r_max / FT:.4g}"), unit="ft")) * FT
    solver_t = table_of(path, raw, "solver")
    settings = parse_solver(path, solver_t, "paper",
                            allowed={"form", "tip_loss", "root_loss", "lower_inflow", "n_stations", "spacing"})
    template = CoaxialRotor(Rotor(blade, "clockwise"), Rotor(blade, "counterclockwise"), separation=sep)
    d = raw.get("design")
    if not isinstance(d, dict):
        raise CaseError(f"{path}: missing table [design] (and [[design.condition]] tables)")
    check_keys(path, d, DESIGN_KEYS, "design.")
    conds_t = d.get("condition")
    if not isinstance(conds_t, list) or not conds_t or not all(isinstance(c, dict) for c in conds_t):
        raise CaseError(f"{path}: at least one [[design.condition]] table is required")
    conditions = []
    names = set()
    for i, c in enumerate(conds_t):
        where = f"design.condition[{i}]."
        check_keys(path, c, CONDITION_KEYS | OPERATING_KEYS, where)
        name = c.get("name", f"condition{i + 1}")
        if not isinstance(name, str) or name in names or not name.replace("_", "").replace("-", "").isalnum():
            raise CaseError(f"{path}: {where}name = {name!r}: expected a unique name of letters, digits, - or _")
        names.add(name)
        if "CT" not in c:
            raise CaseError(f"{path}: missing key '{where}CT' (required system thrust coefficient)")
        ct = float(parse_number(path, where + "CT", c["CT"]))
        if not 0 < ct <= MAX_CT:
            raise _err(path, where + "CT", c["CT"], f"a positive system thrust coefficient of at most {MAX_CT:g}")
        weight = float(parse_number(path, where + "weight", c.get("weight", 1.0)))
        if weight <= 0:
            raise _err(path, where + "weight", c["weight"], "a positive weight of this condition in the objective")
        rc = float(parse_number(path, where + "wake_contraction", c.get("wake_contraction", 0.82)))
        if not 0 < rc <= 1:
            raise _err(path, where + "wake_contraction", c["wake_contraction"], "a number in (0, 1]")
        metric = c.get("metric", "FM")
        if metric not in ("FM", "eta", "composite"):
            raise _err(path, where + "metric", metric, '"FM", "eta" or "composite"')
        op = operating_point(path, {k: v for k, v in c.items() if k in OPERATING_KEYS}, blade.radius, where)
        try:
            conditions.append(DesignCondition(name, ct, op, metric, weight, rc))
        except InputError as e:
            field = e.field.split(": ", 1)[-1]
            raise CaseError(f"{path}: {where}{field} = {e.shown}: expected {e.expected}") from None

    def num(key, default, **kw):
        return float(parse_number(path, "design." + key, d.get(key, default), **kw))

    def flag(key, default):
        v = d.get(key, default)
        if not isinstance(v, bool):
            raise CaseError(f"{path}: design.{key} = {v!r}: expected true or false")
        return v

    n_twist = int(num("n_twist", 8, integer=True, low=4, high=50, unit="coefficients"))
    n_chord = int(num("n_chord", 6, integer=True, low=4, high=50, unit="coefficients"))
    twist_limit = num("twist_limit_deg", 60.0)
    if not 0 < twist_limit <= 90:
        raise _err(path, "design.twist_limit_deg", d["twist_limit_deg"], "a number in (0, 90] deg")
    chord_min = num("chord_min", 0.4)
    chord_max = num("chord_max", 2.5)
    for key, v in (("chord_min", chord_min), ("chord_max", chord_max)):
        if not 0 < v <= 10:
            raise _err(path, "design." + key, d[key], "a number in (0, 10] (times the reference chord)")
    if chord_max <= chord_min:
        raise _err(path, "design.chord_max", d.get("chord_max", chord_max), f"a value above design.chord_min = "
                   f"{chord_min:g}")
    try:
        par = Parameterisation(n_twist=n_twist, n_chord=n_chord, twist_limit=math.radians(twist_limit),
                               chord_min=chord_min, chord_max=chord_max,
                               solidity_split=flag("solidity_split", True),
                               monotone_chord=flag("monotone_chord", True))
    except InputError as e:
        raise CaseError(f"{path}: design.{e.field} = {e.shown}: expected {e.expected}") from None
    start = d.get("start", "hybrid")
    if start not in ("hybrid", "ideal", "template"):
        raise CaseError(f"{path}: design.start = {start!r}: expected \"hybrid\", \"ideal\" or \"template\"")
    hybrid_weight = num("hybrid_weight", 0.5, low=0.0, high=1.0, unit="(the weight of the hover ideal)")
    cl_margin = num("cl_margin", 0.1, low=0.0, high=1.0, unit="(a margin below cl_max)")
    opts = {"start": start, "hybrid_weight": hybrid_weight, "cl_margin": cl_margin,
            "cl_max": num("cl_max", 0.0, positive=True, high=10.0) if "cl_max" in d else None,
            "solidity": num("solidity", 0.0, positive=True, high=1.0) if "solidity" in d else None,
            "require_improvement": flag("require_improvement", True),
            "max_iterations": int(num("max_iterations", 300, positive=True, integer=True, low=1, high=100_000))}
    return {"path": path, "name": str(case_t.get("name", Path(path).stem)), "template": template,
            "settings": settings, "conditions": tuple(conditions), "parameterisation": par, "options": opts,
            "raw": raw, "raw_conditions": conds_t}


def _case_file_text(case, res, cond_index) -> str:
    """A `coaxrotor run` case of the optimised blade, flown at one condition (torque-balance trim)."""
    import tomli_w

    raw = case["raw"]
    c = case["conditions"][cond_index]
    craw = case["raw_conditions"][cond_index]
    b = res.coaxial
    blade_raw = dict(raw["blade"])
    blade_t = {k: v for k, v in blade_raw.items() if k in ("radius", "radius_ft", "n_blades", "root_cutout", "section")}
    rotor = lambda bl: {"stations": [float(x) for x in bl.stations], "chord": [float(x) for x in bl.chord],
                        "twist_deg": [math.degrees(float(x)) for x in bl.twist]}
    up, lo = rotor(b.upper.blade), rotor(b.lower.blade)
    up["rotation"] = b.upper.rotation
    lo["rotation"] = b.lower.rotation
    doc = {
        "case": {"name": f"{case['name']}: optimised blade at {c.name}", "type": "coaxial"},
        "blade": blade_t,
        "upper": up,
        "lower": lo,
        "coaxial": {**{k: v for k, v in raw.get("coaxial", {}).items()}, "wake_contraction": c.wake_contraction},
        "operating": {k: v for k, v in craw.items() if k in OPERATING_KEYS},
        "solver": dict(raw.get("solver", {})),
        "run": {"mode": "thrust", "CT": [c.CT], "trim": "torque-balance"},
    }
    head = (f"# written by coaxrotor design from {case['path']}\n# {res.message}\n"
            f"# objective {res.objective:.6f} (start {res.start_objective:.6f}); run with: coaxrotor run <this file>\n")
    return head + tomli_w.dumps(doc)


def _figures(case, res, start_design, outputs):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import numpy as np

    from ..io.writers import figure_png
    from ..plotting.design import design_comparison
    from ..trim import trim_coaxial

    c0 = case["conditions"][0]
    st = case["settings"]
    R = res.coaxial.radius
    rows = []
    designs = []
    for label, co, style in (("start", start_design, dict(ls="--")), ("optimum", res.coaxial, dict())):
        tr = trim_coaxial(co.with_wake_contraction(c0.wake_contraction), c0.operating, c0.CT, "torque-balance", st)
        r = tr.upper.r
        designs.append({"label": label, "style": style, "pitch_upper": tr.upper.pitch, "pitch_lower": tr.lower.pitch,
                        "chord_upper": co.upper.blade.chord_at(r) / R, "chord_lower": co.lower.blade.chord_at(r) / R,
                        "cl_upper": tr.upper.cl, "cl_lower": tr.lower.cl})
        for j in range(r.size):
            rows.append([label, float(r[j]), math.degrees(tr.upper.pitch[j]), math.degrees(tr.lower.pitch[j]),
                         float(co.upper.blade.chord_at(r[j:j + 1])[0]), float(co.lower.blade.chord_at(r[j:j + 1])[0]),
                         float(tr.upper.cl[j]), float(tr.lower.cl[j])])
    sec = case["template"].upper.blade.section
    lim = []
    if getattr(sec, "cl_max", None) is not None and sec.cl_max < 5:
        lim = [(sec.cl_max, f"Cl_max = {sec.cl_max:g}"), (sec.cl_max - case["options"]["cl_margin"], "limit used")]
    fig = design_comparison(r, designs, lim, f"{case['name']}: start vs optimum (pitch and cl at {c0.name})", c0.name)
    outputs.add_bytes("design_geometry.png", figure_png(fig))
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    if res.history:
        h = np.array(res.history)
        ax.plot(np.arange(1, len(h) + 1), h[:, 0], color="tab:blue", label="objective")
        ax2 = ax.twinx()
        ax2.semilogy(np.arange(1, len(h) + 1), np.maximum(h[:, 1], 1e-16), color="tab:red", label="violation")
        ax2.set_ylabel("largest scaled constraint violation", color="tab:red")
    ax.axhline(res.start_objective, color="grey", ls=":", lw=0.8)
    ax.set_xlabel("SLSQP iteration")
    ax.set_ylabel("objective (weighted metric)", color="tab:blue")
    ax.set_title(f"{case['name']}: optimiser history", fontsize=10)
    ax.grid(True, alpha=0.3)
    outputs.add_bytes("design_history.png", figure_png(fig))
    plt.close(fig)
    return rows


def cmd_design(args) -> int:
    from ..io.writers import atomic_write_text, provenance_lines
    from .main import UserError

    if args.init:
        p = Path(args.init)
        if p.exists() and not args.force:
            raise UserError(f"{p}: exists already (use --force to overwrite)")
        atomic_write_text(p, TEMPLATE)
        print(f"wrote {p}: the MTR two-point design case; run it with `coaxrotor design {p}`")
        return 0
    if not args.case:
        raise UserError("give a design case file (or --init PATH to write an example)")
    from ..design.optimize import optimise, starting_design
    from ..io.writers import OutputSet, csv_text
    from .main import output_folder

    case = load_design_case(args.case)
    p = Path(case["path"])
    out = output_folder(args.out, p, "_design")
    o = case["options"]
    print(f"{case['name']}: starting design '{o['start']}'", flush=True)
    start = starting_design(case["template"], case["conditions"], case["settings"], o["start"], o["hybrid_weight"])
    bar = None
    if not args.no_progress:
        try:
            from tqdm import tqdm

            bar = tqdm(total=o["max_iterations"], desc="SLSQP", file=sys.stderr, leave=False)
        except ImportError:  # pragma: no cover
            bar = None

    def progress(i, obj, viol):
        if bar is not None:
            bar.update(1)
            bar.set_postfix(objective=f"{obj:.5f}", violation=f"{viol:.1e}")

    try:
        res = optimise(case["template"], case["conditions"], start, case["settings"], case["parameterisation"],
                       solidity=o["solidity"], cl_max=o["cl_max"], cl_margin=o["cl_margin"],
                       max_iterations=o["max_iterations"], require_improvement=o["require_improvement"],
                       progress=progress)
    finally:
        if bar is not None:
            bar.close()
    # table
    print(f"{'condition':>10s} {'metric':>9s} {'start':>9s} {'optimum':>9s} {'gain':>9s}  {'FM30':>7s} {'eta':>7s} "
          f"{'eta_c':>7s} {'stall margin [deg] start/opt':>28s}")
    crow = []
    for c, ps, po in zip(case["conditions"], res.start_performance, res.performance):
        fm = f"{po.FM:7.4f}" if po.FM == po.FM else f"{'-':>7s}"
        print(f"{c.name:>10s} {c.metric:>9s} {ps.value:9.4f} {po.value:9.4f} {po.value - ps.value:+9.4f}  "
              f"{fm} {po.eta:7.4f} {po.eta_composite:7.4f} "
              f"{math.degrees(ps.min_stall_margin):13.2f} / {math.degrees(po.min_stall_margin):6.2f}")
        for label, p in (("start", ps), ("optimum", po)):
            crow.append([c.name, label, c.metric, p.value, p.CT, p.CT_upper, p.CT_lower, p.CP, p.torque_imbalance,
                         p.FM, p.eta, p.eta_composite, math.degrees(p.collective_upper),
                         math.degrees(p.collective_lower), math.degrees(p.min_stall_margin), p.converged, p.message])
    print(f"objective {res.start_objective:.5f} -> {res.objective:.5f} ({res.n_iterations} iterations, "
          f"{res.n_evaluations} evaluations, {res.wall_time:.1f} s); solidity upper {res.coaxial.upper.solidity:.4f}, "
          f"lower {res.coaxial.lower.solidity:.4f}")
    case_text = Path(case["path"]).read_text(encoding="utf-8")
    prov = provenance_lines(case_text, extra={"result": res.message})
    with OutputSet(out, "design", {"case": str(case["path"]), "result": res.message}) as outputs:
        outputs.add_text("comparison.csv", csv_text(
            ["condition", "design", "metric", "value", "CT", "CT_upper", "CT_lower", "CP", "torque_imbalance_rel",
             "FM30", "eta", "eta_composite", "collective_upper_deg", "collective_lower_deg", "min_stall_margin_deg",
             "converged", "message"], crow, prov))
        geo_rows = _figures(case, res, start, outputs)
        outputs.add_text("blade.csv", csv_text(
            ["design", "r", f"pitch_upper_deg_at_{case['conditions'][0].name}",
             f"pitch_lower_deg_at_{case['conditions'][0].name}", "chord_upper_m", "chord_lower_m", "cl_upper",
             "cl_lower"], geo_rows, prov))
        for i, c in enumerate(case["conditions"]):
            text = _case_file_text(case, res, i)
            outputs.add_text(f"designed_{c.name}.toml", text)
            if i == 0:
                outputs.add_text("designed.toml", text)
        outputs.commit()
    print(f"wrote {out}/designed.toml (run it with `coaxrotor run`), designed_<condition>.toml, blade.csv, "
          "comparison.csv, design_geometry.png, design_history.png")
    if not res.feasible:
        print(f"coaxrotor design: {res.message}; the least infeasible design was written to {out}", file=sys.stderr)
        return 1
    if not res.converged:
        print(f"coaxrotor design: {res.message}", file=sys.stderr)
    return 0
