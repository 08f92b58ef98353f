"""Compiled kernels of the design module: inverse (ideal) design of one rotor's stations and the
exact per-station partial derivatives used by the optimiser's gradients.

Both are built on the BEMT's own station kernels (``coaxrotor.bemt.kernels``), so a designed
blade re-analysed by the BEMT reproduces its design loading to the station tolerance, and the
sensitivities differentiate exactly the equations the BEMT solves.

Inverse design of one annulus (paper, section "Optimum Hovering Coaxial Rotor"): find the pitch
theta such that the converged annulus (Eq. 15, or Eq. 18/19 with the incoming inflow lam_in and
the tip-loss iteration of Eqs. 9-10 converged) carries the target thrust gradient dCT/dr. The
paper does this "by means of a fixed-point iteration using Eq. 15"; here a safeguarded Newton
iteration on theta uses d(dCT/dr)/d theta from implicit differentiation of the annulus residual
(the kernel row O_DCT_DTHETA), with a bisection fallback. A
target beyond the section's maximum lift (stall) cannot be met: the station is flagged and left
at the pitch of the largest thrust found.

Station partials: the annulus residual R(lam; theta, chord, lam_in) = blade-element thrust -
momentum thrust (Eqs. 11-12 generalised) is an explicit function; its partial derivatives, and
those of the station outputs dCT/dr, dCQ/dr and cl, are taken here by central differences of that
explicit function (no iteration inside; truncation error O(h^2) ~ 1e-12 relative). They include
the Mach- and Reynolds-number dependence of the section coefficients on the local velocity
W(lam) and on the chord, which the solver's analytic rows leave out. The implicit function theorem
then gives d lam = -(R_theta d theta + R_c d c + R_lamin d lam_in) / R_lam exactly.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..bemt import kernels as K

# design flags per station
DESIGN_OK = 0
DESIGN_STALL = 1  # target thrust gradient above what the section can give (stall)
DESIGN_NOT_CONVERGED = 2

# partial-derivative rows (see station_partials)
P_R_LAM = 0
P_R_THETA = 1
P_R_CHORD = 2
P_R_LAMIN = 3
P_CT_LAM = 4
P_CT_THETA = 5
P_CT_CHORD = 6
P_CQ_LAM = 7
P_CQ_THETA = 8
P_CQ_CHORD = 9
P_CL_LAM = 10
P_CL_THETA = 11
P_CL_CHORD = 12
N_PARTIALS = 13

# pitch search range [rad]: the general form needs |theta| < pi/2 to make sense; the small-angle
# form is linear in the angles (phi = lam/r), so the hyperbolic pitch may grow without bound at
# the root of a blade without cut-out and the range is wide
THETA_RANGE_GENERAL = (-1.2, 1.5)
THETA_RANGE_SMALL_ANGLE = (-20.0, 60.0)
# the design keeps the angle of attack on the principal branch |alpha| <= pi/2 (the section models
# fold alpha into [-pi, pi), which would otherwise admit spurious solutions 2 pi apart)
ALPHA_LIMIT = 0.5 * math.pi


@njit(cache=True)
def _station(r, sigma, theta, lam_in, chord, n_blades, r_root, tip_loss, root_loss, form, swirl,
             kind, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter, out, j):
    """One annulus solved by the BEMT's ``solve_station`` (Eq. 15, or Eqs. 18-19; no incoming swirl,
    HT_BUHL) into column ``j`` of ``out``; returns (dCT/dr, d(dCT/dr)/d theta). Helper of
    :func:`design_stations`.
    """
    K.solve_station(r, sigma, theta, lam_in, 0.0, chord, n_blades, r_root, tip_loss, root_loss, form, swirl,
                    K.HT_BUHL, kind, params, blob, tip_speed, density, viscosity, sound, lam_guess, tol, max_iter,
                    out, j)
    return out[K.O_DCT, j], out[K.O_DCT_DTHETA, j]


@njit(cache=True)
def design_stations(r, sigma, target, lam_in, chord, n_blades, r_root, tip_loss, root_loss, form, swirl,
                    kinds, params, blob, tip_speed, density, viscosity, sound, theta_guess, tol, station_tol,
                    max_iter, out, theta_out, flags, iters):
    """Pitch theta_j at every station such that the annulus carries ``target[j]`` = dCT/dr.

    Inverse design of the paper's "Optimum Hovering Coaxial Rotor" section: the converged annulus of
    Eq. 15 (Eqs. 18-19 with ``lam_in``; tip loss of Eqs. 9-10 converged) is brought to the target
    thrust gradient by a safeguarded Newton iteration on theta (see the module docstring). Writes
    the converged station rows (O_*) of the designed pitch into ``out``, the pitch into
    ``theta_out``, a DESIGN_* flag and the number of Newton steps per station.

    Parameters
    ----------
    r, sigma, chord : numpy.ndarray
        Per station: r/R [-], local solidity [-] and chord [m].
    target : numpy.ndarray
        Target thrust gradient dCT/dr per station [-].
    lam_in : numpy.ndarray
        Axial velocity arriving at each annulus, Omega R units [-].
    n_blades, r_root : float
        Number of blades and root cutout r_0/R [-] (loss factors, Eq. 10).
    tip_loss, root_loss, form : int
        LOSS_* of :mod:`coaxrotor.bemt.kernels`, FORM_SMALL_ANGLE or FORM_GENERAL.
    swirl : int
        Swirl on (1) or off (0), general form.
    kinds, params : numpy.ndarray
        Per station: the packed section's kind and parameter row.
    blob : numpy.ndarray
        The section tables (``coaxrotor.airfoils.base``).
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].
    theta_guess : numpy.ndarray
        Starting pitch per station [rad] (clipped to THETA_RANGE_*).
    tol : float
        Relative tolerance on dCT/dr (relative to the target).
    station_tol, max_iter : float, int
        Tolerance and iteration limit of each BEMT station solve.
    out : numpy.ndarray
        (N_OUT, n) station rows, written in place.
    theta_out : numpy.ndarray
        Output: the designed pitch per station [rad].
    flags : numpy.ndarray
        Output: DESIGN_OK, DESIGN_STALL (target above the section's maximum: left at the pitch of
        the largest thrust found) or DESIGN_NOT_CONVERGED per station.
    iters : numpy.ndarray
        Output: Newton steps taken per station.
    """
    n = r.size
    if form == K.FORM_SMALL_ANGLE:
        THETA_MIN, THETA_MAX = THETA_RANGE_SMALL_ANGLE
    else:
        THETA_MIN, THETA_MAX = THETA_RANGE_GENERAL
    for j in range(n):
        T = target[j]
        scale = max(abs(T), 1e-3 * 0.5 * sigma[j] * r[j] * r[j], 1e-14)
        th = min(max(theta_guess[j], THETA_MIN), THETA_MAX)
        lo = THETA_MIN
        hi = THETA_MAX
        have_hi = False
        best_th = th
        best_g = -1e300
        lam_g = K.NO_GUESS
        flags[j] = DESIGN_NOT_CONVERGED
        k = 0
        for k in range(1, 81):
            dct, d = _station(r[j], sigma[j], th, lam_in[j], chord[j], n_blades, r_root, tip_loss, root_loss, form,
                              swirl, kinds[j], params[j], blob, tip_speed, density, viscosity, sound, lam_g,
                              station_tol, max_iter, out, j)
            a = out[K.O_ALPHA, j]
            if a > ALPHA_LIMIT or a < -ALPHA_LIMIT:
                # off the principal branch of the section's angle of attack: shrink the interval
                if a > ALPHA_LIMIT:
                    hi = min(hi, th)
                else:
                    lo = max(lo, th)
                if hi - lo < 1e-15:
                    break
                th = 0.5 * (lo + hi)
                continue
            if out[K.O_STATE, j] != K.STATE_BRAKE and out[K.O_STATE, j] != K.STATE_NOT_CONVERGED:
                lam_g = out[K.O_LAM, j]
            g = dct - T
            if dct > best_g:
                best_g = dct
                best_th = th
            if abs(g) <= tol * scale:
                flags[j] = DESIGN_OK
                break
            if g < 0.0:
                lo = max(lo, th)
            else:
                hi = min(hi, th)
                have_hi = True
            if hi - lo < 1e-15:
                break
            if d > 0.0:
                step = -g / d
                if step > 0.15:
                    step = 0.15
                elif step < -0.15:
                    step = -0.15
                tn = th + step
            else:
                tn = th + 0.05 if not have_hi else 0.5 * (lo + hi)
            if not (tn > lo and tn < hi):
                if have_hi or hi < THETA_MAX:
                    tn = 0.5 * (lo + hi)
                else:
                    tn = min(th + 0.1, 0.5 * (th + THETA_MAX))
            th = tn
        iters[j] = k
        if flags[j] != DESIGN_OK:
            # no pitch reaches the target: the largest thrust found (stall) or a failure
            if not have_hi:
                flags[j] = DESIGN_STALL
            th = best_th
            _station(r[j], sigma[j], th, lam_in[j], chord[j], n_blades, r_root, tip_loss, root_loss, form,
                     swirl, kinds[j], params[j], blob, tip_speed, density, viscosity, sound, K.NO_GUESS,
                     station_tol, max_iter, out, j)
        theta_out[j] = th


@njit(cache=True)
def uniform_inflow_loading(r, lam_in, k, sigma, chord, n_blades, r_root, tip_loss, root_loss, form,
                           kinds, params, blob, tip_speed, density, viscosity, sound, lam_out, F_out):
    """Inflow and tip-loss factor of the loading dCT/dr = F k r (uniform disk loading reduced by the tip loss).

    The momentum balance (Eq. 11 generalised) 4 F lam (lam - lam_in) r = F k r gives
    lam = lam_in/2 + sqrt(lam_in^2/4 + k/4) independently of F, and F (Eqs. 9-10) at that inflow
    comes from the BEMT's own ``station_residual``, so exactly the F the analysis will use.

    Parameters
    ----------
    r : numpy.ndarray
        Stations r/R [-].
    lam_in : numpy.ndarray
        Axial velocity arriving at each annulus, Omega R units [-].
    k : float
        Loading constant: dCT/dr = F k r [-].
    sigma, chord : numpy.ndarray
        Local solidity [-] and chord [m] per station.
    n_blades, r_root : float
        Number of blades and root cutout r_0/R [-] (loss factors, Eq. 10).
    tip_loss, root_loss, form : int
        LOSS_* of :mod:`coaxrotor.bemt.kernels`, FORM_SMALL_ANGLE or FORM_GENERAL.
    kinds, params : numpy.ndarray
        Per station: the packed section's kind and parameter row.
    blob : numpy.ndarray
        The section tables (``coaxrotor.airfoils.base``).
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].
    lam_out : numpy.ndarray
        Output: the inflow ratio lam per station [-].
    F_out : numpy.ndarray
        Output: the loss factor F per station [-].
    """
    for j in range(r.size):
        rj = r[j]
        lam = 0.5 * lam_in[j] + math.sqrt(0.25 * lam_in[j] * lam_in[j] + 0.25 * k)
        k_tip = 0.5 * n_blades * (1.0 - rj) / rj if tip_loss != K.LOSS_NONE else 1e300
        k_root = 0.0
        if root_loss != K.LOSS_NONE and r_root > 0.0:
            k_root = 0.5 * n_blades * (rj - r_root) / r_root
        res = K.station_residual(lam, rj, sigma[j], 0.0, lam_in[j], chord[j], k_tip, k_root, form, tip_loss,
                                 root_loss, kinds[j], params[j], blob, tip_speed, density, viscosity, sound,
                                 bool(False), K.NO_BRACKET, K.NO_BLEND)
        lam_out[j] = lam
        F_out[j] = res[4]


@njit(cache=True)
def _eqs(lam, theta, chord, lam_in, r, n_blades_over_pi_radius, k_tip, k_root, form,
         kind, params, blob, tip_speed, density, viscosity, sound, tip_loss, root_loss):
    """(R, dCT/dr, dCQ/dr, cl) of one annulus as explicit functions of (lam, theta, chord, lam_in):
    Eqs. 11-12 through the BEMT's ``station_residual``, dCQ/dr as in Eqs. 16-17. Helper of
    :func:`station_partials`.
    """
    sigma = chord * n_blades_over_pi_radius
    res = K.station_residual(lam, r, sigma, theta, lam_in, chord, k_tip, k_root, form, tip_loss, root_loss,
                             kind, params, blob, tip_speed, density, viscosity, sound, bool(False), K.NO_BRACKET,
                             K.NO_BLEND)
    R = res[0]
    be = res[3]
    phi = res[6]
    cl = res[8]
    cd = res[9]
    W2 = res[12]
    if form == K.FORM_SMALL_ANGLE:
        dcq = lam * be + 0.5 * sigma * cd * r * r * r
    else:
        dcq = 0.5 * sigma * W2 * (cl * math.sin(phi) + cd * math.cos(phi)) * r
    return R, be, dcq, cl


@njit(cache=True)
def station_partials(r, chord, theta, lam, lam_in, state, n_blades, radius, r_root, tip_loss, root_loss, form,
                     kinds, params, blob, tip_speed, density, viscosity, sound, outp):
    """Partial derivatives (rows P_*) of the annulus residual and outputs at converged stations.

    Central differences of the explicit annulus equations (Eqs. 11-12, dCQ/dr as in Eqs. 16-17; see
    ``_eqs``) in (lam, theta, chord, lam_in); brake-state stations (where the BEMT holds
    lam = lam_in/2, not a root) get R_lam = 1, R_lamin = -1/2 so that the implicit rule
    d lam = -R_x dx / R_lam reproduces d lam = d lam_in / 2 there.

    Parameters
    ----------
    r, chord, theta : numpy.ndarray
        Per station: r/R [-], chord [m] and pitch [rad].
    lam, lam_in : numpy.ndarray
        Converged inflow ratio and incoming axial velocity per station, Omega R units [-].
    state : numpy.ndarray
        The BEMT's STATE_* per station.
    n_blades : float
        Number of blades.
    radius : float
        Rotor radius R [m] (solidity sigma = n_blades chord / (pi R)).
    r_root : float
        Root cutout r_0/R [-].
    tip_loss, root_loss, form : int
        LOSS_* of :mod:`coaxrotor.bemt.kernels`, FORM_SMALL_ANGLE or FORM_GENERAL.
    kinds, params : numpy.ndarray
        Per station: the packed section's kind and parameter row.
    blob : numpy.ndarray
        The section tables (``coaxrotor.airfoils.base``).
    tip_speed, density, viscosity, sound : float
        Omega R [m/s], air density [kg/m^3], dynamic viscosity [Pa s], speed of sound [m/s].
    outp : numpy.ndarray
        (N_PARTIALS, n) partial derivatives, written in place.
    """
    nb_pr = n_blades / (math.pi * radius)
    for j in range(r.size):
        rj = r[j]
        k_tip = 0.5 * n_blades * (1.0 - rj) / rj if tip_loss != K.LOSS_NONE else 1e300
        k_root = 0.0
        if root_loss != K.LOSS_NONE and r_root > 0.0:
            k_root = 0.5 * n_blades * (rj - r_root) / r_root
        x = np.array([lam[j], theta[j], chord[j], lam_in[j]])
        hs = np.array([1e-6 * max(abs(lam[j]), 1e-2), 1e-6, 1e-6 * chord[j], 1e-6 * max(abs(lam_in[j]), 1e-2)])
        d = np.zeros((4, 4))  # d[k, q]: derivative of output q (R, ct, cq, cl) w.r.t. x[k]
        for kx in range(4):
            xp = x.copy()
            xm = x.copy()
            xp[kx] += hs[kx]
            xm[kx] -= hs[kx]
            fp = _eqs(xp[0], xp[1], xp[2], xp[3], rj, nb_pr, k_tip, k_root, form, kinds[j], params[j], blob,
                      tip_speed, density, viscosity, sound, tip_loss, root_loss)
            fm = _eqs(xm[0], xm[1], xm[2], xm[3], rj, nb_pr, k_tip, k_root, form, kinds[j], params[j], blob,
                      tip_speed, density, viscosity, sound, tip_loss, root_loss)
            for q in range(4):
                d[kx, q] = (fp[q] - fm[q]) / (2.0 * hs[kx])
        if state[j] == K.STATE_BRAKE:
            outp[P_R_LAM, j] = 1.0
            outp[P_R_THETA, j] = 0.0
            outp[P_R_CHORD, j] = 0.0
            outp[P_R_LAMIN, j] = -0.5
        else:
            outp[P_R_LAM, j] = d[0, 0]
            outp[P_R_THETA, j] = d[1, 0]
            outp[P_R_CHORD, j] = d[2, 0]
            outp[P_R_LAMIN, j] = d[3, 0]
        outp[P_CT_LAM, j] = d[0, 1]
        outp[P_CT_THETA, j] = d[1, 1]
        outp[P_CT_CHORD, j] = d[2, 1]
        outp[P_CQ_LAM, j] = d[0, 2]
        outp[P_CQ_THETA, j] = d[1, 2]
        outp[P_CQ_CHORD, j] = d[2, 2]
        outp[P_CL_LAM, j] = d[0, 3]
        outp[P_CL_THETA, j] = d[1, 3]
        outp[P_CL_CHORD, j] = d[2, 3]
