"""The built-in propellers of the validation (issue 6), built from the geometry files in
``shared/validation/reference`` (read there, never copied; see :mod:`coaxrotor.io.propeller_data`)
on the physics of :mod:`coaxrotor.propeller.models`:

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

Each propeller is built on first request and memoised (the geometry file read and the section
tables built once per set of arguments); the models are frozen, so the same object is returned.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

import numpy as np

from .._validation import InputError, choice, in_range
from ..airfoils.spanwise import ThicknessFamily
from ..geometry import Blade, Rotor
from ..io import propeller_data as ref
from ..propeller.models import PropellerModel, PropellerPhysics
from ..propeller.sections import clark_y_flat_face_angle, family_thickness_range, section_model

INCH = 0.0254
BLADE_ANGLE_REFERENCES = ("chord", "flat-face")
AIRFOIL_CHOICES = ("e63", "naca4412", "clarky")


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


@lru_cache(maxsize=None)
def apc10x7sf(physics: PropellerPhysics = PropellerPhysics(), airfoil: str = "e63") -> PropellerModel:
    """UIUC APC 10x7 SF (see the module docstring).

    Parameters
    ----------
    physics : PropellerPhysics, optional
        Physics switches (sections' Reynolds and Mach dependence, transition; BEMT options).
    airfoil : str, optional
        Section along the whole span: "e63" (default), "naca4412" or "clarky" (12 %).

    Returns
    -------
    PropellerModel
        The propeller (D = 10 in, 2 blades, blade angle on the chord line; memoised).
    """
    return _uiuc_propeller("apc10x7sf", "APC 10x7 SF", ref.UIUC_APC10X7SF_GEOMETRY, 10.0, ref.UIUC_APC10X7SF_AXIAL,
                           physics, airfoil)


@lru_cache(maxsize=None)
def apc42x4(physics: PropellerPhysics = PropellerPhysics(), airfoil: str = "clarky") -> PropellerModel:
    """UIUC APC 4.2x4 (see the module docstring).

    Parameters
    ----------
    physics : PropellerPhysics, optional
        Physics switches.
    airfoil : str, optional
        Section along the whole span: "clarky" (12 %, default), "e63" or "naca4412".

    Returns
    -------
    PropellerModel
        The propeller (D = 4.2 in, 2 blades, blade angle on the chord line; memoised).
    """
    return _uiuc_propeller("apc4.2x4", "APC 4.2x4", ref.UIUC_APC42X4_GEOMETRY, 4.2, ref.UIUC_APC42X4_AXIAL,
                           physics, airfoil)


@lru_cache(maxsize=None)
def naca658_blade(physics: PropellerPhysics = PropellerPhysics(), blade_angle_reference: str = "flat-face",
                  rotation: str = "counterclockwise") -> Rotor:
    """The NACA Report 658 propeller 5868-9 as a Rotor with twist = beta_r (+ the flat-face angle).

    Parameters
    ----------
    physics : PropellerPhysics, optional
        Physics switches.
    blade_angle_reference : str, optional
        "flat-face" (the measured angles are on the flat face: the Clark Y flat-face angle of each
        station's thickness is added to give chord-line angles) or "chord".
    rotation : str, optional
        "counterclockwise" or "clockwise".

    Returns
    -------
    Rotor
        The rotor, twist in rad on the chord line (memoised).
    """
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
    """NACA Report 658 propeller 5868-9 at a blade angle at 0.75R.

    Parameters
    ----------
    beta075_deg : float or None, optional
        Blade angle at 0.75R [deg] (-10 to 80); None: the blade angle comes from the measurement
        file (collective 0).
    physics : PropellerPhysics, optional
        Physics switches.
    blade_angle_reference : str, optional
        "flat-face" or "chord" (see :func:`naca658_blade`).

    Returns
    -------
    PropellerModel
        The propeller, named "naca658" or "naca658-<angle>deg".
    """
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
    reference geometry (FileNotFoundError when absent).

    Parameters
    ----------
    name : str
        Propeller name, case-insensitive ("apc42x4" is accepted for "apc4.2x4").
    physics : PropellerPhysics, optional
        Physics switches.
    **options
        Passed to the builder (``airfoil`` for the APCs, ``blade_angle_reference`` for NACA 658).

    Returns
    -------
    PropellerModel
        The propeller (InputError for an unknown name).
    """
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


__all__ = ["AIRFOIL_CHOICES", "BLADE_ANGLE_REFERENCES", "BUILTIN_NAMES", "apc10x7sf", "apc42x4", "builtin_propeller",
           "naca658", "naca658_blade"]
