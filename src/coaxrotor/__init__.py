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

import os as _os

# numba's OpenMP threads (the free wake's Biot-Savart sums) wait for the next parallel loop by
# spinning, 300,000 turns by default: the free wake's Python half then keeps the second core busy
# for nothing. 10,000 turns: the quick Figs. 10-11 of reproduce took 28.0 s wall and 36 s of CPU
# instead of 28.4 s and 56 s, the default coaxial trim (bench_fvm) 54.3 s either way with 96 s of
# CPU instead of 109 s (docs/fvm.md, "Kernels and speed"). Read by libgomp when numba first starts it; a value
# the user has set is kept.
_os.environ.setdefault("GOMP_SPINCOUNT", "10000")

from ._validation import InputError  # noqa: E402
from .airfoils import AnalyticSection  # noqa: E402
from .bemt import BEMTSettings, bemt_preset, solve_coaxial, solve_rotor  # noqa: E402
from .geometry import Blade, CoaxialRotor, Rotor  # noqa: E402
from .operating import Atmosphere, OperatingPoint  # noqa: E402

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
