"""Harrington's coaxial rotors (NACA TN 2318, 1951): geometry, test conditions and measurements.

The CSV files in :mod:`coaxrotor.data` (package data, read through importlib.resources) were
digitized by the coaxrotor team from the TN 2318 scan (each file's ``#`` lines give the source).
Two model fidelities are offered:

``fidelity="paper"``  the settings of Leishman & Ananthan's comparison: untapered blades with the
    published solidity (0.027 / 0.076 per rotor), no root cutout, lift slope 2 pi, Cd0 = 0.011.
``fidelity="best"``   the real planform (rotor 1's linear taper, c = 12.41 - 0.0539 y in), the root
    cutouts where the solid curves of TN 2318 Fig. 1 begin (r = 20 in and 30 in), and a profile-drag
    model from the sections' thickness and Reynolds number (:func:`thick_section_drag`), the same
    for single and coaxial runs and not tuned per data set; with :func:`bemt_settings` ("best") the
    BEMT also includes the lower rotor's induced inflow at the upper rotor and uses the general-angle
    form with swirl (the paper's small-angle form without swirl is the "paper" fidelity).

Nothing is computed on import: the "best" rotors' drag level (:func:`profile_drag_level`, a BEMT fit
to the measurements) is fitted when the first such rotor is asked for, and the rotors, the fit and
the data files are memoised, so a second request is free (the rotors are frozen: the same object
is returned).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from .._validation import InputError, choice
from ..airfoils import AnalyticSection
from ..bemt.presets import FIDELITIES, bemt_preset, fidelity_preset
from ..geometry import DEFAULT_WAKE_CONTRACTION, Blade, CoaxialRotor, Rotor
from ..operating import FT, Atmosphere, OperatingPoint

DATA_PACKAGE = "coaxrotor.data"  # where the CSV files lie (package data)

INCH = 0.0254
RADIUS = 12.5 * FT
FILES = {1: "harrington_rotor1_hover_ct_cp.csv", 2: "harrington_rotor2_hover_ct_cp.csv"}
PLANFORM_FILE = "harrington_blade_planform_thickness.csv"
PARAMETERS_FILE = "harrington_rotor_parameters.csv"

SEPARATION = {1: 2.33 * FT, 2: 2.0 * FT}
SOLIDITY = {1: 0.027, 2: 0.076}
ROOT_CUTOUT = {1: 20.0 / 150.0, 2: 30.0 / 150.0}


@dataclass(frozen=True)
class Measurement:
    """One measured point (coefficients on one rotor's disk area; CP = CQ, TOTAL of the rotors running).

    Parameters
    ----------
    configuration : str
        "coaxial" or "single".
    rotors_running : str
        "upper+lower", "upper only" or "lower only".
    tip_speed_ft_s : float
        Tip speed Omega R of the test [ft/s].
    CT : float
        Thrust coefficient, total thrust of the rotors running on one rotor's disk area [-].
    CP : float
        Power (= torque) coefficient, total of the rotors running, on one rotor's disk area [-].
    figure : str
        The TN 2318 figure the point was digitized from ("Fig. 7").
    flag : str
        The digitizer's flag: "ok", "manual-refined", "manual" or "overlap" (identity uncertain).
    """

    configuration: str  # "coaxial" or "single"
    rotors_running: str  # "upper+lower", "upper only", "lower only"
    tip_speed_ft_s: float
    CT: float
    CP: float
    figure: str
    flag: str

    @property
    def data_set(self) -> str:
        """The data set's label: rotors running and tip speed ("upper+lower at 500 ft/s")."""
        return f"{self.rotors_running} at {self.tip_speed_ft_s:g} ft/s"


@lru_cache(maxsize=None)
def _data_text(name: str) -> str:
    return resources.files(DATA_PACKAGE).joinpath(name).read_text(encoding="utf-8")


def _read_csv(name: str) -> list[dict[str, str]]:
    text = _data_text(name)
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    return list(csv.DictReader(lines))


def source_lines(name: str) -> list[str]:
    """The ``#`` provenance lines of a packaged data file.

    Parameters
    ----------
    name : str
        File name in :mod:`coaxrotor.data` ("harrington_rotor1_hover_ct_cp.csv").

    Returns
    -------
    list of str
        The comment lines, ``#`` included, in file order.
    """
    return [ln for ln in _data_text(name).splitlines() if ln.lstrip().startswith("#")]


def load_measurements(rotor: int) -> list[Measurement]:
    """Measured hover CT-CP points of Harrington rotor 1 or 2.

    Parameters
    ----------
    rotor : int
        Harrington rotor number, 1 or 2.

    Returns
    -------
    list of Measurement
        Every digitized point of the rotor (single and coaxial, all tip speeds), in file order.
    """
    if rotor not in FILES:
        raise InputError("rotor", rotor, "1 or 2 (Harrington rotor number)")
    out = []
    for row in _read_csv(FILES[rotor]):
        out.append(Measurement(row["configuration"], row["rotors_running"], float(row["tip_speed_ft_s"]),
                               float(row["CT"]), float(row["CP"]), row["tn2318_figure"], row["digitize_flag"]))
    return out


def planform(rotor: int) -> dict[str, np.ndarray]:
    """Digitized chord [m] and thickness ratio along the blade (TN 2318 Fig. 1): r, chord, t/c.

    Parameters
    ----------
    rotor : int
        Harrington rotor number, 1 or 2.

    Returns
    -------
    dict of str to numpy.ndarray
        ``"r"``: radial station r/R [-]; ``"chord"``: chord [m]; ``"thickness"``: thickness ratio
        t/c [-] (NaN where the file gives no value).
    """
    if rotor not in FILES:
        raise InputError("rotor", rotor, "1 or 2 (Harrington rotor number)")
    rows = [r for r in _read_csv(PLANFORM_FILE) if r["rotor"] == f"rotor{rotor}"]
    r = np.array([float(x["r_over_R"]) for x in rows])
    chord = np.array([float(x["chord_in"]) * INCH if x["chord_in"] else np.nan for x in rows])
    tc = np.array([float(x["t_over_c_percent"]) / 100 if x["t_over_c_percent"] else np.nan for x in rows])
    return {"r": r, "chord": chord, "thickness": tc}


def chord_distribution(rotor: int):
    """Chord [m] as a function of r: rotor 1 the linear fit of Fig. 1 (12.41 in at the axis, 4.32 in
    at the tip), rotor 2 a constant 18 in.

    Parameters
    ----------
    rotor : int
        Harrington rotor number, 1 or 2 (any other number gets rotor 2's chord).

    Returns
    -------
    callable
        ``chord(r)``: chord [m] at the radial station(s) r = y/R [-].
    """
    if rotor == 1:
        return lambda r: (12.41 - 0.0539 * 150.0 * np.asarray(r)) * INCH
    return lambda r: np.full(np.shape(r), 18.0 * INCH)


def thickness_distribution(rotor: int):
    """Thickness ratio t/c(r) from the digitized Fig. 1 (linear interpolation, ends held).

    Parameters
    ----------
    rotor : int
        Harrington rotor number, 1 or 2 (rotor 2: the printed linear fit 30.6 - 0.1038 y % instead).

    Returns
    -------
    callable
        ``t_over_c(r)``: thickness ratio [-] at the radial station(s) r = y/R [-].
    """
    p = planform(rotor)
    ok = np.isfinite(p["thickness"])
    r, t = p["r"][ok], p["thickness"][ok]
    if rotor == 2:
        # the printed linear fit 30.6 - 0.1038 y (%) covers the whole blade
        return lambda x: (30.6 - 0.1038 * 150.0 * np.asarray(x)) / 100.0
    return lambda x: np.interp(x, r, t)


def thick_section_drag(thickness: float, reynolds_ref: float = 2.0e6, drag_level: float = 1.0) -> AnalyticSection:
    """Symmetric NACA four-digit section with a profile-drag model from thickness and Reynolds number.

    Zero-lift drag from the turbulent flat-plate skin friction with Hoerner's thickness form factor
    (Hoerner, Fluid-Dynamic Drag, 1965, ch. 6): cd0 = 2 Cf (1 + 2 t/c + 60 (t/c)^4), with
    Cf = 0.074 Re^-0.2 at ``reynolds_ref``, and the same Re^-0.2 scaling applied at each station's own
    Reynolds number by the section model. The lift-dependent part d2 alpha^2 uses d2 = 0.40 /rad^2,
    the value of the NACA 0012 polar cd = 0.0087 - 0.0216 alpha + 0.400 alpha^2 that Bailey (NACA
    Rep. 716) and Gessow used for rotor performance. Lift slope 5.73 /rad (Harrington's value),
    Cl_max 1.2 (thick sections at these Reynolds numbers). The same description is used for single
    and coaxial runs of a rotor; nothing is tuned per data set.

    Parameters
    ----------
    thickness : float
        Thickness ratio t/c [-].
    reynolds_ref : float, optional
        Reynolds number [-] at which the skin friction Cf is evaluated.
    drag_level : float, optional
        Scale [-] on the zero-lift drag (see :func:`profile_drag_level`).

    Returns
    -------
    AnalyticSection
        The section model.
    """
    cf = 0.074 * reynolds_ref**-0.2
    cd0 = drag_level * 2.0 * cf * (1.0 + 2.0 * thickness + 60.0 * thickness**4)
    return AnalyticSection(lift_slope=5.73, d0=cd0, d2=0.40, cl_max=1.2, cl_min=-1.2,
                           thickness=thickness, reynolds_ref=reynolds_ref, reynolds_exponent=0.2)


PROFILE_FIT_MAX_LOADING = 0.03  # CT/sigma of the points used for the profile-drag level


def usable_measurements(rotor: int) -> list[Measurement]:
    """The measured points whose marker identity is certain: points flagged ``overlap`` by the
    digitizer ("overlapping/partly hidden markers, identity or centre uncertain") are left out.

    Parameters
    ----------
    rotor : int
        Harrington rotor number, 1 or 2.

    Returns
    -------
    list of Measurement
        The points of :func:`load_measurements` not flagged ``overlap``.
    """
    return [m for m in load_measurements(rotor) if m.flag != "overlap"]


@lru_cache(maxsize=4)
def profile_drag_level(rotor: int) -> float:
    """Scale on the Hoerner zero-lift drag of :func:`thick_section_drag` fitted, as Harrington did
    for his own theory (TN 2318: cd polar "fitted to CT = 0 torque"), to the profile-dominated
    points (CT/sigma <= 0.03) of ALL this rotor's data sets pooled, single and coaxial, so one
    drag description serves every configuration of the rotor. Least squares on relative CP error;
    CP is linear in the scale to a very good approximation, refined by one secant step.

    Parameters
    ----------
    rotor : int
        Harrington rotor number, 1 or 2.

    Returns
    -------
    float
        The fitted scale on the zero-lift drag [-] (memoised: the fit runs once per rotor).
    """
    from ..analysis import compare_with_measurements

    pts = []
    for m in usable_measurements(rotor):
        sigma = SOLIDITY[rotor] * (2 if m.configuration == "coaxial" else 1)
        if 0.0 < m.CT <= PROFILE_FIT_MAX_LOADING * sigma:
            pts.append(m)
    settings = bemt_settings("best")

    def errors(scale):
        co = _best_rotor(rotor, 0.82, scale)
        cmp = compare_with_measurements(co, pts, settings)
        return np.array([p.relative_error for p in cmp.points])

    s0, s1 = 1.0, 0.9
    for _ in range(2):
        e0, e1 = errors(s0), errors(s1)
        de = (e1 - e0) / (s1 - s0)
        s_new = s0 - float(e0 @ de) / float(de @ de)
        s0, s1 = s_new, s_new + 0.01
    return float(s0)


def _best_rotor(number, wake_contraction, drag_level, section=None):
    from ..airfoils.spanwise import ThicknessFamily, sections_by_thickness

    tc = thickness_distribution(number)
    if section is None:
        section = lambda r: thick_section_drag(float(tc(r)), drag_level=drag_level)
    elif isinstance(section, ThicknessFamily):
        # each station takes the family member of the blade's own thickness ratio
        section = sections_by_thickness(section, lambda r: float(tc(r)))
    blade = Blade(radius=RADIUS, n_blades=2, chord=chord_distribution(number), twist=0.0,
                  root_cutout=ROOT_CUTOUT[number], section=section, thickness=tc)
    return CoaxialRotor(Rotor(blade, rotation="clockwise"), Rotor(blade, rotation="counterclockwise"),
                        separation=SEPARATION[number], wake_contraction=wake_contraction)


def harrington_rotor(number: int, fidelity: str = "paper", *, wake_contraction: float = DEFAULT_WAKE_CONTRACTION,
                     section=None, fit_drag_level: bool = True) -> CoaxialRotor:
    """Harrington coaxial rotor 1 or 2 as flown (upper clockwise seen from above, lower
    counter-clockwise). ``section`` overrides the section model (a model, a callable of r, or,
    with fidelity "best", a :class:`~coaxrotor.airfoils.ThicknessFamily` such as
    ``naca4_family("tripped")``, whose member at the blade's thickness is used at each radius).
    With fidelity "best", ``fit_drag_level`` scales the Hoerner zero-lift drag by
    :func:`profile_drag_level` (False: the unscaled Hoerner value).

    Parameters
    ----------
    number : int
        Harrington rotor number, 1 or 2.
    fidelity : str, optional
        "paper" (untapered, published solidity, Cd0 = 0.011) or "best" (real planform, root cutout,
        thickness-based drag); see the module docstring.
    wake_contraction : float, optional
        Contracted-wake radius of the upper rotor at the lower rotor, as a fraction of R [-].
    section : optional
        Section model overriding the fidelity's (see above); None: the fidelity's own.
    fit_drag_level : bool, optional
        With "best" and no ``section``: scale the zero-lift drag by the fitted level.

    Returns
    -------
    CoaxialRotor
        The coaxial rotor, radius 12.5 ft, two blades per rotor (memoised without ``section``).
    """
    if number not in FILES:
        raise InputError("number", number, "1 or 2 (Harrington rotor number)")
    choice("fidelity", fidelity, FIDELITIES)
    if section is None:
        return _named_rotor(number, fidelity, wake_contraction, bool(fit_drag_level))
    return _build_rotor(number, fidelity, wake_contraction, section, fit_drag_level)


@lru_cache(maxsize=None)
def _named_rotor(number, fidelity, wake_contraction, fit_drag_level):
    """The rotors with their own section models, memoised (a "best" rotor's drag fit runs once)."""
    return _build_rotor(number, fidelity, wake_contraction, None, fit_drag_level)


def _build_rotor(number, fidelity, wake_contraction, section, fit_drag_level) -> CoaxialRotor:
    if fidelity == "paper":
        chord = SOLIDITY[number] * math.pi * RADIUS / 2.0
        blade = Blade(radius=RADIUS, n_blades=2, chord=chord, twist=0.0, root_cutout=0.0,
                      section=section if section is not None else AnalyticSection(lift_slope=2 * math.pi, d0=0.011))
    else:
        level = profile_drag_level(number) if (fit_drag_level and section is None) else 1.0
        return _best_rotor(number, wake_contraction, level, section)
    upper = Rotor(blade, rotation="clockwise")
    lower = Rotor(blade, rotation="counterclockwise")
    return CoaxialRotor(upper, lower, separation=SEPARATION[number], wake_contraction=wake_contraction)


def bemt_settings(fidelity: str = "paper", **overrides):
    """BEMT options of each fidelity: the paper's (one-way coupling, small-angle form, Prandtl tip
    loss) or best physics: the lower rotor's induced inflow at the upper rotor, which matters at
    Harrington's close spacing, H/D = 0.08-0.09 (see coaxrotor.bemt.interference), and the
    general-angle form with swirl (lift and drag resolved through the inflow angle, tangential
    induction from the annulus's angular momentum; against the small-angle form it changes the RMS CP
    errors by -0.4 to +0.15 points, lower on four of the five data sets). These are the presets
    "paper" and "best-physics" of :mod:`coaxrotor.bemt.presets`.

    Parameters
    ----------
    fidelity : str, optional
        "paper" or "best".
    **overrides
        Further :class:`~coaxrotor.bemt.BEMTSettings` fields.

    Returns
    -------
    BEMTSettings
        The settings of the fidelity's preset with the overrides.
    """
    return bemt_preset(fidelity_preset(fidelity, "rotor"), **overrides)


def operating_point(tip_speed_ft_s: float) -> OperatingPoint:
    """Static thrust test at sea-level standard air (the full-scale tunnel, zero wind).

    Parameters
    ----------
    tip_speed_ft_s : float
        Tip speed Omega R [ft/s] (Harrington's 262, 327 or 500).

    Returns
    -------
    OperatingPoint
        Hover at that tip speed (stored in m/s), ISA sea level.
    """
    return OperatingPoint(tip_speed=tip_speed_ft_s * FT, atmosphere=Atmosphere())
