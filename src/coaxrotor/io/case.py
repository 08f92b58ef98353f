"""TOML case files: a user's rotor, operating state, solver options and what to run.

Keys mirror the dataclass fields; SI units unless the key carries a suffix (``_deg``, ``_ft``,
``_ft_s``, ``_rpm``, ``_in``). Unknown keys are errors. :data:`TEMPLATE` (written by
``coaxrotor init``) documents every key with its unit and default.
"""

from __future__ import annotations

import math
import sys
import warnings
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
from .text import read_user_text


class CaseError(ValueError):
    """A malformed case file: names the file, the key and what was expected."""


class CaseWarning(UserWarning):
    """Something a case file asked for that changes its input (e.g. ``extend_to_tip``), said once."""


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
# extend_to_tip = false      # a 'stations' list must reach the tip (1) and root_cutout; true holds its end
                             # values out to them instead (and says so in the run output)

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

# Sections by span position instead of one [blade.section] (docs/own_rotor.md): each entry has r (blended
# linearly in r between entries) or r_from / r_to (one section per region, covering root_cutout..1), and
# a section as in [blade.section] (file = "..." alone means model = "table"):
# [[blade.sections]]
# r = 0.3
# file = "inboard.dat"       # C81, AeroDyn, XFOIL, database polar, CSV or plain alpha/cl/cd table
# [[blade.sections]]
# r = 0.8
# file = "outboard.dat"

[upper]                      # overrides for the upper rotor (any [blade] key), plus:
rotation = "clockwise"       # seen from above: "clockwise" or "counterclockwise" (default: upper clockwise)

[lower]
rotation = "counterclockwise"  # must be opposite to the upper rotor's
# rotor_speed_rpm = 1540     # a rotor speed of its own (a rig with a motor per rotor; or tip_speed [m/s],
                             # tip_speed_ft_s, rotor_speed [rad/s]); default: the upper rotor's. The upper
                             # rotor's own speed may go in [upper] instead of [operating]. Coefficients: each
                             # rotor's on its own tip speed, the system's on the upper rotor's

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
# rotor_speed_rpm = [1000, 1200]          # a rotor-speed sweep (or tip_speed / tip_speed_ft_s = [...]) in place
                             # of [operating]'s speed: every CT or collective at every speed (speed the outer
                             # loop); the upper rotor's, and the lower's too unless [lower] gives its own or
# lower_rotor_speed_rpm = [1010, 1215]    # the lower rotor's speed at each speed of the sweep (or lower_tip_speed...)
# climb_speed = [0.0, 5.0, 10.0]          # a climb sweep [m/s] in place of [operating]'s (or climb_ratio = [...],
                             # V over the tip speed): every CT or collective at every climb (inside the speed loop)

# [fvm]                      # free-vortex wake options for `coaxrotor fvm` (coaxrotor.fvm.FVMSettings fields;
# azimuth_step_deg = 10.0    # angles with _deg); e.g. the azimuth step [deg] (default 10),
# wake_revolutions = 10.0    # total wake length in revolutions (default 10),
# core_model = "vatistas"    # "vatistas", "scully", "rankine" or "lamb-oseen" (default "vatistas")
# trailed_filaments = 4      # trailed vortices per blade (default 4; 1 lumps the sheet, not converged)
# integrator = "pc2c"        # "pc2c" (default), "pc2b" (Bhagwat & Leishman, c = 1/8) or "euler"
# marching_frame = "rotating" # differences in the blade frame (default) or "inertial" (as published)
# precision = "single"       # Biot-Savart sums in float32 (default, 3-4 times as fast) or "double"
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
BLADE_KEYS = {"radius", "radius_ft", "n_blades", "stations", "chord", "chord_in", "twist_deg", "root_cutout", "section",
              "sections", "extend_to_tip"}
ROTOR_KEYS = BLADE_KEYS | {"rotation"}
TOP_KEYS = {"case", "blade", "upper", "lower", "single", "coaxial", "operating", "solver", "run", "fvm"}


@dataclass(frozen=True)
class RunSpec:
    """What a case file's ``[run]`` table asks for (:func:`parse_run`): the points and the sweeps.

    Parameters
    ----------
    mode : str
        "thrust" (trim to each ``CT``) or "collective" (fixed collectives).
    CT : tuple of float, optional
        Thrust targets [-]: the system CW = CTu + CTl of a coaxial (one rotor's disk area, the upper
        rotor's tip speed), or the single rotor's CT.
    trim : str, optional
        A coaxial's trim, "torque-balance" (default) or "equal-thrust".
    collective : tuple of float, optional
        Collectives [rad] of the upper (or single) rotor (mode "collective").
    collective_lower : tuple of float, optional
        Lower-rotor collectives [rad], one per ``collective``.
    tip_speeds : tuple of float, optional
        A rotor-speed sweep as (upper) tip speeds Omega R [m/s] (``[run] rotor_speed_rpm`` /
        ``tip_speed`` / ``tip_speed_ft_s``); every point at every speed, the speed the outer loop.
    speed_key : str, optional
        The ``[run]`` key the sweep was given with.
    speeds_given : tuple, optional
        The sweep's values as written (in the key's unit).
    lower_tip_speeds : tuple of float, optional
        The lower rotor's tip speed [m/s] at each speed of the sweep (``[run] lower_*``).
    lower_speed_key : str, optional
        The ``[run]`` key the lower rotor's speeds were given with.
    lower_speeds_given : tuple, optional
        Those values as written.
    climbs : tuple of float, optional
        A climb sweep inside the speed loop: ``climb_speed`` values [m/s] or ``climb_ratio`` values
        V / (Omega R) [-] (as ``climb_key`` says).
    climb_key : str, optional
        "climb_speed" or "climb_ratio" (empty without a climb sweep).
    """

    mode: str  # "thrust" or "collective"
    CT: tuple = ()
    trim: str = "torque-balance"
    collective: tuple = ()  # [rad]
    collective_lower: tuple = ()  # [rad]
    tip_speeds: tuple = ()  # [m/s] a rotor-speed sweep ([run] rotor_speed_rpm / tip_speed / tip_speed_ft_s)
    speed_key: str = ""  # the [run] key the sweep was given with
    speeds_given: tuple = ()  # the sweep's values as written (in the key's unit)
    lower_tip_speeds: tuple = ()  # [m/s] the lower rotor's speed at each speed of the sweep ([run] lower_*)
    lower_speed_key: str = ""
    lower_speeds_given: tuple = ()
    climbs: tuple = ()  # a climb sweep ([run] climb_speed [m/s] or climb_ratio V/(Omega R)), inside the speed loop
    climb_key: str = ""

    @property
    def n_points(self) -> int:
        """Number of operating points of the run: targets times speeds times climbs."""
        n = len(self.CT) if self.mode == "thrust" else len(self.collective)
        return n * max(1, len(self.tip_speeds)) * max(1, len(self.climbs))


@dataclass(frozen=True)
class Case:
    """A validated case file (:func:`load_case`): the rotor, its operating state, solver and run.

    Parameters
    ----------
    path : str
        The case file.
    name : str
        ``case.name`` (default: the file's stem).
    kind : str
        "single" or "coaxial".
    rotor : Rotor or CoaxialRotor
        The geometry (SI units).
    operating : OperatingPoint
        The operating state of ``[operating]`` (with a speed sweep: at its first speed).
    settings : BEMTSettings
        The ``[solver]`` settings (its preset with the table's keys overriding it).
    run : RunSpec
        What to run.
    raw : dict, optional
        The TOML document as read.
    notes : tuple of str, optional
        What the case file changed on request (e.g. ``extend_to_tip``), said in the run output.
    lower_tip_speed : float or None, optional
        A coaxial's lower-rotor tip speed at its own fixed speed ([lower]) [m/s]; None: the
        upper's.
    """

    path: str
    name: str
    kind: str  # "single" or "coaxial"
    rotor: Any  # Rotor or CoaxialRotor
    operating: OperatingPoint
    settings: BEMTSettings
    run: RunSpec
    raw: dict = field(default_factory=dict)
    notes: tuple = ()  # what the case file changed on request (e.g. extend_to_tip), said in the run output
    lower_tip_speed: float | None = None  # [m/s] a coaxial's lower rotor at its own fixed speed ([lower])

    def operating_points(self):
        """The operating point of each rotor speed of the run (one: ``[operating]``'s; a
        ``[run]`` speed sweep: each speed in turn, the climb speed and atmosphere kept). A coaxial
        whose lower rotor has its own speed (``[lower]``, or ``[run] lower_rotor_speed_rpm`` beside
        the sweep) gets ``lower_speed_ratio`` = Omega_l / Omega_u at each point.

        Returns
        -------
        list of OperatingPoint
            One per speed of the sweep, and per climb of a climb sweep inside it (speed the outer
            loop).
        """
        speeds = ([self.sweep_point(i) for i in range(len(self.run.tip_speeds))] if self.run.tip_speeds
                  else [self.operating])
        if not self.run.climbs:
            return speeds
        return [self.climb_point(op, c) for op in speeds for c in self.run.climbs]

    def climb_point(self, operating: OperatingPoint, climb: float) -> OperatingPoint:
        """``operating`` at one climb of the ``[run]`` climb sweep: ``climb_speed`` [m/s], or
        ``climb_ratio`` times the (upper) rotor's tip speed.

        Parameters
        ----------
        operating : OperatingPoint
            The operating point (rotor speed, air) the climb is set on.
        climb : float
            One value of ``run.climbs``: a climb speed [m/s] or a climb ratio [-] (``run.climb_key``).

        Returns
        -------
        OperatingPoint
            ``operating`` with that ``climb_speed`` [m/s].
        """
        v = climb if self.run.climb_key == "climb_speed" else climb * operating.tip_speed_for(self.rotor.radius)
        return replace(operating, climb_speed=v)

    def sweep_point(self, i: int) -> OperatingPoint:
        """The operating point at speed ``i`` of the ``[run]`` speed sweep.

        Parameters
        ----------
        i : int
            Index into ``run.tip_speeds``.

        Returns
        -------
        OperatingPoint
            ``operating`` at that tip speed [m/s], with the lower rotor's speed ratio from
            ``run.lower_tip_speeds`` or ``lower_tip_speed`` (1 where neither is given).
        """
        v = self.run.tip_speeds[i]
        low = self.run.lower_tip_speeds[i] if self.run.lower_tip_speeds else self.lower_tip_speed
        return replace(self.operating, tip_speed=v, rotor_speed=None, lower_speed_ratio=1.0 if low is None else low / v)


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
    is ``"blade.radius"`` (a key inherited from [blade]), other keys take the table's prefix.

    Parameters
    ----------
    prefix : str
        The table's dotted prefix (e.g. ``"upper."``).
    origins : dict or None, optional
        Key -> the prefix of the table it was inherited from (e.g. ``{"radius": "blade."}``).
    missing : str or None, optional
        The prefix under which a missing required key is named (default ``prefix``).
    """

    def __init__(self, prefix: str, origins: dict | None = None, missing: str | None = None):
        self.prefix = prefix
        self.origins = dict(origins or {})
        self.missing_prefix = prefix if missing is None else missing

    def __call__(self, key: str) -> str:
        return self.origins.get(key, self.prefix) + key

    def missing(self, key: str) -> str:
        """Returns the name of a required key that no table gives (where to add it), e.g. ``"blade.radius"``.

        Parameters
        ----------
        key : str
            The key (e.g. ``"radius"``).
        """
        return self.missing_prefix + key


def _keys(where) -> Keys:
    return where if isinstance(where, Keys) else Keys(where)


def table_of(path, parent: dict, name: str, where: str = "") -> dict:
    """``parent[name]`` as a table (missing: empty); anything else is a :class:`CaseError`.

    Parameters
    ----------
    path : str or Path
        The case file (named in the error).
    parent : dict
        The table holding it.
    name : str
        The sub-table's key.
    where : str, optional
        ``parent``'s dotted prefix (e.g. ``"blade."``; default "", the top level).

    Returns
    -------
    dict
        The table (a new empty dict where it is missing).
    """
    t = parent.get(name, {})
    if not isinstance(t, dict):
        raise CaseError(f"{path}: {where}{name} = {_shown(t)}: expected a table ([{where}{name}] with keys)")
    return t


def check_keys(path, table: dict, allowed: set, where: str):
    """Raise :class:`CaseError` naming the file and the first key of ``table`` not in ``allowed``
    (``where``: the table's dotted prefix, e.g. ``"blade."``). Shared by the case-file readers.

    Parameters
    ----------
    path : str or Path
        The file (named in the error).
    table : dict
        The table checked (not a dict: a :class:`CaseError`).
    allowed : set of str
        The keys it may hold.
    where : str
        Its dotted prefix.
    """
    if not isinstance(table, dict):
        raise CaseError(f"{path}: {where.rstrip('.') or 'the file'} = {_shown(table)}: expected a table")
    for k in table:
        if k not in allowed:
            raise CaseError(f"{path}: unknown key '{where}{k}' (allowed: {', '.join(sorted(allowed))})")


def parse_number(path, key, value, *, positive=False, integer=False, low=None, high=None, unit=""):
    """``value`` as a finite number (optionally positive, integral or inside [low, high], quoted in
    ``unit``), else a :class:`CaseError` naming the file, the key and what was expected.

    Parameters
    ----------
    path : str or Path
        The file (named in the error).
    key : str
        The dotted key (named in the error).
    value : object
        The value read (a bool is not a number).
    positive : bool, optional
        Require a value > 0.
    integer : bool, optional
        Require a whole number.
    low, high : float or None, optional
        Inclusive limits, in the key's unit.
    unit : str, optional
        The unit quoted with the limits (e.g. ``"m"``, ``"deg"``).

    Returns
    -------
    int or float
        ``value`` itself, unchanged (the caller converts units).
    """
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


SPAN_KEYS = {"r", "r_from", "r_to"}


def _span_sections(path, key, entries, root_cutout):
    """Sections by span position: ``[[blade.sections]]`` entries, each with ``r`` (positions,
    blended linearly in r between neighbours and held beyond the first and last) or ``r_from`` /
    ``r_to`` (regions, one section each, which must cover the lifting span [root_cutout, 1]), and a
    section spec as in ``[blade.section]`` (a ``file`` alone means ``model = "table"``)."""
    from .. import airfoils as A

    name = key("sections")
    if not isinstance(entries, list) or not entries or not all(isinstance(e, dict) for e in entries):
        raise _err(path, name, entries, "an array of tables ([[" + name + "]] entries, each with r or r_from/r_to "
                   "and a section: file = ... or model = ...)")
    regions = any("r_from" in e or "r_to" in e for e in entries)
    secs, where = [], []
    for i, e in enumerate(entries):
        w = f"{name}[{i}]"
        if regions:
            for k in ("r_from", "r_to"):
                if k not in e:
                    raise CaseError(f"{path}: missing key '{w}.{k}' (a region gives r_from and r_to; give every entry "
                                    "as a region, or every entry as a position r)")
            if "r" in e:
                raise CaseError(f"{path}: {w}: give r (a position) or r_from/r_to (a region), not both")
            a = float(parse_number(path, f"{w}.r_from", e["r_from"], low=0.0, high=1.0))
            b = float(parse_number(path, f"{w}.r_to", e["r_to"], low=0.0, high=1.0))
            if b <= a:
                raise _err(path, f"{w}.r_to", e["r_to"], f"a value above {w}.r_from = {a:g}")
            where.append((a, b))
        else:
            if "r" not in e:
                raise CaseError(f"{path}: missing key '{w}.r' (the span position r/R of this section, or r_from/r_to "
                                "for a region)")
            where.append(float(parse_number(path, f"{w}.r", e["r"], low=0.0, high=1.0)))
        spec = {k: v for k, v in e.items() if k not in SPAN_KEYS}
        if "file" in spec and "model" not in spec:
            spec["model"] = "table"
        sec = _section(path, Keys(w + "."), spec)
        if callable(sec) and not isinstance(sec, A.SectionModel):
            raise CaseError(f"{path}: {w}: one section per entry (a thickness list belongs in [{key('section')}]; "
                            "give one thickness per span position here)")
        secs.append(sec)
    if regions:
        order = sorted(range(len(where)), key=lambda k: where[k][0])
        where = [where[k] for k in order]
        secs = [secs[k] for k in order]
        tol = STATION_TOLERANCE
        if where[0][0] > root_cutout + tol:
            raise CaseError(f"{path}: {name}: the regions start at r = {where[0][0]:g}, after the root cutout "
                            f"{root_cutout:g}: expected regions covering [{root_cutout:g}, 1]")
        if where[-1][1] < 1.0 - tol:
            raise CaseError(f"{path}: {name}: the regions end at r = {where[-1][1]:g}: expected regions reaching the "
                            "tip (r_to = 1)")
        for (a0, b0), (a1, b1) in zip(where[:-1], where[1:]):
            if a1 > b0 + tol:
                raise CaseError(f"{path}: {name}: a gap between r = {b0:g} and {a1:g}: expected regions without gaps")
            if a1 < b0 - tol:
                raise CaseError(f"{path}: {name}: the regions [{a0:g}, {b0:g}] and [{a1:g}, {b1:g}] overlap")
        return region_sections([w[0] for w in where], secs)
    if any(b <= a for a, b in zip(where[:-1], where[1:])):
        raise _err(path, name, [e.get("r") for e in entries], "strictly increasing positions r")
    try:
        return blended_sections(where, secs)
    except InputError as e:
        raise CaseError(f"{path}: {name}: {e}") from None


def region_sections(starts, sections):
    """``r -> section`` of the span region holding r (region k: starts[k] <= r < starts[k+1]).

    Parameters
    ----------
    starts : sequence of float
        Each region's inner edge r [-], increasing (the first region also holds r below it).
    sections : sequence of SectionModel
        One section per region.

    Returns
    -------
    callable
        ``section(r)`` -> the section of the region holding r; its ``regions`` attribute holds
        ``(start, section)`` pairs.
    """
    st = np.asarray(starts, float)
    secs = list(sections)

    def section(r):
        return secs[max(0, int(np.searchsorted(st, float(r), side="right")) - 1)]

    section.regions = tuple(zip(starts, secs))
    return section


def blended_sections(positions, sections):
    """``r -> section`` blending the sections linearly in r between neighbouring positions (held
    constant inboard of the first and outboard of the last). Tabulated sections (files, the
    shipped NACA 0012) blend their coefficients (a :class:`~coaxrotor.airfoils.ThicknessFamily`
    over a span coordinate); NACA 00xx sections of one family blend their thickness; analytic
    sections blend their parameters. Different kinds cannot be blended (use regions).

    Parameters
    ----------
    positions : sequence of float
        Span positions r [-], strictly increasing.
    sections : sequence of SectionModel
        One section per position, all of one kind.

    Returns
    -------
    SectionModel or callable
        The section itself where there is one, else ``section(r)`` -> the blended section at r.
    """
    from .. import airfoils as A

    pos = np.asarray(positions, float)
    if len(sections) == 1:
        return sections[0]
    scales = np.array([float(getattr(s, "drag_scale", 1.0)) for s in sections])
    if all(isinstance(s, A.TabulatedSection) for s in sections):
        coord = 0.1 + 0.8 * np.arange(len(sections)) / (len(sections) - 1)  # a span coordinate in (0, 1)
        label = "spanwise blend of " + ", ".join(f"{s.label or 'table'} at r = {r:g}" for s, r in zip(sections, pos))
        fam = A.ThicknessFamily(tuple(replace(s, drag_scale=1.0) for s in sections), tuple(coord), name=label)

        def section(r):
            return fam.at(float(np.interp(r, pos, coord)), float(np.interp(r, pos, scales)))

        section.family = fam
        return section
    if all(isinstance(s, A.ThicknessInterpolatedSection) for s in sections) and \
            len({id(s.family) for s in sections}) == 1:
        fam = sections[0].family
        th = np.array([s.thickness for s in sections])

        def section(r):
            return fam.at(float(np.interp(r, pos, th)), float(np.interp(r, pos, scales)))

        section.family = fam
        return section
    if all(isinstance(s, AnalyticSection) for s in sections):
        names = [f.name for f in fields(AnalyticSection)]
        vals = {}
        for n in names:
            v = [getattr(s, n) for s in sections]
            if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
                vals[n] = np.array(v, float)
            elif any(x != v[0] for x in v):
                raise InputError("sections", n, f"one {n} for analytic sections blended along the span (they "
                                 f"differ: {v}); use regions (r_from/r_to) for sections that cannot blend")
        cache = {}

        def section(r):
            r = float(r)
            if r not in cache:
                cache[r] = replace(sections[0], **{n: float(np.interp(r, pos, a)) for n, a in vals.items()})
            return cache[r]

        return section
    kinds = sorted({type(s).__name__ for s in sections})
    raise InputError("sections", kinds, "sections of one kind to blend (tables, NACA 00xx of one transition, or "
                     "analytic); use regions (r_from/r_to) for a blade with sections of different kinds")


# Blade fields -> the case-file keys that give them (the first present is the user's)
_BLADE_FIELD_KEYS = {"radius": ("radius", "radius_ft"), "chord": ("chord", "chord_in"), "twist": ("twist_deg",),
                     "n_blades": ("n_blades",), "root_cutout": ("root_cutout",), "stations": ("stations",),
                     "section": ("section",), "thickness": ("section",)}


STATION_TOLERANCE = 1e-9  # r/R: a station list must reach the tip (1) and the root cutout within this


def _cover_span(path, key, table, stations, chord, twist, root_cutout, extend):
    """The ``stations`` list checked to cover the lifting span [root_cutout, 1]: a list that ends
    before the tip (or starts after the root cutout) is an error naming the key and value, unless
    ``extend_to_tip = true``, which holds the end values to the tip (and to the root cutout) and
    returns a note saying so. Returns (stations, chord, twist, notes)."""
    notes = []
    if stations.size < 2:
        return stations, chord, twist, notes  # the Blade's own check names it
    lo, hi = float(stations[0]), float(stations[-1])
    ext = key("extend_to_tip") if "extend_to_tip" in table else key("stations").rsplit(".", 1)[0] + ".extend_to_tip"
    reach_tip = hi >= 1.0 - STATION_TOLERANCE
    reach_root = lo <= root_cutout + STATION_TOLERANCE
    if reach_tip and reach_root:
        return stations, chord, twist, notes
    if not extend:
        if not reach_tip:
            raise _err(path, key("stations"), table["stations"],
                       f"r/R values reaching the tip (the last is {hi:g}, not 1): add the tip values, or set "
                       f"{ext} = true to hold the last values ({hi:g} R) to the tip")
        raise _err(path, key("stations"), table["stations"],
                   f"r/R values reaching the root cutout (the first is {lo:g}, after {key('root_cutout')} = "
                   f"{root_cutout:g}): add the root values, or set {ext} = true to hold the first "
                   f"values to the root cutout")
    st = list(stations)

    def padded(v, front, back):
        if np.ndim(v) == 0:
            return v
        a = list(np.asarray(v, float))
        return np.array(([a[0]] if front else []) + a + ([a[-1]] if back else []))

    front, back = not reach_root, not reach_tip
    if front:
        st = [root_cutout] + st
        notes.append(f"{path}: {key('stations')} starts at {lo:g} R, after the root cutout {root_cutout:g} R: "
                     f"the first values are held from {root_cutout:g} R ({ext} = true)")
    if back:
        st = st + [1.0]
        notes.append(f"{path}: {key('stations')} ends at {hi:g} R: the last values are held constant from {hi:g} R "
                     f"to the tip ({ext} = true)")
    return np.array(st), padded(chord, front, back), padded(twist, front, back), notes


def parse_blade(path, where, table: dict, origins: dict | None = None):
    """A :class:`~coaxrotor.Blade` from a case file's blade table (SI or ``_ft``/``_deg`` keys).
    ``origins`` maps keys inherited from another table to that table's prefix (``{"radius":
    "blade."}``), so errors name the key where the user wrote it.

    Parameters
    ----------
    path : str or Path
        The case file (named in errors; a relative section table file is taken from its folder).
    where : str or Keys
        The table's dotted prefix (e.g. ``"blade."``), or a :class:`Keys`.
    table : dict
        The blade keys: ``radius`` [m] or ``radius_ft``, ``n_blades``, ``chord`` [m] or ``chord_in``,
        ``twist_deg``, ``root_cutout`` (r/R), ``stations`` (r/R), ``section`` / ``sections``,
        ``extend_to_tip``.
    origins : dict or None, optional
        Key -> the prefix of the table it was inherited from (used where ``where`` is a str).

    Returns
    -------
    Blade
        The blade in SI units and radians (a station list not reaching the tip or root with
        ``extend_to_tip`` issues a :class:`CaseWarning`).
    """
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
    root_cutout = float(parse_number(path, key("root_cutout"), table.get("root_cutout", 0.0)))
    extend = table.get("extend_to_tip", False)
    if not isinstance(extend, bool):
        raise _err(path, key("extend_to_tip"), extend, "true or false")
    notes = []
    if stations is not None:
        stations = _num_or_list(path, key("stations"), stations)
        stations, chord, twist, notes = _cover_span(path, key, table, np.atleast_1d(stations), chord, twist,
                                                    root_cutout, extend)
    elif extend:
        raise CaseError(f"{path}: {key('extend_to_tip')} = true needs {key.missing('stations')} (a list of r/R)")
    if "sections" in table:
        if "section" in table:
            raise CaseError(f"{path}: give {key('section')} (one section) or {key('sections')} (sections by span "
                            "position), not both")
        section = _span_sections(path, key, table["sections"], root_cutout)
    else:
        sec_where = Keys(key("section") + ".", {k: v + "section." for k, v in key.origins.get("_section", {}).items()})
        section = _section(path, sec_where, table.get("section", {}))
    for n in notes:
        warnings.warn(n, CaseWarning, stacklevel=2)
    try:
        return Blade(radius=radius, n_blades=int(n_blades), chord=chord, twist=twist, root_cutout=root_cutout,
                     section=section, stations=stations)
    except InputError as e:
        names = _BLADE_FIELD_KEYS.get(e.field, (e.field,))
        user = next((n for n in names if n in table), names[0])
        value = table.get(user, e.value)
        raise CaseError(f"{path}: {key(user)} = {_shown(value)}: expected {e.expected}") from None


# a rotor-speed key of a case file -> (the OperatingPoint field it sets, the factor to SI)
SPEED_UNITS = {"tip_speed": ("tip_speed", 1.0), "tip_speed_ft_s": ("tip_speed", FT),
               "rotor_speed_rpm": ("rotor_speed", 2 * math.pi / 60), "rotor_speed": ("rotor_speed", 1.0)}

OPERATING_KEYS = {"tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed", "climb_speed", "climb_ratio",
                  "altitude", "density", "viscosity", "speed_of_sound", "max_tip_mach"}


def parse_operating(path, table: dict, where: str = "operating."):
    """The rotor speed and the atmosphere of a case file's ``[operating]`` table: ``(kw, atm)`` with
    ``kw`` holding ``tip_speed`` or ``rotor_speed`` [SI]. See :func:`operating_point` for the
    whole operating state (climb and the physical limits, which need the radius).

    Parameters
    ----------
    path : str or Path
        The case file (named in errors).
    table : dict
        The table: one of ``tip_speed`` [m/s], ``tip_speed_ft_s``, ``rotor_speed_rpm``,
        ``rotor_speed`` [rad/s]; ``altitude`` [m] (ISA) or ``density`` [kg/m^3] with optional
        ``viscosity`` [Pa s] and ``speed_of_sound`` [m/s].
    where : str, optional
        Its dotted prefix (default ``"operating."``).

    Returns
    -------
    tuple of (dict, Atmosphere)
        ``{"tip_speed": m/s}`` or ``{"rotor_speed": rad/s}``, and the atmosphere.
    """
    from ..operating import MAX_DENSITY, MAX_VISCOSITY, SPEED_OF_SOUND_LIMITS

    check_keys(path, table, OPERATING_KEYS, where)
    given = [k for k in ("tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed") if k in table]
    if len(given) != 1:
        raise CaseError(f"{path}: {where.rstrip('.')}: give exactly one of tip_speed, tip_speed_ft_s, rotor_speed_rpm, "
                        f"rotor_speed (found {given or 'none'})")
    k = given[0]
    v = float(parse_number(path, where + k, table[k], positive=True))
    field_name, factor = SPEED_UNITS[k]
    kw = {field_name: v * factor}
    if "density" in table:
        if "altitude" in table:
            raise CaseError(f"{path}: {where.rstrip('.')}: give altitude or density, not both")
        atm = Atmosphere(density=float(parse_number(path, where + "density", table["density"], positive=True,
                                                    high=MAX_DENSITY, unit="kg/m^3")),
                         viscosity=float(parse_number(path, where + "viscosity", table.get("viscosity", Atmosphere.viscosity),
                                                      positive=True, high=MAX_VISCOSITY, unit="Pa s")),
                         speed_of_sound=float(parse_number(path, where + "speed_of_sound",
                                                           table.get("speed_of_sound", Atmosphere.speed_of_sound),
                                                           positive=True,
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
    ``max_tip_mach`` (default 1.5), |climb speed| at most 3 times the tip speed.

    Parameters
    ----------
    path : str or Path
        The case file (named in errors).
    table : dict
        The ``[operating]`` keys (:func:`parse_operating`), with ``climb_speed`` [m/s] or
        ``climb_ratio`` [-] and ``max_tip_mach`` [-].
    radius : float
        Tip radius R [m] (converting rotor speed to tip speed and climb ratio to climb speed).
    where : str, optional
        The table's dotted prefix (default ``"operating."``).

    Returns
    -------
    OperatingPoint
        Rotor speed, climb speed [m/s] and atmosphere.
    """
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
    :class:`CaseError` (one line naming the file, and the line of a bad byte or syntax error).

    Parameters
    ----------
    path : str or Path
        The case file.

    Returns
    -------
    dict
        The parsed TOML document.
    """
    path = str(path)
    text = read_user_text(path, CaseError, "a case file")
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
    name): a one-line :class:`CaseError` otherwise, before the settings object sees it.

    Parameters
    ----------
    path : str or Path
        The file (named in errors).
    where : str
        The table's dotted prefix (e.g. ``"solver."``).
    table : dict
        The keys and values (a ``_deg`` key takes a number, the type of the field without it).
    types : dict
        Field name -> "bool", "int", "float", "str" or "any" (e.g. from the settings' defaults).
    """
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
    other keys overriding it; types, names and the problem size checked with the user's keys.

    Parameters
    ----------
    path : str or Path
        The file (named in errors).
    solver_t : dict
        The ``[solver]`` table: :class:`~coaxrotor.bemt.BEMTSettings` fields and ``preset``.
    preset : str or None, optional
        A preset name replacing the table's (e.g. ``--preset``; default None: the table's, else
        "paper").
    allowed : set of str or None, optional
        The keys allowed (default: the BEMTSettings fields and ``preset``).
    where : str, optional
        The table's dotted prefix (default ``"solver."``).

    Returns
    -------
    BEMTSettings
        The preset's settings with the table's keys overriding them.
    """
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


RUN_SPEED_KEYS = {"rotor_speed_rpm": 2 * math.pi / 60, "tip_speed": 1.0, "tip_speed_ft_s": FT}  # -> SI factor
SPEED_KEYS = ("tip_speed", "tip_speed_ft_s", "rotor_speed_rpm", "rotor_speed")


def run_speeds(path, run_t: dict, radius: float, prefix: str = ""):
    """A ``[run]`` rotor-speed sweep: (tip speeds [m/s], the key given, the values as written), or
    ((), "", ()); ``prefix = "lower_"`` reads the lower rotor's sweep (``lower_rotor_speed_rpm``...).

    Parameters
    ----------
    path : str or Path
        The case file (named in errors).
    run_t : dict
        The ``[run]`` table.
    radius : float
        Tip radius R [m] (converting ``rotor_speed_rpm`` to a tip speed).
    prefix : str, optional
        "" (the upper or single rotor's sweep, default) or "lower_".

    Returns
    -------
    tuple
        (tip speeds [m/s], the key given, the values as written), or ``((), "", ())`` without a
        sweep.
    """
    given = [prefix + k for k in RUN_SPEED_KEYS if prefix + k in run_t]
    if len(given) > 1:
        raise CaseError(f"{path}: run: give one of {', '.join(prefix + k for k in RUN_SPEED_KEYS)} for a speed sweep "
                        f"(found {given})")
    if not given:
        return (), "", ()
    k = given[0]
    v = run_t[k]
    if isinstance(v, list) and len(v) > MAX_POINTS:
        raise _err(path, "run." + k, v, f"at most {MAX_POINTS:,} speeds per run")
    arr = np.atleast_1d(_num_or_list(path, "run." + k, v, positive=True))
    base = k[len(prefix):]
    f = RUN_SPEED_KEYS[base] * (radius if base == "rotor_speed_rpm" else 1.0)
    return tuple(float(x) * f for x in arr), k, tuple(v if isinstance(v, list) else [v])


def parse_run(path, run_t: dict, kind: str, radius: float = 1.0) -> RunSpec:
    """The ``[run]`` table: thrust targets (each in (0, 0.2]) or collectives (in [-90, 90] deg),
    optionally at each rotor speed of a sweep (``rotor_speed_rpm``, ``tip_speed`` or
    ``tip_speed_ft_s`` = a list: every target at every speed, the speed the outer loop).

    Parameters
    ----------
    path : str or Path
        The case file (named in errors).
    run_t : dict
        The ``[run]`` table: ``mode``, ``CT`` [-], ``trim``, ``collective_deg``,
        ``collective_lower_deg`` [deg], the speed sweeps and ``climb_speed`` [m/s] / ``climb_ratio``
        [-] sweeps.
    kind : str
        "single" or "coaxial" (lower-rotor keys are for a coaxial).
    radius : float, optional
        Tip radius R [m] (for a ``rotor_speed_rpm`` sweep; default 1).

    Returns
    -------
    RunSpec
        The targets or collectives (in radians), the speed sweeps as tip speeds [m/s] and the climbs.
    """
    check_keys(path, run_t, {"mode", "CT", "trim", "collective_deg", "collective_lower_deg", "climb_speed",
                             "climb_ratio"} | set(RUN_SPEED_KEYS) | {"lower_" + k for k in RUN_SPEED_KEYS}, "run.")
    speeds, speed_key, given = run_speeds(path, run_t, radius)
    low_speeds, low_key, low_given = run_speeds(path, run_t, radius, "lower_")
    if low_key:
        if kind == "single":
            raise CaseError(f"{path}: run.{low_key} is for a coaxial (case.type = \"coaxial\")")
        if not speed_key:
            raise CaseError(f"{path}: run.{low_key}: the lower rotor's speeds go with a speed sweep of the upper rotor "
                            f"(run.{low_key[len('lower_'):]} = [...], one lower speed per upper speed); a fixed lower "
                            "speed goes in [lower]")
        if len(low_speeds) != len(speeds):
            raise _err(path, "run." + low_key, run_t[low_key], f"{len(speeds)} values, one per run.{speed_key}")
    lower = dict(lower_tip_speeds=low_speeds, lower_speed_key=low_key, lower_speeds_given=low_given)
    climb_keys = [k for k in ("climb_speed", "climb_ratio") if k in run_t]
    if len(climb_keys) > 1:
        raise CaseError(f"{path}: run: give climb_speed or climb_ratio for a climb sweep, not both")
    if climb_keys:
        from ..operating import MAX_CLIMB_RATIO

        ck = climb_keys[0]
        if isinstance(run_t[ck], list) and len(run_t[ck]) > MAX_POINTS:
            raise _err(path, "run." + ck, run_t[ck], f"at most {MAX_POINTS:,} climbs per run")
        limits = dict(low=-MAX_CLIMB_RATIO, high=MAX_CLIMB_RATIO, unit="(V over the tip speed)") if ck == "climb_ratio" \
            else dict(unit="m/s")
        climbs = tuple(float(x) for x in np.atleast_1d(_num_or_list(path, "run." + ck, run_t[ck], **limits)))
        lower.update(climbs=climbs, climb_key=ck)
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
        return RunSpec("thrust", CT=cts, trim=trim, tip_speeds=speeds, speed_key=speed_key, speeds_given=given,
                       **lower)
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
    return RunSpec("collective", collective=cols, collective_lower=lows, trim=trim, tip_speeds=speeds,
                   speed_key=speed_key, speeds_given=given, **lower)


def load_case(path, preset: str | None = None) -> Case:
    """Read and validate a case file. Raises :class:`CaseError` with a one-line message.

    The BEMT settings are the ``[solver]`` table's ``preset`` (default "paper", the BEMTSettings
    defaults; ``preset`` here replaces it) with the table's other keys overriding it.

    Parameters
    ----------
    path : str or Path
        The TOML case file (keys: :data:`TEMPLATE`).
    preset : str or None, optional
        A BEMT preset replacing the ``[solver]`` table's (``--preset``).

    Returns
    -------
    Case
        The rotor, operating state, settings and run; ``notes`` lists what the file changed on
        request (each also issued as a :class:`CaseWarning`).
    """
    path = str(path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CaseWarning)
        case = _load_case(path, preset)
    notes = []
    for w in caught:
        if issubclass(w.category, CaseWarning):
            notes.append(str(w.message))
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    for n in notes:
        warnings.warn(n, CaseWarning, stacklevel=2)
    return replace(case, notes=tuple(dict.fromkeys(notes)))


def _load_case(path, preset):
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

    rotor_speeds = {}  # "upper"/"lower" -> (key, value) of a coaxial rotor's own speed

    def merged_blade(name):
        t = table_of(path, raw, name)
        speed = [k for k in (*SPEED_KEYS, "rpm") if k in t]
        if speed and (name == "single" or speed[0] == "rpm"):
            raise CaseError(f"{path}: {name}.{speed[0]} = {_shown(t[speed[0]])}: " + (
                "the rotor speed of a single rotor goes in [operating] (or a sweep in [run])" if name == "single" else
                f"expected one of {', '.join(SPEED_KEYS)} for this rotor's own speed"))
        if len(speed) > 1:
            raise CaseError(f"{path}: {name}: give one of {', '.join(SPEED_KEYS)} for this rotor's speed (found "
                            f"{speed})")
        if speed:
            rotor_speeds[name] = (speed[0], t[speed[0]])
            t = {k: v for k, v in t.items() if k != speed[0]}
        check_keys(path, t, ROTOR_KEYS, f"{name}.")
        if "rotation" in t and t["rotation"] not in ("clockwise", "counterclockwise"):
            raise _err(path, f"{name}.rotation", t["rotation"], '"clockwise" or "counterclockwise"')
        own = {k: v for k, v in t.items() if k != "rotation"}
        merged = {**blade_t, **own}
        for mine, theirs in (("sections", "section"), ("section", "sections")):
            if mine in own and theirs in blade_t and theirs not in own:
                del merged[theirs]  # [upper] sections replace [blade]'s one section, and the other way round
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
    run_t = table_of(path, raw, "run")
    spec = parse_run(path, run_t, kind, rotor.radius)
    op_t = table_of(path, raw, "operating")
    op_t, lower_tip = _rotor_speeds(path, op_t, spec, rotor_speeds, rotor.radius)
    if spec.tip_speeds:
        own = [k for k in SPEED_KEYS if k in op_t]
        if own:
            raise CaseError(f"{path}: operating.{own[0]} and run.{spec.speed_key}: give the rotor speed in [operating] "
                            "or a speed sweep in [run], not both")
        for i, v in enumerate(spec.tip_speeds):  # each speed's tip Mach and climb limits, named with the [run] key
            try:
                operating_point(path, {**op_t, "tip_speed": v}, rotor.radius)
            except CaseError as e:
                msg = str(e).replace(f"operating.tip_speed = {_shown(v)}",
                                     f"run.{spec.speed_key}[{i}] = {_shown(spec.speeds_given[i])}")
                raise CaseError(msg.replace("operating.tip_speed", f"run.{spec.speed_key}")) from None
        operating = operating_point(path, {**op_t, "tip_speed": spec.tip_speeds[0]}, rotor.radius)
    else:
        operating = _named_speed_errors(lambda: operating_point(path, op_t, rotor.radius), rotor_speeds.get("upper"),
                                        "upper")
    if lower_tip is not None and not spec.tip_speeds:
        k, v = rotor_speeds["lower"]
        try:
            operating = replace(operating, lower_speed_ratio=lower_tip / operating.tip_speed_for(rotor.radius))
            _lower_tip_mach(operating, rotor.radius)
        except InputError as e:
            raise CaseError(f"{path}: lower.{k} = {_shown(v)}: the lower rotor's speed: expected {e.expected}") from None
    settings = parse_solver(path, table_of(path, raw, "solver"), preset)
    if "fvm" in raw:
        table_of(path, raw, "fvm")
    case = Case(path, str(case_t.get("name", Path(path).stem)), kind, rotor, operating, settings, spec, raw,
                lower_tip_speed=lower_tip)
    if spec.climbs:
        own = [k for k in ("climb_speed", "climb_ratio") if k in op_t]
        if own:
            raise CaseError(f"{path}: operating.{own[0]} and run.{spec.climb_key}: give the climb in [operating] or a "
                            "climb sweep in [run], not both")
        bases = [operating] + [replace(operating, tip_speed=v, rotor_speed=None) for v in spec.tip_speeds]
        for i, c in enumerate(spec.climbs):
            for base in bases:
                try:
                    case.climb_point(base, c)
                except InputError as e:
                    raise CaseError(f"{path}: run.{spec.climb_key}[{i}] = {_shown(c)}: expected {e.expected}") from None
    if spec.tip_speeds and (lower_tip is not None or spec.lower_tip_speeds):
        for i in range(len(spec.tip_speeds)):  # the speed ratio's limits and the lower tip's Mach, in the user's key
            try:
                _lower_tip_mach(case.sweep_point(i), rotor.radius)
            except InputError as e:
                where, given = ((f"run.{spec.lower_speed_key}[{i}]", spec.lower_speeds_given[i]) if spec.lower_tip_speeds
                                else (f"lower.{rotor_speeds['lower'][0]}", rotor_speeds["lower"][1]))
                raise CaseError(f"{path}: {where} = {_shown(given)}: the lower rotor's speed (with run."
                                f"{spec.speed_key}[{i}] = {_shown(spec.speeds_given[i])}): expected {e.expected}") from None
    return case


def _lower_tip_mach(operating: OperatingPoint, radius: float) -> None:
    """Raise :class:`InputError` where the lower rotor's tip Mach number exceeds ``max_tip_mach``
    (an OperatingPoint given a rotor speed cannot check it: it does not know the radius)."""
    v = operating.lower_tip_speed_for(radius)
    a = operating.atmosphere.speed_of_sound
    if v > operating.max_tip_mach * a:
        raise InputError("lower_speed_ratio", operating.lower_speed_ratio,
                         f"a lower-rotor tip speed of at most Mach {operating.max_tip_mach:g} = "
                         f"{operating.max_tip_mach * a:.4g} m/s (got {v:.4g} m/s; set operating.max_tip_mach to allow more)")


def _tip_speed_of(key: str, value: float, radius: float) -> float:
    """A rotor speed given with one of :data:`SPEED_KEYS` as a tip speed Omega R [m/s]."""
    field_name, factor = SPEED_UNITS[key]
    return value * factor * (radius if field_name == "rotor_speed" else 1.0)


def _rotor_speeds(path, op_t: dict, spec: RunSpec, rotor_speeds: dict, radius: float):
    """The upper rotor's speed from ``[upper]`` moved into the operating table (one place only:
    ``[operating]``, ``[upper]`` or a ``[run]`` sweep), and the lower rotor's own fixed tip speed
    [m/s] from ``[lower]`` (None: the upper's). Returns (operating table, lower tip speed)."""
    own = [k for k in SPEED_KEYS if k in op_t]
    if "upper" in rotor_speeds:
        k, v = rotor_speeds["upper"]
        if own:
            raise CaseError(f"{path}: upper.{k} and operating.{own[0]}: give the upper rotor's speed in [operating] or "
                            "[upper], not both")
        if spec.tip_speeds:
            raise CaseError(f"{path}: upper.{k} and run.{spec.speed_key}: give the upper rotor's speed in [upper] or a "
                            "speed sweep in [run], not both")
        op_t = {**op_t, k: v}
    lower_tip = None
    if "lower" in rotor_speeds:
        k, v = rotor_speeds["lower"]
        if spec.lower_speed_key:
            raise CaseError(f"{path}: lower.{k} and run.{spec.lower_speed_key}: give the lower rotor's speed in [lower] "
                            "or a sweep in [run], not both")
        lower_tip = _tip_speed_of(k, float(parse_number(path, f"lower.{k}", v, positive=True)), radius)
    return op_t, lower_tip


def _named_speed_errors(build, upper_speed, name):
    """``build()``, with a speed error of ``operating.<key>`` renamed to ``<name>.<key>`` where the
    speed was given in the rotor's own table."""
    try:
        return build()
    except CaseError as e:
        if upper_speed is None:
            raise
        raise CaseError(str(e).replace(f"operating.{upper_speed[0]}", f"{name}.{upper_speed[0]}")) from None
