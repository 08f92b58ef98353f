"""Vortex core models: swirl profiles, core growth with wake age, thin-ring constants.

Swirl profiles (v_theta / (Gamma / 2 pi h) at distance h from the vortex axis, core radius rc):

* ``"vatistas"`` (default): h^2 / (h^4 + rc^4)^(1/2), Vatistas' family with n = 2 (Vatistas, Kozel &
  Mih, Exp. Fluids 11, 1991), the model Bagai & Leishman (J. Aircraft 30(3), 1993) and Bhagwat &
  Leishman (AHS Forum 2002, "Generalized viscous vortex model ...") recommend for rotor tip
  vortices: it matches measured profiles better than Rankine or Lamb-Oseen.
* ``"scully"``: h^2 / (h^2 + rc^2) (Vatistas n = 1).
* ``"rankine"``: min(h^2/rc^2, 1).
* ``"lamb-oseen"``: 1 - exp(-alpha_L h^2/rc^2), alpha_L = 1.25643.

Core growth (Lamb-Oseen diffusion with Squire's eddy-viscosity correction, as used in the
Maryland free-vortex wake: Leishman, Bhagwat & Bagai, J. Aircraft 39(5), 2002, the paper's
Ref. 17; Bhagwat & Leishman 2002):

    rc(zeta) = sqrt(4 alpha_L delta nu (zeta + zeta_0) / Omega),    delta = 1 + a1 |Gamma_v| / nu,

with nu the kinematic viscosity, Omega the rotor speed, zeta the wake age [rad], zeta_0 an
effective origin offset that sets the core radius at the blade, and a1 Squire's empirical
coefficient. Defaults (``FVMSettings``): zeta_0 = 30 deg, a1 = 6.5e-5 (the value Bhagwat &
Leishman fit to rotor tip-vortex measurements; Squire's original estimate was about 2e-4).
Either an explicit initial radius r0 (rc^2 = r0^2 + 4 alpha_L delta nu zeta / Omega) or the
offset can be used (:func:`core_radius`).

Thin vortex rings (used by the self-induction correction of the wake and by the tests):
Saffman (Stud. Appl. Math. 49, 1970; Vortex Dynamics, 1992, ch. 11) gives the speed of a thin ring
of radius R and circulation Gamma with a core of radius a as

    U = Gamma / (4 pi R) [ln(8 R / a) - 1/2 + A],  A = lim_{r->inf} [(4 pi^2/Gamma^2) int_0^r s v(s)^2 ds - ln(r/a)],

so U = Gamma/(4 pi R) [ln(8R/a) - C] with C = 1/2 - A: Rankine 1/4 (Kelvin's result), Vatistas n=2
1/2, Scully 1, Lamb-Oseen (1 + ln 2 - gamma_E - ln alpha_L)/2 = 0.4438 (closed forms of A below).
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import InputError
from .kernels import CORE_MODELS, LAMB_OSEEN_ALPHA

EULER_GAMMA = 0.5772156649015329

#: C in U = Gamma/(4 pi R) [ln(8R/a) - C] for each core model (module docstring).
RING_SPEED_CONSTANT = {
    "rankine": 0.25,
    "vatistas": 0.5,
    "scully": 1.0,
    "lamb-oseen": 0.5 * (1.0 + math.log(2.0) - EULER_GAMMA - math.log(LAMB_OSEEN_ALPHA)),
}


def check_core_model(model: str) -> str:
    """Return ``model`` if it is a known core model, else raise InputError naming "core_model".

    Parameters
    ----------
    model : str
        ``"vatistas"``, ``"scully"``, ``"rankine"`` or ``"lamb-oseen"``.
    """
    if model not in CORE_MODELS:
        raise InputError("core_model", model, "one of " + ", ".join(repr(m) for m in CORE_MODELS))
    return model


def swirl_ratio(model: str, h, core_radius):
    """Swirl profile v_theta / (Gamma / (2 pi h)) of a straight vortex (module docstring; numpy, broadcast).

    Parameters
    ----------
    model : str
        Core model.
    h : array_like
        Distance from the vortex axis [m].
    core_radius : array_like
        Core radius rc [m].

    Returns
    -------
    numpy.ndarray
        The ratio [-] (1 far from the core).
    """
    check_core_model(model)
    h = np.asarray(h, dtype=float)
    rc = np.asarray(core_radius, dtype=float)
    if model == "vatistas":
        return h**2 / np.sqrt(h**4 + rc**4)
    if model == "scully":
        return h**2 / (h**2 + rc**2)
    if model == "rankine":
        return np.minimum(h**2 / np.maximum(rc**2, 1e-300), 1.0)
    return 1.0 - np.exp(-LAMB_OSEEN_ALPHA * h**2 / np.maximum(rc**2, 1e-300))


def ring_speed(circulation: float, ring_radius: float, core_radius: float, model: str) -> float:
    """Self-induced speed of a thin vortex ring (Saffman): U = Gamma / (4 pi R) [ln(8R/a) - C].

    Parameters
    ----------
    circulation : float
        Ring circulation Gamma [m^2/s].
    ring_radius : float
        Ring radius R [m].
    core_radius : float
        Core radius a [m].
    model : str
        Core model (sets C, :data:`RING_SPEED_CONSTANT`).

    Returns
    -------
    float
        Speed [m/s] along the ring's axis.
    """
    check_core_model(model)
    return circulation / (4.0 * math.pi * ring_radius) * (
        math.log(8.0 * ring_radius / core_radius) - RING_SPEED_CONSTANT[model]
    )


def local_cutoff_length(core_radius, model: str):
    """Cut-off arc length delta of the local self-induction of a curved filament.

    Cutting the singular Biot-Savart integral at +-delta around a point of a thin ring reproduces the
    ring speed with the given core: ln(4R/delta) = ln(8R/a) - C, i.e. delta = a exp(C) / 2 (see
    :mod:`coaxrotor.fvm.filaments` for its use in the self-induction term).

    Parameters
    ----------
    core_radius : array_like
        Core radius a [m].
    model : str
        Core model (sets C).

    Returns
    -------
    numpy.ndarray
        delta [m].
    """
    return np.asarray(core_radius, dtype=float) * math.exp(RING_SPEED_CONSTANT[model]) / 2.0


def eddy_viscosity_factor(circulation, kinematic_viscosity: float, squire_coefficient: float):
    """Squire's eddy-viscosity factor delta = 1 + a1 |Gamma| / nu (vortex Reynolds number Re_v = |Gamma| / nu).

    Parameters
    ----------
    circulation : array_like
        Vortex circulation Gamma [m^2/s].
    kinematic_viscosity : float
        nu [m^2/s].
    squire_coefficient : float
        a1 [-].

    Returns
    -------
    numpy.ndarray
        delta [-].
    """
    return 1.0 + squire_coefficient * np.abs(np.asarray(circulation, dtype=float)) / kinematic_viscosity


def core_radius(
    wake_age,
    circulation,
    kinematic_viscosity: float,
    rotor_speed: float,
    *,
    squire_coefficient: float = 6.5e-5,
    age_offset: float = math.radians(30.0),
    initial_radius: float | None = None,
):
    """Viscous core radius at wake age zeta (module docstring): rc = sqrt(4 alpha_L delta nu (zeta + zeta_0) / Omega).

    Broadcasts over ``wake_age`` and ``circulation``.

    Parameters
    ----------
    wake_age : array_like
        Wake age zeta [rad].
    circulation : array_like
        Vortex circulation Gamma [m^2/s] (Squire's factor).
    kinematic_viscosity : float
        nu [m^2/s].
    rotor_speed : float
        Omega [rad/s].
    squire_coefficient : float, optional
        a1 [-] (default 6.5e-5).
    age_offset : float, optional
        Effective origin offset zeta_0 [rad] (default 30 deg).
    initial_radius : float, optional
        r0 [m]; when given it replaces the age offset: rc^2 = r0^2 + 4 alpha_L delta nu zeta / Omega.

    Returns
    -------
    numpy.ndarray
        rc [m].
    """
    delta = eddy_viscosity_factor(circulation, kinematic_viscosity, squire_coefficient)
    growth = 4.0 * LAMB_OSEEN_ALPHA * delta * kinematic_viscosity / rotor_speed
    age = np.asarray(wake_age, dtype=float)
    if initial_radius is not None:
        return np.sqrt(initial_radius**2 + growth * age)
    return np.sqrt(growth * (age + age_offset))
