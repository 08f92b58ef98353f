"""BEMT with the wake contraction taken from a free-vortex-wake run of the same rotor (issue item
"Coupling"): the paper sets the BEMT's r_c from its FVM (0.82 in hover, 0.95 in axial flight).

:func:`fvm_wake_contraction` trims the FVM and returns the upper wake's radius at the lower rotor's
plane; :func:`bemt_with_fvm_contraction` then trims the coaxial BEMT (``coaxrotor.trim``) with that
r_c. The FVM solution is returned too, so the two can be compared station by station.
"""

from __future__ import annotations

import math

from .._validation import InputError
from ..geometry import CoaxialRotor
from .settings import FVMSettings
from .solver import trim_fvm


def fvm_wake_contraction(coaxial: CoaxialRotor, operating, target_CT: float, settings: FVMSettings | None = None):
    """(r_c, FVM solution): the upper tip vortices' mean radius / R where they cross the lower rotor's
    plane, from an FVM trimmed to ``target_CT`` with torque balance."""
    if not isinstance(coaxial, CoaxialRotor):
        raise InputError("coaxial", coaxial, "a coaxrotor.CoaxialRotor")
    sol = trim_fvm(coaxial, operating, target_CT, settings)
    return sol.wake_contraction, sol


def bemt_with_fvm_contraction(coaxial: CoaxialRotor, operating, target_CT: float, mode: str = "torque-balance",
                              bemt_settings=None, fvm_settings: FVMSettings | None = None):  # fmt: skip
    """Trim the coaxial BEMT with r_c from the FVM. Returns (BEMT result, FVM solution). If the FVM
    wake does not reach the lower rotor (NaN contraction), the rotor's own ``wake_contraction`` is
    used and the BEMT result's message says so."""
    from ..bemt import BEMTSettings
    from ..trim import trim_coaxial

    rc, sol = fvm_wake_contraction(coaxial, operating, target_CT, fvm_settings)
    st = BEMTSettings() if bemt_settings is None else bemt_settings
    use = rc if (math.isfinite(rc) and 0.0 < rc <= 1.0) else None
    bemt = trim_coaxial(coaxial.with_wake_contraction(use), operating, target_CT, mode, st)
    return bemt, sol
