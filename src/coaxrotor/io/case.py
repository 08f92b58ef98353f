"""TOML case files: a user's rotor, operating state, solver options and what to run.

Keys mirror the dataclass fields; SI units unless the key carries a suffix (``_deg``, ``_ft``,
``_ft_s``, ``_rpm``, ``_in``). Unknown keys are errors. :data:`TEMPLATE` (written by
``coaxrotor init``) documents every key with its unit and default.
"""

from __future__ import annotations

import dataclasses

import math
import sys
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from .._validation import InputError
from ..airfoils import AnalyticSection
from ..bemt import BEMTSettings
from ..bemt.presets import PRESETS, bemt_preset
from ..geometry import Blade, CoaxialRotor, Rotor
from ..operating import FT, Atmosphere, OperatingPoint


class CaseError(ValueError):
    """A malformed case file: names the file, the key and what was expected."""


TEMPLATE = """\
# coaxrotor case file (TOML). Units: SI unless the key name says otherwise (_deg, _ft, _ft_s, _rpm, _in).
# This example is Harrington's rotor 1 (NACA TN 2318) as a torque-balanced coaxial, hover sweep.
# Run it with:  coaxrotor run this_file.toml --out results/

[case]
name = "Harrington rotor 1, coaxial hover"   # free text, copied into the outputs
type = "coaxial"                             # "coaxial" or "single" (single: only [blade] and [single] are used)

[blade]                      # the blade of both rotors; [upper] / [lower] may override any key
radius = 3.81                # tip radius R [m] (12.5 ft); required
n_blades = 2                 # blades per rotor; required
stations = [0.0, 1.0]        # r/R where list-valued distributions are given (default: none)
chord = [0.3152, 0.1097]     # chord [m]: a number, or a list at 'stations' (linear between); required
twist_deg = 0.0              # built-in twist [deg] added to the collective: number or list at 'stations' (default 0)
root_cutout = 0.1333         # start of the lifting blade, r/R (default 0)

[blade.section]              # section model (default: the paper's, lift slope 2 pi, Cd0 = 0.011)
model = "analytic"           # "analytic" (keys below), or tabulated: "naca0012" (shipped table; drag_scale),
                             # "naca4" (NACA 00xx by thickness = t/c or a list at stations; transition =
                             # "tripped"/"free"; drag_scale) or "table" (file = a C81/AeroDyn/XFOIL/CSV table)
lift_slope = 5.73            # [1/rad] (default 6.2832)
zero_lift_angle_deg = 0.0    # [deg] (default 0)
d0 = 0.0112                  # drag polar cd = d0 + d1 alpha + d2 alpha^2, alpha in rad (defaults 0.011, 0, 0)
d1 = 0.0
d2 = 0.40
cl_max = 1.2                 # stall limit (default 10, i.e. no stall)
cl_min = -1.2                # (default -10)
stall = "clip"               # "clip" or "viterna" (default "clip")
reynolds_ref = 2.0e6         # drag scales as (reynolds_ref/Re)^reynolds_exponent; 0 disables (default 0)
reynolds_exponent = 0.2      # (default 0.2)

[upper]                      # overrides for the upper rotor (any [blade] key), plus:
rotation = "clockwise"       # seen from above: "clockwise" or "counterclockwise" (default: upper clockwise)

[lower]
rotation = "counterclockwise"  # must be opposite to the upper rotor's

[coaxial]
separation = 0.71            # axial distance between the rotor planes [m] (default 0)
wake_contraction = 0.82      # r_c, upper-wake radius at the lower rotor over R, in (0, 1] (default 0.82)
index_angle_deg = 0.0        # lower rotor azimuth offset [deg] (free wake only; default 0)

[operating]
tip_speed_ft_s = 500.0       # Omega R: give one of tip_speed [m/s], tip_speed_ft_s, rotor_speed_rpm
climb_speed = 0.0            # axial (climb) speed [m/s] (default 0); or climb_ratio = V/(Omega R)
altitude = 0.0               # ISA altitude [m] (default 0); or density [kg/m^3] with optional
                             # viscosity [Pa s] and speed_of_sound [m/s]

[solver]                     # coaxrotor.BEMTSettings fields (docs/theory.md)
# preset = "paper"           # named physics preset (`coaxrotor presets` lists them; default "paper"):
                             # <PRESETS>;
                             # every key given below overrides it (comment them out to keep the preset's values)
form = "small-angle"         # "small-angle" (paper) or "general" (large inflow angles) (default "small-angle")
tip_loss = "prandtl"         # "prandtl", "prandtl-sine", "prandtl-tan" or "none" (default "prandtl")
root_loss = "none"           # the same choices (default "none")
swirl = false                # tangential induction, general form only (default false)
# high_thrust = "buhl"       # turbulent-wake correction, general form: "buhl" or "none" (default "buhl")
lower_inflow = "streamtube"  # "streamtube", "same-radius", "disk-average" or "developed" (default "streamtube")
# lower_swirl = "slipstream" # upper swirl at the lower rotor (with swirl): "slipstream" or "none" (default)
# upper_inflow = "isolated"  # "isolated" (paper) or "lower-induced" (default "isolated")
n_stations = 100             # annuli per rotor (default 100)
# spacing = "uniform"        # "uniform" or "cosine" (default "uniform")
# tolerance = 1e-12          # station residual tolerance (default 1e-12); max_iterations = 60

[run]
mode = "thrust"              # "thrust": trim to the CT values; "collective": fixed collectives (default "thrust")
CT = [0.001, 0.002, 0.003, 0.004, 0.005]   # system thrust coefficient(s) on one rotor's disk area
trim = "torque-balance"      # coaxial trim: "torque-balance" or "equal-thrust" (default "torque-balance")
# collective_deg = [4.0, 6.0, 8.0]        # mode = "collective": upper (or single) collective(s) [deg]
# collective_lower_deg = [4.5, 6.5, 8.5]  # mode = "collective", coaxial: lower collective(s) [deg] (default: same)

# [fvm]                      # free-vortex wake options for `coaxrotor fvm` (coaxrotor.fvm.FVMSettings fields;
# azimuth_step_deg = 10.0    # angles with _deg); e.g. the azimuth step [deg] (default 10),
# wake_revolutions = 10.0    # total wake length in revolutions (default 10),
# core_model = "vatistas"    # "vatistas", "scully", "rankine" or "lamb-oseen" (default "vatistas")
"""
TEMPLATE = TEMPLATE.replace("<PRESETS>", ", ".join(f'"{n}"' for n in PRESETS))  # the registry's names

SECTION_KEYS = {
    "model", "lift_slope", "zero_lift_angle_deg", "d0", "d1", "d2", "cl_max", "cl_min", "stall", "cd_max",
    "reverse_lift_factor", "stall_blend", "compressibility", "mach_cap", "drag_rise", "korn_kappa", "thickness",
    "reynolds_ref", "reynolds_exponent", "cm0",
}
TABLE_SECTION_KEYS = {
    "naca0012": {"model", "drag_scale"},
    "naca4": {"model", "thickness", "stations", "transition", "drag_scale"},
    "table": {"model", "file", "drag_scale"},
}
BLADE_KEYS = {"radius", "radius_ft", "n_blades", "stations", "chord", "chord_in", "twist_deg", "root_cutout", "section"}
ROTOR_KEYS = BLADE_KEYS | {"rotation"}
TOP_KEYS = {"case", "blade", "upper", "lower", "single", "coaxial", "operating", "solver", "run", "fvm"}


@dataclass(frozen=True)
class RunSpec:
    mode: str  # "thrust" or "collective"
    CT: tuple = ()
    trim: str = "torque-balance"
    collective: tuple = ()  # [rad]
    collective_lower: tuple = ()  # [rad]


@dataclass(frozen=True)
class Case:
    path: str
    name: str
    kind: str  # "single" or "coaxial"
    rotor: Any  # Rotor or CoaxialRotor
    operating: OperatingPoint
    settings: BEMTSettings
    run: RunSpec
    raw: dict = field(default_factory=dict)


def _err(path, key, value, expected):
    return CaseError(f"{path}: {key} = {value!r}: expected {expected}")


def check_keys(path, table: dict, allowed: set, where: str):
    """Raise :class:`CaseError` naming the file and the first key of ``table`` not in ``allowed``
    (``where``: the table's dotted prefix, e.g. ``"blade."``). Shared by the case-file readers."""
    for k in table:
        if k not in allowed:
            raise CaseError(f"{path}: unknown key '{where}{k}' (allowed: {', '.join(sorted(allowed))})")


def parse_number(path, key, value, *, positive=False, integer=False):
    """``value`` as a finite number (optionally positive or integral), else a :class:`CaseError`
    naming the file, the key and what was expected."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _err(path, key, value, "a number")
    if not math.isfinite(value):
        raise _err(path, key, value, "a finite number")
    if positive and value <= 0:
        raise _err(path, key, value, "a positive number")
    if integer and int(value) != value:
        raise _err(path, key, value, "a whole number")
    return value


def _num_or_list(path, key, value, scale=1.0):
    if isinstance(value, list):
        return np.array([parse_number(path, f"{key}[{i}]", v) for i, v in enumerate(value)], dtype=float) * scale
    return float(parse_number(path, key, value)) * scale


def _table_section(path, where, table: dict, model: str):
    """Tabulated sections from coaxrotor.airfoils: the shipped NACA 0012, the NACA 00xx family by
    thickness (a number, or a list at 'stations'), or a table file (C81, AeroDyn, XFOIL, CSV; a
    relative path is taken from the case file's folder)."""
    from .. import airfoils as A

    check_keys(path, table, TABLE_SECTION_KEYS[model], where)
    scale = float(parse_number(path, where + "drag_scale", table.get("drag_scale", 1.0), positive=True))
    try:
        if model == "naca0012":
            return replace(A.naca0012(), drag_scale=scale)
        if model == "naca4":
            if "thickness" not in table:
                raise CaseError(f"{path}: missing key '{where}thickness' (t/c: a number or a list at '{where}stations')")
            fam = A.naca4_family(table.get("transition", "tripped"))
            tc = table["thickness"]
            if isinstance(tc, list):
                st = table.get("stations")
                if st is None or len(st) != len(tc):
                    raise _err(path, where + "stations", st, f"{len(tc)} r values, one per thickness")
                return A.sections_by_thickness(fam, (np.asarray(st, float), np.asarray(tc, float)), scale)
            return fam.at(float(parse_number(path, where + "thickness", tc, positive=True)), scale)
        if "file" not in table:
            raise CaseError(f"{path}: missing key '{where}file' (a C81, AeroDyn, XFOIL or CSV table)")
        f = Path(table["file"])
        if not f.is_absolute():
            f = Path(path).parent / f
        return replace(A.read_table(f), drag_scale=scale)
    except (InputError, A.AirfoilFileError) as e:
        raise CaseError(f"{path}: {where}: {e}") from None
    except (OSError, TypeError) as e:
        raise CaseError(f"{path}: {where}: {e}") from None


def _section(path, where, table: dict):
    model = table.get("model", "analytic")
    if model in TABLE_SECTION_KEYS:
        return _table_section(path, where, table, model)
    check_keys(path, table, SECTION_KEYS, where)
    if model != "analytic":
        raise _err(path, f"{where}model", model, '"analytic", "naca0012", "naca4" or "table"')
    kw = {}
    for k, v in table.items():
        if k == "model":
            continue
        if k == "zero_lift_angle_deg":
            kw["zero_lift_angle"] = math.radians(parse_number(path, where + k, v))
        elif k in ("stall", "compressibility", "drag_rise"):
            kw[k] = v
        else:
            kw[k] = float(parse_number(path, where + k, v))
    try:
        return AnalyticSection(**kw)
    except InputError as e:
        raise CaseError(f"{path}: {where}{e.field} = {e.shown}: expected {e.expected}") from None


def parse_blade(path, where, table: dict):
    """A :class:`~coaxrotor.Blade` from a case file's blade table (SI or ``_ft``/``_deg`` keys)."""
    if "radius" in table and "radius_ft" in table:
        raise _err(path, where + "radius_ft", table["radius_ft"], "only one of radius / radius_ft")
    for req in ("n_blades",):
        if req not in table:
            raise CaseError(f"{path}: missing key '{where}{req}'")
    if "radius" not in table and "radius_ft" not in table:
        raise CaseError(f"{path}: missing key '{where}radius' (tip radius in m, or radius_ft)")
    if "chord" not in table and "chord_in" not in table:
        raise CaseError(f"{path}: missing key '{where}chord' (chord in m, or chord_in)")
    radius = float(parse_number(path, where + "radius", table["radius"], positive=True)) if "radius" in table else \
        float(parse_number(path, where + "radius_ft", table["radius_ft"], positive=True)) * FT
    n_blades = table["n_blades"]
    parse_number(path, where + "n_blades", n_blades, integer=True)
    chord = _num_or_list(path, where + "chord", table["chord"]) if "chord" in table else \
        _num_or_list(path, where + "chord_in", table["chord_in"], 0.0254)
    twist = _num_or_list(path, where + "twist_deg", table.get("twist_deg", 0.0), math.pi / 180.0)
    stations = table.get("stations")
    if stations is not None:
        stations = _num_or_list(path, where + "stations", stations)
    section = _section(path, where + "section.", table.get("section", {}))
    try:
        return Blade(radius=radius, n_blades=int(n_blades), chord=chord, twist=twist,
                     root_cutout=float(parse_number(path, where + "root_cutout", table.get("root_cutout", 0.0))),
                     section=section, stations=stations)
    except InputError as e:
        raise CaseError(f"{path}: {where}{e.field} = {e.shown}: expected {e.expected}") from None


def parse_operating(path, table: dict):
    """An :class:`~coaxrotor.OperatingPoint` from a case file's ``[operating]`` table."""
    allowed = {"tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed", "climb_speed", "climb_ratio",
               "altitude", "density", "viscosity", "speed_of_sound"}
    check_keys(path, table, allowed, "operating.")
    given = [k for k in ("tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed") if k in table]
    if len(given) != 1:
        raise CaseError(f"{path}: operating: give exactly one of tip_speed, tip_speed_ft_s, rotor_speed_rpm, rotor_speed "
                        f"(found {given or 'none'})")
    k = given[0]
    v = float(parse_number(path, "operating." + k, table[k], positive=True))
    kw = {}
    if k == "tip_speed":
        kw["tip_speed"] = v
    elif k == "tip_speed_ft_s":
        kw["tip_speed"] = v * FT
    elif k == "rotor_speed_rpm":
        kw["rotor_speed"] = v * 2 * math.pi / 60
    else:
        kw["rotor_speed"] = v
    if "density" in table:
        if "altitude" in table:
            raise CaseError(f"{path}: operating: give altitude or density, not both")
        atm = Atmosphere(density=float(parse_number(path, "operating.density", table["density"], positive=True)),
                         viscosity=float(parse_number(path, "operating.viscosity", table.get("viscosity", 1.7894e-5),
                                                      positive=True)),
                         speed_of_sound=float(parse_number(path, "operating.speed_of_sound",
                                                           table.get("speed_of_sound", 340.294), positive=True)))
    else:
        try:
            atm = Atmosphere.isa(float(parse_number(path, "operating.altitude", table.get("altitude", 0.0))))
        except InputError as e:
            raise CaseError(f"{path}: operating.{e.field} = {e.shown}: expected {e.expected}") from None
    return kw, atm


def read_toml(path) -> dict:
    """The TOML document of a case file; a missing or malformed file raises :class:`CaseError`."""
    path = str(path)
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise CaseError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{path}: not valid TOML ({e})") from None


def load_case(path, preset: str | None = None) -> Case:
    """Read and validate a case file. Raises :class:`CaseError` with a one-line message.

    The BEMT settings are the ``[solver]`` table's ``preset`` (default "paper", the BEMTSettings
    defaults; ``preset`` here replaces it) with the table's other keys overriding it."""
    path = str(path)
    raw = read_toml(path)
    check_keys(path, raw, TOP_KEYS, "")
    case_t = raw.get("case", {})
    check_keys(path, case_t, {"name", "type"}, "case.")
    kind = case_t.get("type", "coaxial")
    if kind not in ("single", "coaxial"):
        raise _err(path, "case.type", kind, '"single" or "coaxial"')
    blade_t = raw.get("blade", {})
    check_keys(path, blade_t, BLADE_KEYS, "blade.")
    if kind == "single":
        single_t = raw.get("single", {})
        check_keys(path, single_t, ROTOR_KEYS, "single.")
        merged = {**blade_t, **{k: v for k, v in single_t.items() if k != "rotation"}}
        blade = parse_blade(path, "blade.", merged)
        rotor = Rotor(blade, rotation=single_t.get("rotation", "counterclockwise"))
    else:
        rotors = []
        for name, default_rot in (("upper", "clockwise"), ("lower", "counterclockwise")):
            t = raw.get(name, {})
            check_keys(path, t, ROTOR_KEYS, f"{name}.")
            merged = {**blade_t, **{k: v for k, v in t.items() if k != "rotation"}}
            if "section" in blade_t and "section" in t:
                merged["section"] = {**blade_t["section"], **t["section"]}
            blade = parse_blade(path, f"{name}." if name in raw else "blade.", merged)
            try:
                rotors.append(Rotor(blade, rotation=t.get("rotation", default_rot)))
            except InputError as e:
                raise CaseError(f"{path}: {name}.{e.field} = {e.shown}: expected {e.expected}") from None
        co_t = raw.get("coaxial", {})
        check_keys(path, co_t, {"separation", "separation_ft", "wake_contraction", "index_angle_deg"}, "coaxial.")
        sep = co_t.get("separation", None)
        sep = float(parse_number(path, "coaxial.separation", sep)) if sep is not None else \
            float(parse_number(path, "coaxial.separation_ft", co_t.get("separation_ft", 0.0))) * FT
        try:
            rotor = CoaxialRotor(rotors[0], rotors[1], separation=sep,
                                 wake_contraction=float(parse_number(path, "coaxial.wake_contraction",
                                                                       co_t.get("wake_contraction", 0.82))),
                                 index_angle=math.radians(parse_number(path, "coaxial.index_angle_deg",
                                                                        co_t.get("index_angle_deg", 0.0))))
        except InputError as e:
            raise CaseError(f"{path}: coaxial/{e.field} = {e.shown}: expected {e.expected}") from None
    op_t = raw.get("operating", {})
    kw, atm = parse_operating(path, op_t)
    radius = rotor.radius
    tip_speed = kw["tip_speed"] if "tip_speed" in kw else kw["rotor_speed"] * radius
    if "climb_speed" in op_t and "climb_ratio" in op_t:
        raise CaseError(f"{path}: operating: give climb_speed or climb_ratio, not both")
    climb = float(parse_number(path, "operating.climb_speed", op_t.get("climb_speed", 0.0)))
    if "climb_ratio" in op_t:
        climb = float(parse_number(path, "operating.climb_ratio", op_t["climb_ratio"])) * tip_speed
    operating = OperatingPoint(climb_speed=climb, atmosphere=atm, **kw)
    solver_t = raw.get("solver", {})
    check_keys(path, solver_t, {f.name for f in fields(BEMTSettings)} | {"preset"}, "solver.")
    solver_opts = {k: v for k, v in solver_t.items() if k != "preset"}
    try:
        settings = bemt_preset(preset if preset is not None else solver_t.get("preset", "paper"), **solver_opts)
    except InputError as e:
        raise CaseError(f"{path}: solver.{e.field} = {e.shown}: expected {e.expected}") from None
    except TypeError as e:
        raise CaseError(f"{path}: solver: {e}") from None
    run_t = raw.get("run", {})
    check_keys(path, run_t, {"mode", "CT", "trim", "collective_deg", "collective_lower_deg"}, "run.")
    mode = run_t.get("mode", "thrust")
    if mode not in ("thrust", "collective"):
        raise _err(path, "run.mode", mode, '"thrust" or "collective"')
    trim = run_t.get("trim", "torque-balance")
    if trim not in ("torque-balance", "equal-thrust"):
        raise _err(path, "run.trim", trim, '"torque-balance" or "equal-thrust"')

    def as_tuple(key, scale=1.0):
        v = run_t.get(key)
        if v is None:
            return ()
        arr = np.atleast_1d(_num_or_list(path, "run." + key, v, scale))
        return tuple(float(x) for x in arr)

    if mode == "thrust":
        cts = as_tuple("CT")
        if not cts:
            raise CaseError(f"{path}: run.CT is required with mode = \"thrust\"")
        spec = RunSpec("thrust", CT=cts, trim=trim)
    else:
        cols = as_tuple("collective_deg", math.pi / 180)
        if not cols:
            raise CaseError(f"{path}: run.collective_deg is required with mode = \"collective\"")
        lows = as_tuple("collective_lower_deg", math.pi / 180) or cols
        if len(lows) != len(cols):
            raise _err(path, "run.collective_lower_deg", run_t.get("collective_lower_deg"),
                       f"{len(cols)} values, one per collective_deg")
        spec = RunSpec("collective", collective=cols, collective_lower=lows, trim=trim)
    return Case(path, str(case_t.get("name", Path(path).stem)), kind, rotor, operating, settings, spec, raw)
