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
    """Wake contraction r_c of the upper rotor from a trimmed free-vortex-wake run.

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial rotor.
    operating : OperatingPoint
        Flight condition (climb speed, density, rotor speed).
    target_CT : float
        System thrust coefficient CW = CTu + CTl [-] the FVM is trimmed to (torque balance).
    settings : FVMSettings, optional
        Free-wake settings (defaults when None).

    Returns
    -------
    tuple of (float, FVMSolution)
        r_c [-]: the upper tip vortices' mean radius / R where they cross the lower rotor's plane
        (NaN if the wake does not reach it), and the FVM solution it came from.
    """
    if not isinstance(coaxial, CoaxialRotor):
        raise InputError("coaxial", coaxial, "a coaxrotor.CoaxialRotor")
    sol = trim_fvm(coaxial, operating, target_CT, settings)
    return sol.wake_contraction, sol


def bemt_with_fvm_contraction(coaxial: CoaxialRotor, operating, target_CT: float, mode: str = "torque-balance",
                              bemt_settings=None, fvm_settings: FVMSettings | None = None):  # fmt: skip
    """Trim the coaxial BEMT with the wake contraction r_c taken from the FVM.

    If the FVM wake does not reach the lower rotor (NaN contraction), the rotor's own
    ``wake_contraction`` is used and the BEMT result's message says so.

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial rotor.
    operating : OperatingPoint
        Flight condition.
    target_CT : float
        System thrust coefficient CW [-] both models are trimmed to.
    mode : str, optional
        BEMT trim (``coaxrotor.trim.trim_coaxial``): ``"torque-balance"`` (CQu = CQl, default) or ``"equal-thrust"``.
    bemt_settings : BEMTSettings, optional
        BEMT settings (defaults when None).
    fvm_settings : FVMSettings, optional
        Free-wake settings (defaults when None).

    Returns
    -------
    tuple of (CoaxialResult, FVMSolution)
        The trimmed BEMT result and the FVM solution that gave r_c.
    """
    from ..bemt import BEMTSettings
    from ..trim import trim_coaxial

    rc, sol = fvm_wake_contraction(coaxial, operating, target_CT, fvm_settings)
    st = BEMTSettings() if bemt_settings is None else bemt_settings
    use = rc if (math.isfinite(rc) and 0.0 < rc <= 1.0) else None
    bemt = trim_coaxial(coaxial.with_wake_contraction(use), operating, target_CT, mode, st)
    return bemt, sol
