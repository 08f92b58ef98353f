"""coaxrotor: aerodynamic analysis and design of coaxial (contra-rotating) rotors and proprotors.

Implements Leishman & Ananthan, "Aerodynamic Optimization of a Coaxial Proprotor" (AHS Forum 2006):
simple momentum theory, a coaxial blade element momentum theory with trims, coaxial figures of merit
and efficiencies, validated against Harrington's coaxial rotors (NACA TN 2318).
SI units and radians throughout; coefficients use one rotor's disk area.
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
