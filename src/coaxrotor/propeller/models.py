"""Propeller models: physics switches and the built-in propellers of the validation (issue 6).

:class:`PropellerPhysics` gathers the switches that matter in axial flight (swirl, Prandtl tip and
hub loss, small-angle vs general-angle BEMT, section Reynolds and Mach dependence, boundary-layer
transition of the polars) and turns them into the core's :class:`~coaxrotor.bemt.BEMTSettings`
and section tables. :func:`builtin_propeller` builds the measured propellers from the geometry
files in ``shared/validation/reference`` (read there, never copied; see
:mod:`coaxrotor.propeller.reference`):

``apc10x7sf``      UIUC APC 10x7 Slow Flyer: D = 10 in, 2 blades, UIUC-measured chord and blade
                   angle (r/R 0.15..1); section E63 (APC's geometry file: E63 to 0.98R, the tip
                   blending into APC12 = NACA 4412, ignored here), blade angle on the chord line.
``apc4.2x4``       UIUC APC 4.2x4 Free Flight: D = 4.2 in, 2 blades, UIUC geometry; Clark Y 12%
                   (APC lists Clark Y, 21% thick at the root to 12% at the tip; the UIUC file has no
                   thickness), blade angle on the chord line (UIUC geometry convention).
``naca658-<b>deg`` NACA Report 658 propeller 5868-9: D = 10 ft, 3 blades, Clark Y with the thickness
                   of the geometry file (clamped to the 30% family member inboard of r = 0.3, where
                   the shank is thicker), blade angle b at 0.75R measured on the flat face (see
                   ``coaxrotor.propeller.sections``); ``naca658`` alone takes the blade angle from the
                   measurement file.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .._validation import InputError, choice, in_range
from ..airfoils.spanwise import ThicknessFamily
from ..bemt import BEMTSettings
from ..bemt.presets import FIDELITIES, PAIR_OPTIONS, PRESETS, bemt_preset, fidelity_preset
from ..geometry import Blade, CoaxialRotor, Rotor
from . import reference as ref
from .sections import clark_y_flat_face_angle, family_thickness_range, section_model

INCH = 0.0254
FT = 0.3048
BLADE_ANGLE_REFERENCES = ("chord", "flat-face")
AIRFOIL_CHOICES = ("e63", "naca4412", "clarky")

# PAIR_OPTIONS (imported above, re-exported): the core's coaxial options for a contra-rotating pair in
# axial flight, defined with the presets in coaxrotor.bemt.presets ("contra-rotating" = "propeller" + them)

# PropellerPhysics field -> the BEMTSettings field it sets; its defaults are the "propeller" preset's
_BEMT_FIELDS = {"form": "form", "swirl": "swirl", "tip_loss": "tip_loss", "hub_loss": "root_loss",
                "n_stations": "n_stations", "spacing": "spacing"}
_BEST = bemt_preset("propeller")


@dataclass(frozen=True)
class PropellerPhysics:
    """Physics switches of a propeller calculation (strings, SI inside).

    form : "general" (phi = atan(lambda / (r (1 - a'))), lift and drag resolved through phi) or
        "small-angle" (the paper's Eqs. 12-19).
    swirl : tangential induction (general form only).
    tip_loss, hub_loss : "prandtl-sine" (Glauert's propeller form f = (B/2)(1 - r)/(r sin phi)),
        "prandtl" (the paper's Eq. 10, phi in place of sin phi) or "none"; the hub factor uses
        (r - r_hub)/r_hub with r_hub the blade's root cutout.
    reynolds : "local" (section polars at each station's Reynolds number) or a reference Reynolds
        number used everywhere.
    mach : "local" (compressible tables at the station's helical Mach number) or "incompressible".
    transition : boundary-layer transition of the NeuralFoil polars, "tripped" (x/c = 0.05) or "free".
    n_stations, spacing : radial discretisation of the core BEMT.
    The BEMT switches default to the "propeller" preset (:mod:`coaxrotor.bemt.presets`).
    lift_scale : DIAGNOSTIC ONLY (default 1 = the model): section lift multiplied about the
        zero-lift angle, for the sensitivity studies of the validation note
        (``coaxrotor.propeller.sections``); not a physical model, never to be tuned into a default.
    """

    form: str = _BEST.form
    swirl: bool = _BEST.swirl
    tip_loss: str = _BEST.tip_loss
    hub_loss: str = _BEST.root_loss
    reynolds: object = "local"
    mach: str = "local"
    transition: str = "tripped"
    n_stations: int = _BEST.n_stations
    spacing: str = _BEST.spacing
    lift_scale: float = 1.0

    def __post_init__(self):
        # BEMTSettings validates form/losses/swirl/stations
        self.bemt_settings()
        if isinstance(self.reynolds, str):
            choice("reynolds", self.reynolds, ("local",))
        else:
            in_range("reynolds", self.reynolds, 1.0, 1e9)
        choice("mach", self.mach, ("local", "incompressible"))
        choice("transition", self.transition, ("tripped", "free"))
        in_range("lift_scale", self.lift_scale, 0.5, 1.5)

    def bemt_settings(self, **overrides) -> BEMTSettings:
        """The core BEMT settings of these switches; ``overrides`` set further BEMTSettings fields
        (e.g. :data:`PAIR_OPTIONS` for a contra-rotating pair)."""
        base = {b: getattr(self, p) for p, b in _BEMT_FIELDS.items()}
        return BEMTSettings(**(base | overrides))

    @classmethod
    def fidelity(cls, name: str) -> "PropellerPhysics":
        """"best": the defaults (the "propeller" preset); "paper": the paper's BEMT (the
        "propeller-paper" preset: small-angle form, no swirl, Eq. 10 tip loss, no hub loss) on the
        same section tables."""
        return cls.from_preset(fidelity_preset(name, "propeller"))

    @classmethod
    def from_preset(cls, name: str, **changes) -> "PropellerPhysics":
        """The switches of a single-propeller preset of :data:`coaxrotor.bemt.presets.PRESETS` (one
        that sets no BEMTSettings field beyond these switches away from its default), ``changes``
        setting further PropellerPhysics fields."""
        s = bemt_preset(name)
        if _extra_fields(s):
            fits = [n for n in PRESETS if not _extra_fields(bemt_preset(n))]
            raise InputError("preset", name, "a single-propeller preset (" + ", ".join(repr(n) for n in fits)
                             + f"); {name!r} also sets " + ", ".join(_extra_fields(s)))
        return cls(**({p: getattr(s, b) for p, b in _BEMT_FIELDS.items()} | changes))

    def replace(self, **changes) -> "PropellerPhysics":
        return replace(self, **changes)

    def describe(self) -> str:
        return (f"{self.form} form, swirl {'on' if self.swirl else 'off'}, tip loss {self.tip_loss}, hub loss "
                f"{self.hub_loss}, Reynolds {self.reynolds}, Mach {self.mach}, transition {self.transition}, "
                f"{self.n_stations} stations"
                + ("" if self.lift_scale == 1.0 else f", DIAGNOSTIC lift scale {self.lift_scale:g}"))


def _extra_fields(settings: BEMTSettings) -> list[str]:
    """The BEMTSettings fields PropellerPhysics cannot hold that ``settings`` sets away from the defaults."""
    default = BEMTSettings()
    return [f.name for f in fields(BEMTSettings) if f.name not in _BEMT_FIELDS.values()
            and getattr(settings, f.name) != getattr(default, f.name)]


@dataclass(frozen=True)
class PropellerModel:
    """A propeller ready to run: the rotor, the collective added to its twist [rad], provenance.

    The blade angle at radius r is theta(r) = collective + twist(r) (chord line);
    ``blade_angle_reference`` says how the quoted blade angle relates to the chord line."""

    name: str
    rotor: Rotor
    collective: float
    description: str
    blade_angle_reference: str = "chord"
    data_file: str | None = None
    beta075: float | None = None  # quoted blade angle at 0.75R [rad] (None: not a fixed setting)
    physics: PropellerPhysics = field(default_factory=PropellerPhysics)

    @property
    def diameter(self) -> float:
        return 2.0 * self.rotor.radius

    @property
    def radius(self) -> float:
        return self.rotor.radius

    def with_blade_angle(self, beta075: float) -> "PropellerModel":
        """The same propeller with its blades set to the quoted angle ``beta075`` [rad] at 0.75R
        (valid for models whose collective is the quoted angle, e.g. NACA 658)."""
        if not self.name.startswith("naca658"):
            raise InputError("model", self.name, "a propeller with an adjustable blade angle (naca658)")
        deg = math.degrees(beta075)
        return replace(self, name=f"naca658-{deg:g}deg", collective=float(beta075), beta075=float(beta075))


def _family_section(family_or_table, thickness):
    if isinstance(family_or_table, ThicknessFamily):
        return family_or_table.at(float(thickness))
    return family_or_table


def _blade_sections(airfoil: str, physics: PropellerPhysics, thickness: np.ndarray | None):
    sec = section_model(airfoil, physics.transition, physics.reynolds, physics.mach, physics.lift_scale)
    if not isinstance(sec, ThicknessFamily):
        return sec
    lo, hi = family_thickness_range(airfoil)
    t = np.clip(np.asarray(thickness if thickness is not None else [0.12], dtype=float), lo, hi)
    return [sec.at(float(x)) for x in t]


def _uiuc_propeller(name: str, label: str, geometry_file: str, diameter_in: float, data_file: str,
                    physics: PropellerPhysics, airfoil: str) -> PropellerModel:
    """A UIUC-measured propeller: chord and blade angle (chord line) from its geometry file, one
    section along the span (Clark Y at 12% when ``airfoil`` is "clarky")."""
    choice("airfoil", airfoil, AIRFOIL_CHOICES)
    g = ref.read_uiuc_geometry(ref.reference_file(geometry_file), diameter=diameter_in * INCH)
    r = np.array(g.r)
    sec = _blade_sections(airfoil, physics, np.full(r.size, 0.12) if airfoil == "clarky" else None)
    blade = Blade(g.radius, g.n_blades, chord=np.array(g.chord_over_radius) * g.radius, twist=np.array(g.beta),
                  root_cutout=float(r[0]), section=sec, stations=r)
    return PropellerModel(name, Rotor(blade), 0.0,
                          f"{label} (UIUC geometry {geometry_file}), 2 blades, D = {diameter_in:g} in, {airfoil}",
                          "chord", data_file, None, physics)


def apc10x7sf(physics: PropellerPhysics = PropellerPhysics(), airfoil: str = "e63") -> PropellerModel:
    """UIUC APC 10x7 SF (see the module docstring)."""
    return _uiuc_propeller("apc10x7sf", "APC 10x7 SF", ref.UIUC_APC10X7SF_GEOMETRY, 10.0, ref.UIUC_APC10X7SF_AXIAL,
                           physics, airfoil)


def apc42x4(physics: PropellerPhysics = PropellerPhysics(), airfoil: str = "clarky") -> PropellerModel:
    """UIUC APC 4.2x4 (see the module docstring)."""
    return _uiuc_propeller("apc4.2x4", "APC 4.2x4", ref.UIUC_APC42X4_GEOMETRY, 4.2, ref.UIUC_APC42X4_AXIAL,
                           physics, airfoil)


def naca658_blade(physics: PropellerPhysics = PropellerPhysics(), blade_angle_reference: str = "flat-face",
                  rotation: str = "counterclockwise") -> Rotor:
    """The NACA Report 658 propeller 5868-9 as a Rotor with twist = beta_r (+ the flat-face angle)."""
    choice("blade_angle_reference", blade_angle_reference, BLADE_ANGLE_REFERENCES)
    g = ref.read_naca658_geometry(ref.reference_file(ref.NACA658_GEOMETRY))
    r = np.array(g.r)
    t = np.array(g.thickness_ratio)
    twist = np.array(g.beta)
    if blade_angle_reference == "flat-face":
        lo, hi = family_thickness_range("clarky")
        twist = twist + clark_y_flat_face_angle(np.clip(t, lo, hi))
    sec = _blade_sections("clarky", physics, t)
    blade = Blade(g.radius, g.n_blades, chord=np.array(g.chord_over_radius) * g.radius, twist=twist,
                  root_cutout=float(r[0]), section=sec, stations=r, thickness=t)
    return Rotor(blade, rotation)


def naca658(beta075_deg: float | None = None, physics: PropellerPhysics = PropellerPhysics(),
            blade_angle_reference: str = "flat-face") -> PropellerModel:
    """NACA Report 658 propeller 5868-9 at blade angle ``beta075_deg`` [deg] at 0.75R (None: the
    blade angle comes from the measurement file)."""
    rotor = naca658_blade(physics, blade_angle_reference)
    beta = None if beta075_deg is None else math.radians(in_range("beta075_deg", beta075_deg, -10.0, 80.0))
    name = "naca658" if beta is None else f"naca658-{beta075_deg:g}deg"
    return PropellerModel(name, rotor, 0.0 if beta is None else beta,
                          f"NACA Report 658 propeller 5868-9 ({ref.NACA658_GEOMETRY}), 3 blades, D = 10 ft, Clark Y, "
                          f"blade angle on the {blade_angle_reference.replace('-', ' ')}",
                          blade_angle_reference, ref.NACA658_DATA, beta, physics)


BUILTIN_NAMES = ("apc10x7sf", "apc4.2x4", "naca658", "naca658-15deg", "naca658-25deg", "naca658-35deg", "naca658-55deg")
_NACA_RE = re.compile(r"^naca658(?:-(?P<b>-?\d+(?:\.\d+)?)deg)?$")


def builtin_propeller(name: str, physics: PropellerPhysics = PropellerPhysics(), **options) -> PropellerModel:
    """One of :data:`BUILTIN_NAMES` (``naca658-<angle>deg`` takes any angle). Needs the shared
    reference geometry (FileNotFoundError when absent)."""
    key = name.strip().lower()
    if key == "apc10x7sf":
        return apc10x7sf(physics, **options)
    if key in ("apc4.2x4", "apc42x4"):
        return apc42x4(physics, **options)
    m = _NACA_RE.match(key)
    if m:
        b = m.group("b")
        return naca658(None if b is None else float(b), physics, **options)
    raise InputError("propeller", name, f"one of {', '.join(BUILTIN_NAMES)} (naca658-<angle>deg for any angle)")


def contra_rotating_pair(front: Rotor, rear: Rotor | None = None, separation: float = 0.0,
                         wake_contraction: float = 1.0) -> CoaxialRotor:
    """A contra-rotating pair from two rotors (the same blade front and rear by default): the front
    rotor is the coaxial's ``upper``, the rear its ``lower``; the rear turns the other way."""
    rear = rear if rear is not None else front
    other = "clockwise" if front.rotation == "counterclockwise" else "counterclockwise"
    return CoaxialRotor(front, Rotor(rear.blade, other), separation=separation, wake_contraction=wake_contraction)


__all__ = ["PAIR_OPTIONS", "PropellerPhysics", "PropellerModel", "builtin_propeller", "apc10x7sf", "apc42x4", "naca658",
           "naca658_blade", "contra_rotating_pair", "BUILTIN_NAMES"]
