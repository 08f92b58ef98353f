"""coaxrotor: aerodynamic analysis and design of coaxial (contra-rotating) rotors and proprotors.

Implements Leishman & Ananthan, "Aerodynamic Optimization of a Coaxial Proprotor" (AHS Forum 2006):
simple momentum theory, a coaxial blade element momentum theory with trims, coaxial figures of merit
and efficiencies, validated against Harrington's coaxial rotors (NACA TN 2318).
SI units and radians throughout; coefficients use one rotor's disk area A = pi R^2 and its tip speed
Omega R (a coaxial whose rotors run at their own speeds, ``OperatingPoint.lower_speed_ratio``: each
rotor's coefficients on its own tip speed, the system's on the upper rotor's; docs/theory.md).

The names re-exported here are the entry points: :func:`solve_rotor` and :func:`solve_coaxial` (the
BEMT at fixed collectives, Eqs. 15-19), :class:`BEMTSettings` and :func:`bemt_preset` (its options),
the geometry (:class:`Blade`, :class:`Rotor`, :class:`CoaxialRotor`), the operating state
(:class:`OperatingPoint`, :class:`Atmosphere`), the section model :class:`AnalyticSection` and
:class:`InputError`, raised for an invalid input. The trims are in :mod:`coaxrotor.trim`.
"""

from ._validation import InputError
from .airfoils import AnalyticSection
from .bemt import BEMTSettings, bemt_preset, solve_coaxial, solve_rotor
from .geometry import Blade, CoaxialRotor, Rotor
from .operating import Atmosphere, OperatingPoint

__version__ = "0.1.0"

__all__ = [
    "AnalyticSection",
    "Atmosphere",
    "BEMTSettings",
    "Blade",
    "CoaxialRotor",
    "InputError",
    "bemt_preset",
    "OperatingPoint",
    "Rotor",
    "solve_coaxial",
    "solve_rotor",
    "__version__",
]
