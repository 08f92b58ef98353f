"""Exact gradients of coaxial BEMT performance with respect to the blade pitch and chord.

At fixed pitch theta_j and chord c_j of every annulus, the BEMT solves R_j(lam_j; theta_j, c_j,
lam_in_j) = 0 on each annulus (Eqs. 11-12, 15-19, tip loss iterated). The lower rotor's incoming
inflow inside r_c is the upper slipstream, lam_in,l = lam_inf + W lam_iu / r_c^2 (Eq. 18, W the
interpolation of the streamtube mapping, docs/theory.md). By the implicit function theorem

    d lam_u = -(R_theta d theta_u + R_c d c_u) / R_lam                          (upper)
    d lam_l = -(R_theta d theta_l + R_c d c_l + R_lamin (W d lam_u) / r_c^2) / R_lam  (lower)

and the rotor totals CT = sum dCT_j dr_j, CQ = sum dCQ_j dr_j, and the section cl_j and angle of
attack alpha_j follow by the chain rule. The partial derivatives R_x, dCT_x, ... of the explicit
annulus equations come from ``kernels.station_partials`` (they include the Mach- and
Reynolds-number dependence of the section on the local velocity and chord). No iterated solve is
differentiated numerically; the tests compare these gradients with careful central differences
of the converged BEMT.

Forward mode: the design Jacobians d theta/dx, d c/dx (n x P) are pushed through the chain for the
P design variables at once (P is small: a few spline coefficients and the collectives).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .._validation import InputError
from ..bemt import kernels as BK
from ..bemt.solver import BEMTSettings, PreparedCoaxial, RotorAir, solve_stations, lower_incoming_inflow
from . import kernels as DK


@dataclass(frozen=True)
class RotorSensitivity:
    """One rotor's totals, station values and their derivatives with respect to the P design variables.

    n is the number of annuli, P of design variables (in their own units; pitch in rad, chord in m).

    Parameters
    ----------
    CT : float
        Thrust coefficient [-].
    CQ : float
        Torque (= power) coefficient [-].
    dCT : numpy.ndarray, shape (P,)
        dCT/dx.
    dCQ : numpy.ndarray, shape (P,)
        dCQ/dx.
    cl : numpy.ndarray, shape (n,)
        Section lift coefficient [-].
    dcl : numpy.ndarray, shape (n, P)
        dcl/dx.
    alpha : numpy.ndarray, shape (n,)
        Angle of attack [rad].
    dalpha : numpy.ndarray, shape (n, P)
        dalpha/dx [rad per unit x].
    mach : numpy.ndarray, shape (n,)
        Section Mach number [-].
    dmach : numpy.ndarray, shape (n, P)
        dM/dx.
    dlam : numpy.ndarray, shape (n, P)
        d lambda/dx of the annulus inflow.
    """

    CT: float
    CQ: float
    dCT: np.ndarray  # (P,)
    dCQ: np.ndarray  # (P,)
    cl: np.ndarray  # (n,)
    dcl: np.ndarray  # (n, P)
    alpha: np.ndarray  # (n,) angle of attack [rad]
    dalpha: np.ndarray  # (n, P)
    mach: np.ndarray  # (n,)
    dmach: np.ndarray  # (n, P)
    dlam: np.ndarray  # (n, P)


@dataclass(frozen=True)
class CoaxialSensitivity:
    """Both rotors' sensitivities at one design (:func:`coaxial_sensitivities`).

    Parameters
    ----------
    upper : RotorSensitivity
        The upper rotor's.
    lower : RotorSensitivity
        The lower rotor's.
    out_upper : numpy.ndarray
        Station rows (``bemt.kernels.O_*``) of the upper rotor's solution.
    out_lower : numpy.ndarray
        Station rows of the lower rotor's solution.
    lam_in_lower : numpy.ndarray
        The lower rotor's incoming inflow [-] (Eq. 18).
    converged : bool
        Every annulus of both rotors converged.
    """

    upper: RotorSensitivity
    lower: RotorSensitivity
    out_upper: np.ndarray  # station rows (kernels.O_*) of the solution
    out_lower: np.ndarray
    lam_in_lower: np.ndarray
    converged: bool

    @property
    def CT(self) -> float:
        """System thrust coefficient CTu + CTl [-]."""
        return self.upper.CT + self.lower.CT

    @property
    def CP(self) -> float:
        """System power coefficient CQu + CQl [-] (CP = CQ)."""
        return self.upper.CQ + self.lower.CQ


def interpolation_matrix(prep: PreparedCoaxial, idx, w, inside, wake_contraction: float, settings: BEMTSettings):
    """Return W / r_c^2 = d lam_in,lower / d lam_upper for the lower-inflow model in use (Eq. 18).

    Parameters
    ----------
    prep : PreparedCoaxial
        The discretised coaxial.
    idx : numpy.ndarray
        Per lower station, the upper station below the streamtube point (``lower_incoming_inflow``).
    w : numpy.ndarray
        The interpolation weight towards ``idx + 1``.
    inside : numpy.ndarray of bool
        Lower stations inside the upper wake (r < r_c).
    wake_contraction : float
        r_c [-].
    settings : BEMTSettings
        Its ``lower_inflow`` model ("disk-average" maps the upper rotor's mean inflow).

    Returns
    -------
    numpy.ndarray, shape (n_lower, n_upper)
    """
    nl, nu = prep.lower.r.size, prep.upper.r.size
    M = np.zeros((nl, nu))
    rc2 = wake_contraction**2
    if settings.lower_inflow == "disk-average":
        row = 2.0 * prep.upper.r * prep.upper.dr / rc2
        M[np.asarray(inside, bool)] = row
        return M
    for j in range(nl):
        if not inside[j]:
            continue
        k = int(idx[j])
        t = float(w[j])
        M[j, k] += (1.0 - t) / rc2
        if t != 0.0:
            M[j, min(k + 1, nu - 1)] += t / rc2
    return M


def _partials(prep_rotor, air, theta, out, lam_in, settings):
    form, tip, root = settings._codes[:3]
    n = prep_rotor.r.size
    P = np.empty((DK.N_PARTIALS, n))
    DK.station_partials(prep_rotor.r, prep_rotor.chord, np.ascontiguousarray(theta, dtype=float),
                        np.ascontiguousarray(out[BK.O_LAM]), np.ascontiguousarray(lam_in, dtype=float),
                        out[BK.O_STATE].astype(np.int64), float(prep_rotor.n_blades), prep_rotor.radius,
                        prep_rotor.root_cutout, tip, root, form, prep_rotor.kinds, prep_rotor.params, prep_rotor.blob,
                        air.tip_speed, air.density, air.viscosity, air.sound, P)
    return P


def _rotor_sens(prep_rotor, air, out, P, Jt, Jc, dlam_in, settings) -> RotorSensitivity:
    """Chain rule for one rotor; dlam_in (n x P) is d lam_in / dx (zeros for the upper rotor)."""
    RL = P[DK.P_R_LAM]
    safe = np.where(RL != 0.0, RL, 1.0)
    a = np.where(RL != 0.0, -P[DK.P_R_THETA] / safe, 0.0)
    b = np.where(RL != 0.0, -P[DK.P_R_CHORD] / safe, 0.0)
    e = np.where(RL != 0.0, -P[DK.P_R_LAMIN] / safe, 0.0)
    dlam = a[:, None] * Jt + b[:, None] * Jc + e[:, None] * dlam_in
    dr = prep_rotor.dr
    dct = P[DK.P_CT_LAM][:, None] * dlam + P[DK.P_CT_THETA][:, None] * Jt + P[DK.P_CT_CHORD][:, None] * Jc
    dcq = P[DK.P_CQ_LAM][:, None] * dlam + P[DK.P_CQ_THETA][:, None] * Jt + P[DK.P_CQ_CHORD][:, None] * Jc
    dcl = P[DK.P_CL_LAM][:, None] * dlam + P[DK.P_CL_THETA][:, None] * Jt + P[DK.P_CL_CHORD][:, None] * Jc
    lam = out[BK.O_LAM]
    r = prep_rotor.r
    if settings.form == "small-angle":
        phi_lam = 1.0 / r
        w_lam = np.zeros_like(r)
        W = r
    else:
        W2 = lam**2 + r**2
        phi_lam = r / W2
        W = np.sqrt(W2)
        w_lam = lam / W
    dalpha = Jt - phi_lam[:, None] * dlam
    mach = out[BK.O_MACH]
    dmach = (w_lam * air.tip_speed / air.sound)[:, None] * dlam
    return RotorSensitivity(float(out[BK.O_DCT] @ dr), float(out[BK.O_DCQ] @ dr), dr @ dct, dr @ dcq,
                            out[BK.O_CL].copy(), dcl, out[BK.O_ALPHA].copy(), dalpha, mach.copy(), dmach, dlam)


def coaxial_sensitivities(prep: PreparedCoaxial, air: RotorAir, theta_u, chord_u, theta_l, chord_l, Jtu, Jcu, Jtl, Jcl,
                          settings: BEMTSettings, wake_contraction: float, guesses=None) -> CoaxialSensitivity:
    """Solve the coaxial at given per-station pitch and chord and return totals, station values and their derivatives.

    Derivatives of CT, CQ and the station cl, alpha, Mach of both rotors with respect to the design
    variables x whose Jacobians are Jt* = d theta/dx and Jc* = d chord/dx (module docstring: implicit
    function theorem on Eqs. 11-12, 15-19). Swirl, the lower-induced upper inflow and the "developed"
    lower inflow are refused (InputError).

    Parameters
    ----------
    prep : PreparedCoaxial
        The discretised coaxial.
    air : RotorAir
        Tip speed, density, viscosity, speed of sound and climb ratio of the operating point.
    theta_u : numpy.ndarray
        Upper-rotor pitch [rad] per station.
    chord_u : numpy.ndarray
        Upper-rotor chord [m] per station.
    theta_l : numpy.ndarray
        Lower-rotor pitch [rad] per station.
    chord_l : numpy.ndarray
        Lower-rotor chord [m] per station.
    Jtu : numpy.ndarray, shape (n_upper, P)
        d theta_u / dx.
    Jcu : numpy.ndarray, shape (n_upper, P)
        d chord_u / dx.
    Jtl : numpy.ndarray, shape (n_lower, P)
        d theta_l / dx.
    Jcl : numpy.ndarray, shape (n_lower, P)
        d chord_l / dx.
    settings : BEMTSettings
        BEMT settings (no swirl, isolated upper rotor, a prescribed-contraction lower inflow).
    wake_contraction : float
        r_c [-].
    guesses : tuple, optional
        Starting inflows (upper, lower) for the station solves (None: the solver's own).

    Returns
    -------
    CoaxialSensitivity
    """
    if settings.swirl:
        raise InputError("settings.swirl", settings.swirl, "false (the design gradients do not include swirl)")
    if getattr(settings, "upper_inflow", "isolated") != "isolated":
        raise InputError("settings.upper_inflow", settings.upper_inflow, "'isolated' for the design gradients")
    if settings.lower_inflow == "developed":
        raise InputError("settings.lower_inflow", settings.lower_inflow,
                         "a prescribed-contraction model for the design gradients ('streamtube', 'same-radius', "
                         "'disk-average')")
    pu = _with_chord(prep.upper, chord_u)
    pl = _with_chord(prep.lower, chord_l)
    pc = PreparedCoaxial(prep.coaxial, pu, pl)
    g_u, g_l = (None, None) if guesses is None else guesses
    lam_in_u = np.full(pu.r.size, air.climb_ratio)
    out_u = solve_stations(pu, air, np.ascontiguousarray(theta_u, dtype=float), lam_in_u, settings, g_u)
    lam_in_l, _vt, idx, w, inside, _src, _rc = lower_incoming_inflow(
        pc.with_wake_contraction(wake_contraction), out_u, air.climb_ratio, settings)
    lam_in_l = np.array(lam_in_l)
    out_l = solve_stations(pl, air, np.ascontiguousarray(theta_l, dtype=float), lam_in_l, settings, g_l)
    Pu = _partials(pu, air, theta_u, out_u, lam_in_u, settings)
    Pl = _partials(pl, air, theta_l, out_l, lam_in_l, settings)
    su = _rotor_sens(pu, air, out_u, Pu, Jtu, Jcu, np.zeros_like(Jtu), settings)
    Mw = interpolation_matrix(pc, idx, w, inside, wake_contraction, settings)
    sl = _rotor_sens(pl, air, out_l, Pl, Jtl, Jcl, Mw @ su.dlam, settings)
    ok = not (np.any(out_u[BK.O_STATE] == BK.STATE_NOT_CONVERGED) or np.any(out_l[BK.O_STATE] == BK.STATE_NOT_CONVERGED))
    return CoaxialSensitivity(su, sl, out_u, out_l, lam_in_l, bool(ok))


def _with_chord(prep_rotor, chord):
    chord = np.ascontiguousarray(chord, dtype=float)
    sigma = prep_rotor.n_blades * chord / (math.pi * prep_rotor.radius)
    return replace(prep_rotor, chord=chord, sigma=sigma)

