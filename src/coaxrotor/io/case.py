"""TOML case files: a user's rotor, operating state, solver options and what to run.

Keys mirror the dataclass fields; SI units unless the key carries a suffix (``_deg``, ``_ft``,
``_ft_s``, ``_rpm``, ``_in``). Unknown keys are errors. :data:`TEMPLATE` (written by
``coaxrotor init``) documents every key with its unit and default.
"""

from __future__ import annotations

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
# max_tip_mach = 1.5         # limit on the tip Mach number (default 1.5; raise it for a supersonic-tip study)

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


# problem-size and physical limits of a case file (a value outside can only be a mistake; the
# messages state the size)
MAX_STATIONS = 10_000  # solver.n_stations: annuli per rotor
MAX_POINTS = 100_000  # run.CT / run.collective_deg: points per run
MAX_CT = 0.2  # run.CT: system thrust coefficient on one rotor's disk area (rotorcraft convention)
MAX_TWIST_DEG = 90.0  # |twist_deg| along the span
COLLECTIVE_LIMIT_DEG = 90.0  # |collective_deg| (the BEMT's range)


def _err(path, key, value, expected):
    return CaseError(f"{path}: {key} = {_shown(value)}: expected {expected}")


def _shown(value):
    from .._validation import _show

    return _show(value)


class Keys:
    """Dotted key names as the user wrote them: ``Keys("upper.", {"radius": "blade."})("radius")``
    is ``"blade.radius"`` (a key inherited from [blade]), other keys take the table's prefix."""

    def __init__(self, prefix: str, origins: dict | None = None, missing: str | None = None):
        self.prefix = prefix
        self.origins = dict(origins or {})
        self.missing_prefix = prefix if missing is None else missing

    def __call__(self, key: str) -> str:
        return self.origins.get(key, self.prefix) + key

    def missing(self, key: str) -> str:
        """The name of a required key that no table gives (where to add it)."""
        return self.missing_prefix + key


def _keys(where) -> Keys:
    return where if isinstance(where, Keys) else Keys(where)


def table_of(path, parent: dict, name: str, where: str = "") -> dict:
    """``parent[name]`` as a table (missing: empty); anything else is a :class:`CaseError`."""
    t = parent.get(name, {})
    if not isinstance(t, dict):
        raise CaseError(f"{path}: {where}{name} = {_shown(t)}: expected a table ([{where}{name}] with keys)")
    return t


def check_keys(path, table: dict, allowed: set, where: str):
    """Raise :class:`CaseError` naming the file and the first key of ``table`` not in ``allowed``
    (``where``: the table's dotted prefix, e.g. ``"blade."``). Shared by the case-file readers."""
    if not isinstance(table, dict):
        raise CaseError(f"{path}: {where.rstrip('.') or 'the file'} = {_shown(table)}: expected a table")
    for k in table:
        if k not in allowed:
            raise CaseError(f"{path}: unknown key '{where}{k}' (allowed: {', '.join(sorted(allowed))})")


def parse_number(path, key, value, *, positive=False, integer=False, low=None, high=None, unit=""):
    """``value`` as a finite number (optionally positive, integral or inside [low, high], quoted in
    ``unit``), else a :class:`CaseError` naming the file, the key and what was expected."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _err(path, key, value, "a number")
    try:
        finite = math.isfinite(value)
    except OverflowError:
        finite = False
    if not finite:
        raise _err(path, key, value, "a finite number")
    if positive and value <= 0:
        raise _err(path, key, value, "a positive number")
    if integer and int(value) != value:
        raise _err(path, key, value, "a whole number")
    if (low is not None and value < low) or (high is not None and value > high):
        u = f" {unit}" if unit else ""
        if low is None:
            raise _err(path, key, value, f"a value of at most {high:g}{u}")
        if high is None:
            raise _err(path, key, value, f"a value of at least {low:g}{u}")
        raise _err(path, key, value, f"a value in [{low:g}, {high:g}]{u}")
    return value


def _num_or_list(path, key, value, scale=1.0, **limits):
    if isinstance(value, list):
        if not value:
            raise _err(path, key, value, "a number or a non-empty list of numbers")
        return np.array([parse_number(path, f"{key}[{i}]", v, **limits) for i, v in enumerate(value)],
                        dtype=float) * scale
    return float(parse_number(path, key, value, **limits)) * scale


def _table_section(path, where, table: dict, model: str):
    """Tabulated sections from coaxrotor.airfoils: the shipped NACA 0012, the NACA 00xx family by
    thickness (a number, or a list at 'stations'), or a table file (C81, AeroDyn, XFOIL, CSV; a
    relative path is taken from the case file's folder)."""
    from .. import airfoils as A

    key = _keys(where)
    for k in table:
        if k not in TABLE_SECTION_KEYS[model]:
            raise CaseError(f"{path}: unknown key '{key(k)}' (allowed with model = {model!r}: "
                            f"{', '.join(sorted(TABLE_SECTION_KEYS[model]))})")
    scale = float(parse_number(path, key("drag_scale"), table.get("drag_scale", 1.0), positive=True))
    try:
        if model == "naca0012":
            return replace(A.naca0012(), drag_scale=scale)
        if model == "naca4":
            if "thickness" not in table:
                raise CaseError(f"{path}: missing key '{key('thickness')}' (t/c: a number or a list at "
                                f"'{key('stations')}')")
            tr = table.get("transition", "tripped")
            if tr not in ("tripped", "free"):
                raise _err(path, key("transition"), tr, '"tripped" or "free"')
            fam = A.naca4_family(tr)
            tc = table["thickness"]
            if isinstance(tc, list):
                st = table.get("stations")
                if not isinstance(st, list) or len(st) != len(tc):
                    raise _err(path, key("stations"), st, f"{len(tc)} r values, one per thickness")
                st = _num_or_list(path, key("stations"), st, low=0.0, high=1.0)
                tc = _num_or_list(path, key("thickness"), tc, low=0.01, high=1.0)
                return A.sections_by_thickness(fam, (np.asarray(st, float), np.asarray(tc, float)), scale)
            return fam.at(float(parse_number(path, key("thickness"), tc, low=0.01, high=1.0)), scale)
        if "file" not in table:
            raise CaseError(f"{path}: missing key '{key('file')}' (a C81, AeroDyn, XFOIL or CSV table)")
        if not isinstance(table["file"], str):
            raise _err(path, key("file"), table["file"], "a file name (a string)")
        f = Path(table["file"])
        if not f.is_absolute():
            f = Path(path).parent / f
        return replace(A.read_table(f), drag_scale=scale)
    except (InputError, A.AirfoilFileError) as e:
        raise CaseError(f"{path}: {key('model').rsplit('.', 1)[0]}: {e}") from None
    except UnicodeDecodeError as e:
        raise CaseError(f"{path}: {key('file')}: the table file is not text ({e.reason} at byte {e.start})") from None
    except (OSError, TypeError, ValueError) as e:
        raise CaseError(f"{path}: {key('model').rsplit('.', 1)[0]}: {' '.join(str(e).split())}") from None


def _section(path, where, table: dict):
    key = _keys(where)
    if not isinstance(table, dict):
        raise _err(path, key.prefix.rstrip("."), table, f'a table [{key.prefix.rstrip(".")}] (model = "analytic", ...)')
    model = table.get("model", "analytic")
    if not isinstance(model, str):
        raise _err(path, key("model"), model, '"analytic", "naca0012", "naca4" or "table"')
    if model in TABLE_SECTION_KEYS:
        return _table_section(path, key, table, model)
    for k in table:
        if k not in SECTION_KEYS:
            raise CaseError(f"{path}: unknown key '{key(k)}' (allowed: {', '.join(sorted(SECTION_KEYS))})")
    if model != "analytic":
        raise _err(path, key("model"), model, '"analytic", "naca0012", "naca4" or "table"')
    kw = {}
    for k, v in table.items():
        if k == "model":
            continue
        if k == "zero_lift_angle_deg":
            kw["zero_lift_angle"] = math.radians(parse_number(path, key(k), v, low=-90.0, high=90.0, unit="deg"))
        elif k in ("stall", "compressibility", "drag_rise"):
            if not isinstance(v, str):
                raise _err(path, key(k), v, "a name (a string)")
            kw[k] = v
        else:
            kw[k] = float(parse_number(path, key(k), v))
    try:
        return AnalyticSection(**kw)
    except InputError as e:
        user = "zero_lift_angle_deg" if e.field == "zero_lift_angle" else e.field
        value = table.get(user, e.value)
        raise CaseError(f"{path}: {key(user)} = {_shown(value)}: expected {e.expected}") from None
    except (TypeError, ValueError) as e:
        raise CaseError(f"{path}: {key('model').rsplit('.', 1)[0]}: {e}") from None


# Blade fields -> the case-file keys that give them (the first present is the user's)
_BLADE_FIELD_KEYS = {"radius": ("radius", "radius_ft"), "chord": ("chord", "chord_in"), "twist": ("twist_deg",),
                     "n_blades": ("n_blades",), "root_cutout": ("root_cutout",), "stations": ("stations",),
                     "section": ("section",), "thickness": ("section",)}


def parse_blade(path, where, table: dict, origins: dict | None = None):
    """A :class:`~coaxrotor.Blade` from a case file's blade table (SI or ``_ft``/``_deg`` keys).
    ``origins`` maps keys inherited from another table to that table's prefix (``{"radius":
    "blade."}``), so errors name the key where the user wrote it."""
    from ..geometry import MAX_BLADES, MAX_RADIUS, MIN_RADIUS

    key = where if isinstance(where, Keys) else Keys(where, origins)
    if "radius" in table and "radius_ft" in table:
        raise _err(path, key("radius_ft"), table["radius_ft"], f"only one of {key('radius')} / radius_ft")
    if "chord" in table and "chord_in" in table:
        raise _err(path, key("chord_in"), table["chord_in"], f"only one of {key('chord')} / chord_in")
    if "n_blades" not in table:
        raise CaseError(f"{path}: missing key '{key.missing('n_blades')}' (blades per rotor)")
    if "radius" not in table and "radius_ft" not in table:
        raise CaseError(f"{path}: missing key '{key.missing('radius')}' (tip radius in m, or radius_ft)")
    if "chord" not in table and "chord_in" not in table:
        raise CaseError(f"{path}: missing key '{key.missing('chord')}' (chord in m, or chord_in)")
    if "radius" in table:
        radius = float(parse_number(path, key("radius"), table["radius"], low=MIN_RADIUS, high=MAX_RADIUS, unit="m"))
    else:
        radius = float(parse_number(path, key("radius_ft"), table["radius_ft"], low=round(MIN_RADIUS / FT, 5),
                                    high=round(MAX_RADIUS / FT), unit="ft")) * FT
    n_blades = parse_number(path, key("n_blades"), table["n_blades"], integer=True, low=1, high=MAX_BLADES,
                            unit="blades per rotor")
    chord = _num_or_list(path, key("chord"), table["chord"]) if "chord" in table else \
        _num_or_list(path, key("chord_in"), table["chord_in"], 0.0254)
    twist = _num_or_list(path, key("twist_deg"), table.get("twist_deg", 0.0), math.pi / 180.0,
                         low=-MAX_TWIST_DEG, high=MAX_TWIST_DEG, unit="deg")
    stations = table.get("stations")
    if stations is not None:
        stations = _num_or_list(path, key("stations"), stations)
    sec_where = Keys(key("section") + ".", {k: v + "section." for k, v in key.origins.get("_section", {}).items()})
    section = _section(path, sec_where, table.get("section", {}))
    root_cutout = float(parse_number(path, key("root_cutout"), table.get("root_cutout", 0.0)))
    try:
        return Blade(radius=radius, n_blades=int(n_blades), chord=chord, twist=twist, root_cutout=root_cutout,
                     section=section, stations=stations)
    except InputError as e:
        names = _BLADE_FIELD_KEYS.get(e.field, (e.field,))
        user = next((n for n in names if n in table), names[0])
        value = table.get(user, e.value)
        raise CaseError(f"{path}: {key(user)} = {_shown(value)}: expected {e.expected}") from None


OPERATING_KEYS = {"tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed", "climb_speed", "climb_ratio",
                  "altitude", "density", "viscosity", "speed_of_sound", "max_tip_mach"}


def parse_operating(path, table: dict, where: str = "operating."):
    """The rotor speed and the atmosphere of a case file's ``[operating]`` table: ``(kw, atm)`` with
    ``kw`` holding ``tip_speed`` or ``rotor_speed`` [SI]. See :func:`operating_point` for the
    whole operating state (climb and the physical limits, which need the radius)."""
    from ..operating import MAX_DENSITY, MAX_VISCOSITY, SPEED_OF_SOUND_LIMITS

    check_keys(path, table, OPERATING_KEYS, where)
    given = [k for k in ("tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed") if k in table]
    if len(given) != 1:
        raise CaseError(f"{path}: {where.rstrip('.')}: give exactly one of tip_speed, tip_speed_ft_s, rotor_speed_rpm, "
                        f"rotor_speed (found {given or 'none'})")
    k = given[0]
    v = float(parse_number(path, where + k, table[k], positive=True))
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
            raise CaseError(f"{path}: {where.rstrip('.')}: give altitude or density, not both")
        atm = Atmosphere(density=float(parse_number(path, where + "density", table["density"], positive=True,
                                                    high=MAX_DENSITY, unit="kg/m^3")),
                         viscosity=float(parse_number(path, where + "viscosity", table.get("viscosity", 1.7894e-5),
                                                      positive=True, high=MAX_VISCOSITY, unit="Pa s")),
                         speed_of_sound=float(parse_number(path, where + "speed_of_sound",
                                                           table.get("speed_of_sound", 340.294), positive=True,
                                                           low=SPEED_OF_SOUND_LIMITS[0], high=SPEED_OF_SOUND_LIMITS[1],
                                                           unit="m/s")))
    else:
        for extra in ("viscosity", "speed_of_sound"):
            if extra in table:
                raise CaseError(f"{path}: {where}{extra} is used with {where}density only (not with altitude)")
        try:
            atm = Atmosphere.isa(float(parse_number(path, where + "altitude", table.get("altitude", 0.0))))
        except InputError as e:
            raise CaseError(f"{path}: {where}{e.field} = {e.shown}: expected {e.expected} m") from None
    return kw, atm


def operating_point(path, table: dict, radius: float, where: str = "operating.") -> OperatingPoint:
    """The :class:`~coaxrotor.OperatingPoint` of an ``[operating]`` table for a rotor of this radius,
    with the physical limits checked in the user's keys and units: tip Mach at most
    ``max_tip_mach`` (default 1.5), |climb speed| at most 3 times the tip speed."""
    from ..operating import DEFAULT_MAX_TIP_MACH, MAX_CLIMB_RATIO

    kw, atm = parse_operating(path, table, where)
    max_mach = float(parse_number(path, where + "max_tip_mach", table.get("max_tip_mach", DEFAULT_MAX_TIP_MACH),
                                  positive=True, high=10.0))
    tip_speed = kw["tip_speed"] if "tip_speed" in kw else kw["rotor_speed"] * radius
    k = next(k for k in ("tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed") if k in table)
    mach = tip_speed / atm.speed_of_sound
    if mach > max_mach:
        raise CaseError(f"{path}: {where}{k} = {_shown(table[k])}: the tip speed is {tip_speed:.4g} m/s, Mach "
                        f"{mach:.3g}: expected at most Mach {max_mach:g} (set {where}max_tip_mach to allow more)")
    if "climb_speed" in table and "climb_ratio" in table:
        raise CaseError(f"{path}: {where.rstrip('.')}: give climb_speed or climb_ratio, not both")
    if "climb_ratio" in table:
        ratio = float(parse_number(path, where + "climb_ratio", table["climb_ratio"], low=-MAX_CLIMB_RATIO,
                                   high=MAX_CLIMB_RATIO, unit="(V over the tip speed)"))
        climb = ratio * tip_speed
    else:
        climb = float(parse_number(path, where + "climb_speed", table.get("climb_speed", 0.0)))
        if abs(climb) > MAX_CLIMB_RATIO * tip_speed:
            raise _err(path, where + "climb_speed", table["climb_speed"],
                       f"|climb_speed| at most {MAX_CLIMB_RATIO:g} times the tip speed, "
                       f"{MAX_CLIMB_RATIO * tip_speed:.4g} m/s (a climb or descent faster than that is not a rotor state)")
    try:
        return OperatingPoint(climb_speed=climb, atmosphere=atm, max_tip_mach=max_mach, **kw)
    except InputError as e:
        raise CaseError(f"{path}: {where.rstrip('.')}: {e}") from None


def read_toml(path) -> dict:
    """The TOML document of a case file; a missing, unreadable or malformed file raises
    :class:`CaseError` (one line naming the file, and the line of a bad byte or syntax error)."""
    path = str(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        raise CaseError(f"{path}: file not found") from None
    except IsADirectoryError:
        raise CaseError(f"{path}: is a folder, not a case file") from None
    except OSError as e:
        raise CaseError(f"{path}: cannot read the file ({e.strerror})") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise CaseError(f"{path}: not UTF-8 text: byte 0x{data[e.start]:02x} at offset {e.start} (line {line}, "
                        f"column {col}); save the file as UTF-8") from None
    if "\x00" in text:
        off = text.index("\x00")
        raise CaseError(f"{path}: not a text file: a NUL character at offset {off} (line {text.count(chr(10), 0, off) + 1})")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{path}: not valid TOML ({' '.join(str(e).split())})") from None
    except RecursionError:
        raise CaseError(f"{path}: not valid TOML (nested too deeply)") from None


def _field_types(cls) -> dict:
    """The type each field of a settings dataclass takes in a case file, from its default."""
    out = {}
    for f in fields(cls):
        d = f.default
        if isinstance(d, bool):
            out[f.name] = "bool"
        elif isinstance(d, int):
            out[f.name] = "int"
        elif isinstance(d, float):
            out[f.name] = "float"
        elif isinstance(d, str):
            out[f.name] = "str"
        else:
            out[f.name] = "any"
    return out


def check_setting_types(path, where: str, table: dict, types: dict):
    """Each key's value of the type its setting takes (true/false, a whole number, a number, a
    name): a one-line :class:`CaseError` otherwise, before the settings object sees it."""
    for k, v in table.items():
        t = types.get(k[:-4] if k.endswith("_deg") else k, "any")
        if k.endswith("_deg") and t in ("int", "float"):
            t = "float"
        if t == "bool" and not isinstance(v, bool):
            raise _err(path, where + k, v, "true or false")
        if t == "int":
            parse_number(path, where + k, v, integer=True, positive=True)
        if t == "float":
            parse_number(path, where + k, v)
        if t == "str" and not isinstance(v, str):
            raise _err(path, where + k, v, "a name (a string)")


def parse_solver(path, solver_t: dict, preset: str | None = None, allowed: set | None = None,
                 where: str = "solver.") -> BEMTSettings:
    """The BEMT settings of a ``[solver]`` table: its ``preset`` (or ``preset`` here) with the
    other keys overriding it; types, names and the problem size checked with the user's keys."""
    names = {f.name for f in fields(BEMTSettings)}
    check_keys(path, solver_t, (allowed if allowed is not None else names | {"preset"}), where)
    opts = {k: v for k, v in solver_t.items() if k != "preset"}
    check_setting_types(path, where, opts, _field_types(BEMTSettings))
    if "n_stations" in opts:
        n = opts["n_stations"]
        if n > MAX_STATIONS:
            raise _err(path, where + "n_stations", n, f"at most {MAX_STATIONS:,} annuli per rotor ({n:,} would hold "
                       f"{n / MAX_STATIONS:.3g} times more; 100-400 are converged for the loads)")
        if n < 4:
            raise _err(path, where + "n_stations", n, "at least 4 annuli per rotor")
    name = preset if preset is not None else solver_t.get("preset", "paper")
    if name not in PRESETS:
        raise _err(path, where + "preset", name, "one of " + ", ".join(repr(p) for p in PRESETS))
    try:
        return bemt_preset(name, **opts)
    except InputError as e:
        value = solver_t.get(e.field, e.value)
        raise CaseError(f"{path}: {where}{e.field} = {_shown(value)}: expected {e.expected}") from None
    except (TypeError, ValueError) as e:
        raise CaseError(f"{path}: {where.rstrip('.')}: {e}") from None


def parse_run(path, run_t: dict, kind: str) -> RunSpec:
    """The ``[run]`` table: thrust targets (each in (0, 0.2]) or collectives (in [-90, 90] deg)."""
    check_keys(path, run_t, {"mode", "CT", "trim", "collective_deg", "collective_lower_deg"}, "run.")
    mode = run_t.get("mode", "thrust")
    if mode not in ("thrust", "collective"):
        raise _err(path, "run.mode", mode, '"thrust" or "collective"')
    trim = run_t.get("trim", "torque-balance")
    if trim not in ("torque-balance", "equal-thrust"):
        raise _err(path, "run.trim", trim, '"torque-balance" or "equal-thrust"')

    def as_tuple(key, scale=1.0, **limits):
        v = run_t.get(key)
        if v is None:
            return ()
        if isinstance(v, list) and len(v) > MAX_POINTS:
            raise _err(path, "run." + key, v, f"at most {MAX_POINTS:,} points per run (got {len(v):,}); split the sweep")
        arr = np.atleast_1d(_num_or_list(path, "run." + key, v, scale, **limits))
        return tuple(float(x) for x in arr)

    if mode == "thrust":
        v = run_t.get("CT")
        for i, ct in enumerate(v if isinstance(v, list) else [v] if v is not None else []):
            k = f"run.CT[{i}]" if isinstance(v, list) else "run.CT"
            parse_number(path, k, ct)
            if ct <= 0:
                raise _err(path, k, ct, "a positive thrust coefficient (a trim to zero or negative thrust is not "
                           "supported; use mode = \"collective\" for a windmilling rotor)")
            if ct > MAX_CT:
                raise _err(path, k, ct, f"a thrust coefficient of at most {MAX_CT:g} (CT = T / (rho pi R^2 (Omega R)^2) "
                           "on one rotor's disk; a propeller's T / (rho n^2 D^4) is 7.75 times larger)")
        cts = as_tuple("CT")
        if not cts:
            raise CaseError(f"{path}: run.CT is required with mode = \"thrust\"")
        return RunSpec("thrust", CT=cts, trim=trim)
    lim = dict(low=-COLLECTIVE_LIMIT_DEG, high=COLLECTIVE_LIMIT_DEG, unit="deg")
    cols = as_tuple("collective_deg", math.pi / 180, **lim)
    if not cols:
        raise CaseError(f"{path}: run.collective_deg is required with mode = \"collective\"")
    if "collective_lower_deg" in run_t and kind == "single":
        raise CaseError(f"{path}: run.collective_lower_deg is for a coaxial (case.type = \"coaxial\")")
    lows = as_tuple("collective_lower_deg", math.pi / 180, **lim) or cols
    if len(lows) != len(cols):
        raise _err(path, "run.collective_lower_deg", run_t.get("collective_lower_deg"),
                   f"{len(cols)} values, one per collective_deg")
    return RunSpec("collective", collective=cols, collective_lower=lows, trim=trim)


def load_case(path, preset: str | None = None) -> Case:
    """Read and validate a case file. Raises :class:`CaseError` with a one-line message.

    The BEMT settings are the ``[solver]`` table's ``preset`` (default "paper", the BEMTSettings
    defaults; ``preset`` here replaces it) with the table's other keys overriding it."""
    path = str(path)
    raw = read_toml(path)
    check_keys(path, raw, TOP_KEYS, "")
    case_t = table_of(path, raw, "case")
    check_keys(path, case_t, {"name", "type"}, "case.")
    kind = case_t.get("type", "coaxial")
    if kind not in ("single", "coaxial"):
        raise _err(path, "case.type", kind, '"single" or "coaxial"')
    if not isinstance(case_t.get("name", ""), str):
        raise _err(path, "case.name", case_t["name"], "a text (a string)")
    blade_t = table_of(path, raw, "blade")
    check_keys(path, blade_t, BLADE_KEYS, "blade.")
    if "section" in blade_t:
        table_of(path, blade_t, "section", "blade.")

    def merged_blade(name):
        t = table_of(path, raw, name)
        check_keys(path, t, ROTOR_KEYS, f"{name}.")
        if "rotation" in t and t["rotation"] not in ("clockwise", "counterclockwise"):
            raise _err(path, f"{name}.rotation", t["rotation"], '"clockwise" or "counterclockwise"')
        own = {k: v for k, v in t.items() if k != "rotation"}
        merged = {**blade_t, **own}
        origins = {k: "blade." for k in blade_t if k not in own}
        if "section" in own:
            table_of(path, own, "section", f"{name}.")
        if "section" in blade_t and "section" in own:
            merged["section"] = {**blade_t["section"], **own["section"]}
            origins["_section"] = {k: "blade." for k in blade_t["section"] if k not in own["section"]}
        return t, parse_blade(path, Keys(f"{name}.", origins, missing="blade."), merged)

    if kind == "single":
        for other in ("upper", "lower"):
            if other in raw:
                raise CaseError(f"{path}: [{other}] is for a coaxial (case.type = \"coaxial\"); a single rotor "
                                "takes [blade] and [single]")
        single_t, blade = merged_blade("single")
        rotor = Rotor(blade, rotation=single_t.get("rotation", "counterclockwise"))
    else:
        if "single" in raw:
            raise CaseError(f"{path}: [single] is for case.type = \"single\"; a coaxial takes [blade], [upper] "
                            "and [lower]")
        rotors = []
        for name, default_rot in (("upper", "clockwise"), ("lower", "counterclockwise")):
            t, blade = merged_blade(name)
            rotors.append(Rotor(blade, rotation=t.get("rotation", default_rot)))
        co_t = table_of(path, raw, "coaxial")
        check_keys(path, co_t, {"separation", "separation_ft", "wake_contraction", "index_angle_deg"}, "coaxial.")
        if "separation" in co_t and "separation_ft" in co_t:
            raise _err(path, "coaxial.separation_ft", co_t["separation_ft"], "only one of coaxial.separation / "
                       "separation_ft")
        r = rotors[0].radius
        if "separation" in co_t:
            sep = float(parse_number(path, "coaxial.separation", co_t["separation"], low=0.0, high=100 * r, unit="m"))
        else:
            sep = float(parse_number(path, "coaxial.separation_ft", co_t.get("separation_ft", 0.0), low=0.0,
                                     high=float(f"{100 * r / FT:.4g}"), unit="ft")) * FT
        rc = float(parse_number(path, "coaxial.wake_contraction", co_t.get("wake_contraction", 0.82)))
        if not 0.0 < rc <= 1.0:
            raise _err(path, "coaxial.wake_contraction", co_t["wake_contraction"], "a number in (0, 1] (r_c = the "
                       "upper wake's radius at the lower rotor over R)")
        index = float(parse_number(path, "coaxial.index_angle_deg", co_t.get("index_angle_deg", 0.0), low=-360.0,
                                   high=360.0, unit="deg"))
        if rotors[0].rotation == rotors[1].rotation:
            where = "lower.rotation" if "rotation" in table_of(path, raw, "lower") else "upper.rotation"
            raise _err(path, where, rotors[1].rotation if where == "lower.rotation" else rotors[0].rotation,
                       "opposite rotations for the upper and lower rotors (a coaxial is contra-rotating)")
        if not math.isclose(rotors[0].radius, rotors[1].radius, rel_tol=1e-9):
            raise CaseError(f"{path}: lower.radius: the lower rotor's radius {rotors[1].radius:g} m differs from the "
                            f"upper's {rotors[0].radius:g} m: expected one radius (coefficients use one rotor's disk area)")
        try:
            rotor = CoaxialRotor(rotors[0], rotors[1], separation=sep, wake_contraction=rc,
                                 index_angle=math.radians(index))
        except InputError as e:  # pragma: no cover - the checks above come first
            raise CaseError(f"{path}: coaxial: {e}") from None
    operating = operating_point(path, table_of(path, raw, "operating"), rotor.radius)
    settings = parse_solver(path, table_of(path, raw, "solver"), preset)
    spec = parse_run(path, table_of(path, raw, "run"), kind)
    if "fvm" in raw:
        table_of(path, raw, "fvm")
    return Case(path, str(case_t.get("name", Path(path).stem)), kind, rotor, operating, settings, spec, raw)
