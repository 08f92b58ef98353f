"""Exact gradients of coaxial BEMT performance with respect to the blade pitch and chord.

At fixed pitch theta_j and chord c_j of every annulus, the BEMT solves R_j(lam_j; theta_j, c_j,
lam_in_j) = 0 on each annulus (Eqs. 11-12, 15-19, tip loss iterated). The lower rotor's incoming
inflow inside r_c is the upper slipstream, lam_in,l = lam_inf + W lam_iu / r_c^2 (Eq. 18, W the
interpolation of the streamtube mapping, THEORY.md). By the implicit function theorem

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
    """One rotor's totals, station values and their derivatives w.r.t. the P design variables."""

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
    upper: RotorSensitivity
    lower: RotorSensitivity
    out_upper: np.ndarray  # station rows (kernels.O_*) of the solution
    out_lower: np.ndarray
    lam_in_lower: np.ndarray
    converged: bool

    @property
    def CT(self) -> float:
        return self.upper.CT + self.lower.CT

    @property
    def CP(self) -> float:
        return self.upper.CQ + self.lower.CQ


def interpolation_matrix(prep: PreparedCoaxial, idx, w, inside, wake_contraction: float, settings: BEMTSettings):
    """W / r_c^2: d lam_in,lower / d lam_upper (n_lower x n_upper), for the lower-inflow model in use."""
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
    """Solve the coaxial at per-station pitch [rad] and chord [m] of both rotors and return totals,
    station cl / alpha / Mach and their derivatives w.r.t. the design variables whose Jacobians are
    Jt* = d theta/dx and Jc* = d chord/dx (n x P each)."""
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

