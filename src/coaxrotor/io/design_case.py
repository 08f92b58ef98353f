"""Design case files (TOML) for `coaxrotor design`: a `coaxrotor run` case ([case], [blade] with its
[blade.section], [coaxial], [solver]) plus a [design] table and one [[design.condition]] table per
flight condition (see :data:`TEMPLATE`). :func:`load_design_case` parses and checks one (errors
are :class:`~coaxrotor.io.case.CaseError` naming the file, key, value and expectation);
:func:`designed_case_text` writes an optimised blade back as a `coaxrotor run` case file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from .._validation import InputError
from ..bemt import BEMTSettings
from ..design.optimize import DesignCondition, Parameterisation
from ..geometry import CoaxialRotor, Rotor
from ..operating import FT
from .case import (BLADE_KEYS, MAX_CT, OPERATING_KEYS, CaseError, _err, check_keys, operating_point, parse_blade,
                   parse_number, parse_solver, read_toml, table_of)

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
TOP_KEYS = {"case", "blade", "coaxial", "solver", "design"}


@dataclass(frozen=True)
class DesignCase:
    """A parsed design case file.

    Parameters
    ----------
    path : str
        The design case file.
    name : str
        The case's name (``case.name``).
    template : CoaxialRotor
        The planform family of both rotors (the design replaces twist and chord).
    settings : BEMTSettings
        The BEMT options.
    conditions : tuple of DesignCondition
        The flight conditions, in file order.
    parameterisation : Parameterisation
        The design variables and their bounds.
    start : str
        The starting design: "hybrid", "ideal" or "template".
    hybrid_weight : float
        The hover ideal's weight in the hybrid start [-].
    cl_margin : float
        Margin below cl_max held on every annulus [-].
    cl_max : float or None
        Override of the section's cl_max [-] (None: the section's).
    solidity : float or None
        Thrust-weighted solidity per rotor to hold [-] (None: the template's).
    require_improvement : bool
        Also constrain every condition's metric to at least the start design's.
    max_iterations : int
        SLSQP iterations.
    raw : dict
        The file's tables as read (for writing the designed case files).
    raw_conditions : tuple of dict
        The ``[[design.condition]]`` tables as read.
    """

    path: str
    name: str
    template: CoaxialRotor
    settings: BEMTSettings
    conditions: tuple[DesignCondition, ...]
    parameterisation: Parameterisation
    start: str
    hybrid_weight: float
    cl_margin: float
    cl_max: float | None
    solidity: float | None
    require_improvement: bool
    max_iterations: int
    raw: dict = field(repr=False)
    raw_conditions: tuple[dict, ...] = field(repr=False)


# ---------------------------------------------------------------------------------------------
def load_design_case(path) -> DesignCase:
    """Parse and check the design case file ``path`` (errors: :class:`~coaxrotor.io.case.CaseError`).

    Parameters
    ----------
    path : str or path-like
        The design case file (TOML; :data:`TEMPLATE` shows every key).

    Returns
    -------
    DesignCase
        The parsed case.
    """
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
            key = e.field.split(": ", 1)[-1]
            raise CaseError(f"{path}: {where}{key} = {e.shown}: expected {e.expected}") from None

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
    return DesignCase(
        path=path, name=str(case_t.get("name", Path(path).stem)), template=template, settings=settings,
        conditions=tuple(conditions), parameterisation=par, start=start, hybrid_weight=hybrid_weight,
        cl_margin=cl_margin, cl_max=num("cl_max", 0.0, positive=True, high=10.0) if "cl_max" in d else None,
        solidity=num("solidity", 0.0, positive=True, high=1.0) if "solidity" in d else None,
        require_improvement=flag("require_improvement", True),
        max_iterations=int(num("max_iterations", 300, positive=True, integer=True, low=1, high=100_000)),
        raw=raw, raw_conditions=tuple(conds_t))


def designed_case_text(case: DesignCase, result, index: int) -> str:
    """A `coaxrotor run` case file (TOML text) of the optimised blade of ``result`` (an
    :class:`~coaxrotor.design.optimize.OptimisationResult`), flown at condition ``index`` of ``case``
    (a thrust trim to its CT at torque balance).

    Parameters
    ----------
    case : DesignCase
        The design case (its raw tables are carried over).
    result : OptimisationResult
        The optimiser's result (its ``coaxial``: the designed blades).
    index : int
        Index of the condition in ``case.conditions``.

    Returns
    -------
    str
        The case file's TOML text.
    """
    import tomli_w

    raw = case.raw
    c = case.conditions[index]
    craw = case.raw_conditions[index]
    b = result.coaxial
    blade_raw = dict(raw["blade"])
    blade_t = {k: v for k, v in blade_raw.items() if k in ("radius", "radius_ft", "n_blades", "root_cutout", "section")}
    rotor = lambda bl: {"stations": [float(x) for x in bl.stations], "chord": [float(x) for x in bl.chord],
                        "twist_deg": [math.degrees(float(x)) for x in bl.twist]}
    up, lo = rotor(b.upper.blade), rotor(b.lower.blade)
    up["rotation"] = b.upper.rotation
    lo["rotation"] = b.lower.rotation
    doc = {
        "case": {"name": f"{case.name}: optimised blade at {c.name}", "type": "coaxial"},
        "blade": blade_t,
        "upper": up,
        "lower": lo,
        "coaxial": {**{k: v for k, v in raw.get("coaxial", {}).items()}, "wake_contraction": c.wake_contraction},
        "operating": {k: v for k, v in craw.items() if k in OPERATING_KEYS},
        "solver": dict(raw.get("solver", {})),
        "run": {"mode": "thrust", "CT": [c.CT], "trim": "torque-balance"},
    }
    head = (f"# written by coaxrotor design from {case.path}\n# {result.message}\n"
            f"# objective {result.objective:.6f} (start {result.start_objective:.6f}); run with: coaxrotor run <this file>\n")
    return head + tomli_w.dumps(doc)
