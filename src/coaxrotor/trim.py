"""Trims of the BEMT: single rotor to a thrust, coaxial at equal thrust or at torque balance.

The paper trims with a Newton-Raphson iteration on the collectives to 0.05% (section "Optimum
Hovering Coaxial Rotor"). Here Newton's method uses the exact Jacobian of the discretised BEMT,
obtained by implicit differentiation of each annulus' residual R(lambda, theta, lambda_in) = 0
(d lambda/d theta = -R_theta / R_lambda) and the chain rule through the upper slipstream into the
lower rotor; it converges to relative residuals of 1e-10 (the requirement is 1e-8). When Newton
fails (stall flattens the lift curve, a step leaves the collective range), a bracketing method
(Brent) on nested one-dimensional problems takes over. A trim that cannot be met returns a result
with ``converged = False`` and the reason; it never raises for a physical impossibility.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import InputError, choice, finite_float, in_range
from .bemt import kernels as K
from .controls import RELATIVE_TOLERANCE, ControlResiduals, bracketed_root, find_brackets, solve_newton, solve_scalar
from .bemt.solver import (
    BEMTSettings,
    PreparedCoaxial,
    PreparedRotor,
    RotorAir,
    rotor_result,
    solve_stations,
    coaxial_stations,
    with_energy_check,
    prepare_coaxial,
    prepare_rotor,
)
from .results import CoaxialResult, RotorResult, TrimInfo

TRIM_MODES = ("torque-balance", "equal-thrust")
COLD_FINISH = 1e-4  # scaled residual below which the next Newton evaluation starts its stations cold


@dataclass(frozen=True)
class CollectiveRange:
    """Collective pitch limits searched by the trims (default -10 .. 40 deg).

    Parameters
    ----------
    low : float, optional
        Lowest collective theta_0 [rad] (default -10 deg), in (-pi/2, pi/2).
    high : float, optional
        Highest collective theta_0 [rad] (default 40 deg), above ``low``.
    """

    low: float = math.radians(-10.0)
    high: float = math.radians(40.0)

    def __post_init__(self):
        in_range("collective_range.low", self.low, -math.pi / 2, math.pi / 2)
        in_range("collective_range.high", self.high, -math.pi / 2, math.pi / 2)
        if not self.high > self.low:
            raise InputError("collective_range.high", self.high, f"a value above low = {self.low}")


# ---------------------------------------------------------------------------------------------
# rotor evaluation with derivatives
class RotorEvaluator:
    """Runs one rotor's stations and integrates totals and their collective derivatives.

    The stations are the BEMT annuli (Eq. 13 per annulus, Eq. 15 the cold start); the totals are
    integrated station by station as Eqs. 16-17, CT = sum dCT/dr dr and CQ = sum dCQ/dr dr, the
    derivatives total ones through implicit differentiation (docs/theory.md, "Trims"). Coefficients
    are on the rotor's own disk area and tip speed.

    Parameters
    ----------
    prep : PreparedRotor
        The rotor's stations and sections (:func:`~coaxrotor.bemt.solver.prepare_rotor`).
    air : RotorAir
        Tip speed, air and climb ratio of this rotor (for a lower rotor, :meth:`RotorAir.for_lower`).
    settings : BEMTSettings
        Solver options.
    """

    def __init__(self, prep: PreparedRotor, air: RotorAir, settings: BEMTSettings):
        self.prep = prep
        self.air = air
        self.settings = settings
        self.cold = False  # True: every evaluation starts its stations cold, exactly as solve_rotor does
        self.out = None
        self.lam_in = None

    def run(self, collective: float, lam_in: np.ndarray, cold: bool = False):
        """Totals at a collective; ``cold`` (or ``self.cold``) starts the stations from Eq. 15 as a
        fixed-collective solve does, otherwise from the previous evaluation's inflow (faster, but
        where an annulus has several roots the answer can depend on the path).

        Parameters
        ----------
        collective : float
            Collective theta_0 [rad], added to the twist.
        lam_in : numpy.ndarray
            Axial inflow ratio arriving at each station, lambda_in [-] (Omega R units).
        cold : bool, optional
            Start the stations cold (default False: from the previous evaluation, predicted to first
            order, ``kernels.predicted_inflow``).

        Returns
        -------
        tuple of float
            (CT, CQ, dCT/dtheta_0, dCQ/dtheta_0) [-, -, 1/rad, 1/rad], as :meth:`adopt`.
        """
        theta = collective + self.prep.twist
        guess = None
        if not (cold or self.cold) and self.out is not None:
            # the first-order prediction from the last evaluation (as the coaxial passes start)
            guess = K.predicted_inflow(self.out, self.lam_in, float(collective - self.collective),
                                       np.ascontiguousarray(lam_in, dtype=np.float64), self.prep.zeros, False)
        out = solve_stations(self.prep, self.air, theta, lam_in, self.settings, guess)
        return self.adopt(collective, lam_in, out, K.rotor_totals_with_derivatives(out, self.prep.dr))

    def adopt(self, collective, lam_in, out, totals):
        """Adopt a station solution as the evaluator's current state (the next warm start), with its
        totals integrated (``kernels.rotor_totals_with_derivatives``; a coaxial pass returns them).

        Parameters
        ----------
        collective : float
            Collective theta_0 [rad] of that solution.
        lam_in : numpy.ndarray
            Axial inflow ratio arriving at each station [-].
        out : numpy.ndarray
            The station rows.
        totals : tuple
            ``kernels.rotor_totals_with_derivatives(out, dr)``.

        Returns
        -------
        tuple of float
            CT, CQ [-] and their total derivatives with respect to the collective [1/rad].
        """
        self.out, self.lam_in, self.collective = out, lam_in, collective
        CT, CQ, dCT, dCQ, self.n_not_converged = totals
        return CT, CQ, dCT, dCQ

    def stations_ok(self) -> bool:
        """Returns True where every station of the last evaluation converged."""
        return self.n_not_converged == 0

    def result(self, **kw) -> RotorResult:
        """Returns the :class:`~coaxrotor.results.RotorResult` of the last evaluation (``kw``: the
        keywords of :func:`~coaxrotor.bemt.solver.rotor_result`, e.g. ``trim``, ``converged``)."""
        return rotor_result(self.prep, self.air, self.collective, self.out, **kw)


class CoaxialEvaluator:
    """Coupled evaluation of both rotors with totals and collective derivatives.

    The derivatives are exact for the paper's one-way coupling. With ``upper_inflow=
    "lower-induced"`` the rotor-rotor fixed point is differentiated too (:func:`_mutual_terms`,
    axial and swirl parts; checked against central differences in ``tests/unit/test_trim.py``).

    Totals and derivatives are on the upper rotor's basis: where the lower rotor turns at
    s = ``air.lower_speed_ratio`` times the upper's, its thrust and torque coefficients (its own
    tip speed) are multiplied by s^2, so that CTu + CTl is the system thrust and CQu - CQl the
    torque imbalance in one unit.

    Parameters
    ----------
    prep : PreparedCoaxial
        Both rotors' stations (:func:`~coaxrotor.bemt.solver.prepare_coaxial`).
    air : RotorAir
        The upper rotor's tip speed, air and climb ratio (the lower rotor's follows with
        :meth:`RotorAir.for_lower`).
    settings : BEMTSettings
        Solver options.
    """

    def __init__(self, prep: PreparedCoaxial, air: RotorAir, settings: BEMTSettings):
        self.prep = prep
        self.air = air
        self.settings = settings
        self.rc = prep.coaxial.wake_contraction
        self.upper = RotorEvaluator(prep.upper, air, settings)
        self.lower = RotorEvaluator(prep.lower, air.for_lower(), settings)
        self.speed_ratio = air.lower_speed_ratio
        self.mutual = settings.upper_inflow == "lower-induced"
        self.coupling_residual = 0.0
        self.cold = False  # True: every evaluation as solve_coaxial (see run)
        self._last = None  # (stations, cu, cl) of the last evaluation, the next one's warm start
        self.final_cold = False  # the last Newton evaluation was cold (it is then the solve at its point)

    def run(self, cu, cl, cold: bool = False):
        """Totals (CTu, CQu, CTl, CQl) and derivative blocks w.r.t. (cu, cl). ``cold`` (or
        ``self.cold``): both rotors' stations started as :func:`solve_coaxial` starts them, so the
        evaluation is a function of (cu, cl) alone and equals the fixed-collective solve.

        Parameters
        ----------
        cu : float
            Upper-rotor collective [rad].
        cl : float
            Lower-rotor collective [rad].
        cold : bool, optional
            Start the stations cold (default False: from the previous evaluation's inflow).

        Returns
        -------
        tuple
            ``(CTu, CQu, CTl, CQl)`` [-] on the upper rotor's basis, and the derivatives
            ``(dCTu/dcu, dCQu/dcu, dCTl/dcu, dCQl/dcu, dCTl/dcl, dCQl/dcl, dCTu/dcl, dCQu/dcl)``
            [1/rad] (the lower rotor's on the upper's basis too; dCTu/dcl = dCQu/dcl = 0 in the
            one-way coupling).
        """
        previous = None if (cold or self.cold or self._last is None) else self._last
        cs = coaxial_stations(self.prep, self.air, cu, cl, self.settings, previous)
        self._last = (cs, cu, cl)
        self.coupling_residual = cs.coupling_residual
        self.rc = cs.wake_contraction
        tu, tl, (dCTl_u, dCQl_u) = cs.totals
        CTu, CQu, dCTu, dCQu = self.upper.adopt(cu, cs.lam_in_u, cs.out_u, tu)
        CTl, CQl, dCTl_l, dCQl_l = self.lower.adopt(cl, cs.lam_in_l, cs.out_l, tl)
        s = self.speed_ratio
        if s != 1.0:  # the lower rotor's own coefficients on the upper's basis (the chain rule through
            # its incoming velocities, which are 1/s of the upper's units, brings one 1/s)
            s2 = s * s
            CTl, CQl, dCTl_l, dCQl_l = CTl * s2, CQl * s2, dCTl_l * s2, dCQl_l * s2
            dCTl_u, dCQl_u = dCTl_u * s, dCQl_u * s
        dCTu_l = dCQu_l = 0.0
        if self.mutual:
            codes = self.settings._codes
            m = _mutual_terms(self.prep, cs, s, codes[4], codes[6])
            dCTu, dCQu, dCTl_u, dCQl_u = dCTu + m[0], dCQu + m[1], dCTl_u + m[2], dCQl_u + m[3]
            dCTl_l, dCQl_l, dCTu_l, dCQu_l = dCTl_l + m[6], dCQl_l + m[7], m[4], m[5]
        return (CTu, CQu, CTl, CQl), (dCTu, dCQu, dCTl_u, dCQl_u, dCTl_l, dCQl_l, dCTu_l, dCQu_l)

    def stations_ok(self):
        """Returns True where every station of both rotors converged and so did the rotor-rotor coupling."""
        return self.upper.stations_ok() and self.lower.stations_ok() and self.coupling_residual <= 1e-10

    def result(self, trim: TrimInfo, converged: bool, message: str) -> CoaxialResult:
        """The :class:`~coaxrotor.results.CoaxialResult` of the last evaluation.

        Parameters
        ----------
        trim : TrimInfo
            How the trim ended (stored on both rotors and the system).
        converged : bool
            Whether the trim met its tolerance (stations, coupling and the energy check can still
            turn it False).
        message : str
            The trim's message (extended with the stations', the coupling's and the energy check's).

        Returns
        -------
        CoaxialResult
            Both rotors, each on its own tip speed; the system on the upper rotor's.
        """
        up = self.upper.result(trim=trim)
        lo = self.lower.result(trim=trim)
        ok = converged and up.converged and lo.converged
        if converged and not ok:
            message = f"trim met but stations did not converge: upper: {up.message}; lower: {lo.message}"
        if self.coupling_residual > 1e-10:
            ok = False
            message += f"; rotor-rotor coupling not converged (residual {self.coupling_residual:.2e})"
        message, ok = with_energy_check(up, lo, message, ok)
        return CoaxialResult.of(up, lo, float(self.rc), self.settings.lower_inflow, bool(ok), message,
                                int(trim.n_iterations), float(trim.residual), trim)


def _slipstream_matrix(prep: PreparedCoaxial, chain, wake_contraction: float, variant: int) -> np.ndarray:
    """M, (n lower, n upper): the change of the axial inflow arriving at the lower stations per
    change of the upper rotor's induced inflow, both in the upper rotor's units, as
    ``kernels.lower_incoming`` maps it (Eqs. 18-19; the developed slipstream's contraction held)."""
    pu = prep.upper
    nu, nl = pu.r.size, prep.lower.r.size
    idx, w, inside = chain
    M = np.zeros((nl, nu))
    j = np.flatnonzero(inside)
    if variant == K.SLIP_DISK_AVERAGE:
        M[j, :] = 2.0 * pu.r * pu.dr / wake_contraction**2
        return M
    fac = K.development_factor(prep.coaxial.separation / prep.coaxial.radius) if variant == K.SLIP_DEVELOPED \
        else 1.0 / wake_contraction**2
    k = idx[j]
    np.add.at(M, (j, k), (1.0 - w[j]) * fac)
    np.add.at(M, (j, np.minimum(k + 1, nu - 1)), w[j] * fac)
    return M


def _swirl_matrix(prep: PreparedCoaxial, chain, variant: int) -> np.ndarray:
    """Mv, (n lower, n upper): the change of the tangential velocity arriving at the lower stations
    per change of the upper rotor's swirl u_t at the disk, upper rotor's units: vt_in = 2 u_t(r_u)
    r_u / r_l along each streamtube (``kernels.lower_incoming``, as ``lower_wrt_upper_collective``
    differentiates it)."""
    pu, pl = prep.upper, prep.lower
    nu, nl = pu.r.size, pl.r.size
    idx, w, inside = chain
    Mv = np.zeros((nl, nu))
    j = np.flatnonzero(inside)
    k = idx[j]
    k1 = np.minimum(k + 1, nu - 1)
    ru = pl.r[j] if variant == K.SLIP_SAME_RADIUS else pu.r[k] * (1.0 - w[j]) + pu.r[k1] * w[j]
    fac = 2.0 * ru / pl.r[j]
    np.add.at(Mv, (j, k), (1.0 - w[j]) * fac)
    np.add.at(Mv, (j, k1), w[j] * fac)
    return Mv


def _mutual_terms(prep: PreparedCoaxial, cs, speed_ratio: float, variant: int, carry_swirl: bool):
    """The mutual coupling's share of the coaxial trim Jacobian (``upper_inflow="lower-induced"``).

    The upper rotor's incoming inflow is the fixed point x = lambda_inf + s G lambda_i,l(x, theta_u,
    theta_l) (G: ``PreparedCoaxial.lower_to_upper``, lambda_i,l the lower rotor's induced inflow in
    its own units, s the speed ratio). Differentiated: (I - A) dx = G D_l M Th_u dtheta_u +
    s G Th_l dtheta_l with A = G D_l M D_u, D_u = diag(dlam_u/dlam_in - 1),
    D_l = diag(dlam_l/dlam_in - 1), M the slipstream map (:func:`_slipstream_matrix`) and Th the
    stations' dlam/dtheta (all from the implicit-differentiation rows of the final pass). With the
    upper swirl carried (``carry_swirl``) the lower rotor meets vt_in = (1/s) Mv u_t,u
    (:func:`_swirl_matrix`), so A gains G V_l Mv U_u and the upper collective's right-hand side
    G V_l Mv dut_u/dtheta (V_l = diag(dlam_l/dvt), U_u = diag(du_t,u/dlam_in)). The totals then
    move with dx: the upper rotor directly, the lower through its slipstream, (1/s) M D_u dx and
    (1/s) Mv U_u dx.

    Returns
    -------
    tuple of float
        Added to (dCTu/dcu, dCQu/dcu, dCTl/dcu, dCQl/dcu) and (dCTu/dcl, dCQu/dcl, dCTl/dcl,
        dCQl/dcl), on the upper rotor's basis [1/rad].
    """
    pu, pl = prep.upper, prep.lower
    ou, ol = cs.out_u, cs.out_l
    s = speed_ratio
    G = prep.lower_to_upper()
    M = _slipstream_matrix(prep, cs.chain, cs.wake_contraction, variant)
    du = ou[K.O_DLAM_DLAMIN] - 1.0
    dl = ol[K.O_DLAM_DLAMIN] - 1.0
    GDlM = G @ (dl[:, None] * M)
    a = np.eye(pu.r.size) - GDlM * du[None, :]
    rhs_u = GDlM @ ou[K.O_DLAM_DTHETA]
    if carry_swirl:
        Mv = _swirl_matrix(prep, cs.chain, variant)
        uu = ou[K.O_DUT_DLAMIN]
        GVlMv = G @ (ol[K.O_DLAM_DVT][:, None] * Mv)
        a -= GVlMv * uu[None, :]
        rhs_u = rhs_u + GVlMv @ ou[K.O_DUT_DTHETA]
    rhs = np.column_stack([rhs_u, s * (G @ ol[K.O_DLAM_DTHETA])])
    try:
        dx = np.linalg.solve(a, rhs)  # (n upper, 2): dx/dtheta_u, dx/dtheta_l
    except np.linalg.LinAlgError:
        return (0.0,) * 8
    wu, wl = pu.dr, pl.dr
    # the lower rotor's incoming inflow (its units) moves by (1/s) M D_u dx; its coefficients are
    # taken to the upper's basis by s^2 (as CoaxialEvaluator.run does): s M D_u dx overall
    dlin = s * (M @ (du[:, None] * dx))
    dvt = s * (Mv @ (uu[:, None] * dx)) if carry_swirl else np.zeros_like(dlin)
    out = []
    for c in (0, 1):
        out += [float(np.sum(ou[K.O_DCT_DLAMIN] * dx[:, c] * wu)), float(np.sum(ou[K.O_DCQ_DLAMIN] * dx[:, c] * wu)),
                float(np.sum((ol[K.O_DCT_DLAMIN] * dlin[:, c] + ol[K.O_DCT_DVT] * dvt[:, c]) * wl)),
                float(np.sum((ol[K.O_DCQ_DLAMIN] * dlin[:, c] + ol[K.O_DCQ_DVT] * dvt[:, c]) * wl))]
    # (dCTu, dCQu, dCTl, dCQl)/dcu, then /dcl reordered as (dCTu, dCQu)/dcl, (dCTl, dCQl)/dcl
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7]


def _initial_collective(prep: PreparedRotor, CT: float, climb_ratio: float, inflow_factor: float = 1.0) -> float:
    """Momentum/blade-element estimate: CT = sigma a/2 (theta_75/3 - lambda/2) for uniform inflow."""
    sigma = max(prep.solidity, 1e-6)
    lam = 0.5 * climb_ratio + math.sqrt(0.25 * climb_ratio**2 + max(CT, 0.0) / 2.0)
    lam *= inflow_factor
    theta75 = 6.0 * CT / (sigma * 2.0 * math.pi) + 1.5 * lam
    twist75 = prep.__dict__.get("_twist75")
    if twist75 is None:
        twist75 = float(np.interp(0.75, prep.r, prep.twist))
        object.__setattr__(prep, "_twist75", twist75)
    return theta75 - twist75


def _trim_1d(evaluate, target: float, x0: float, bounds: CollectiveRange, scale: float):
    """Drive evaluate(x) -> (value, derivative) to target through the trim driver (Newton, then a
    scan and Brent). Returns (x, ok, n_iterations, rel_residual, method, message)."""
    sol = solve_scalar(lambda x: _shifted(evaluate(x), target), x0, bounds.low, bounds.high, scale=scale,
                       increasing=True, max_step=0.1)
    x = sol.x[0]
    if sol.converged or not sol.samples:
        return x, sol.converged, sol.n_evaluations, sol.residual, sol.method, sol.message
    xs, vals = (np.asarray(v) for v in sol.samples)
    k = int(np.nanargmax(vals))
    if np.nanmax(vals) < 0.0:
        msg = (f"stall: the largest value reachable in the collective range is {vals[k] + target:.6g} "
               f"(at {math.degrees(xs[k]):.2f} deg) below the target {target:.6g}")
        return xs[k], False, sol.n_evaluations, abs(vals[k]) / scale, sol.method, msg
    return x, False, sol.n_evaluations, sol.residual, sol.method, f"no collective in the range gives the target {target:.6g}"


def _shifted(value_and_slope, target):
    v, d = value_and_slope
    return v - target, d


# ---------------------------------------------------------------------------------------------
TRIM_LIMIT = 1e-8  # the largest relative trim residual accepted as converged (the bracketing's limit)


def trim_rotor(rotor, operating, target_CT: float, settings: BEMTSettings = BEMTSettings(),
               collective_range: CollectiveRange = CollectiveRange()) -> RotorResult:
    """Isolated rotor trimmed to a thrust coefficient by its collective.

    The result is the fixed-collective solve at the trimmed collective (:func:`solve_rotor`,
    stations started cold) and its residual is that solve's: Newton runs warm-started, and where
    the cold solve at its answer misses the tolerance (an annulus with several roots, the warm
    path on another one) the trim is repeated with cold evaluations. Newton uses the exact
    derivative dCT/dtheta_0 (docs/theory.md, "Trims"); a scan and Brent's method take over where it
    fails. A converged trim's residual is at most ``TRIM_LIMIT`` (1e-8).

    Parameters
    ----------
    rotor : Rotor or PreparedRotor
        The rotor (:class:`~coaxrotor.geometry.Rotor`).
    operating : OperatingPoint
        Rotor speed, climb speed and air.
    target_CT : float
        Thrust coefficient to meet, CT = T / (rho A (Omega R)^2) [-].
    settings : BEMTSettings, optional
        Solver options (default: the paper's).
    collective_range : CollectiveRange, optional
        Collectives searched [rad] (default -10 .. 40 deg).

    Returns
    -------
    RotorResult
        The solve at the trimmed collective, with ``trim`` (a :class:`~coaxrotor.results.TrimInfo`,
        mode "thrust") and ``converged`` False with the reason ("stall: ...") where the thrust
        cannot be met.
    """
    target = finite_float("target_CT", target_CT)
    prep = prepare_rotor(rotor, settings)
    air = RotorAir(operating, prep.radius)
    ev = RotorEvaluator(prep, air, settings)
    lam_in = np.full(prep.r.size, air.climb_ratio)

    def f(x):
        CT, CQ, dCT, dCQ = ev.run(x, lam_in)
        return CT, dCT

    scale = max(abs(target), 1e-6)
    x, ok, n, res, method, msg = _trim_1d(f, target, _initial_collective(prep, target, air.climb_ratio),
                                          collective_range, scale)
    final = abs(ev.run(x, lam_in, cold=True)[0] - target) / scale
    n += 1
    if ok and final > max(RELATIVE_TOLERANCE, res) * 1.01 + 1e-15:
        ev.cold = True
        x2, ok2, n2, res2, method2, msg2 = _trim_1d(f, target, x, collective_range, scale)
        n += n2 + 1
        final2 = abs(ev.run(x2, lam_in)[0] - target) / scale
        if ok2 or final2 < final:
            x, ok, res, method, msg, final = x2, ok2, res2, method2, msg2, final2
        else:
            ev.run(x, lam_in)
    if ok and final > TRIM_LIMIT:
        ok, msg = False, (f"the thrust residual {final:.3g} of the solve at the trimmed collective is above the "
                          f"limit {TRIM_LIMIT:g}")
    if ok and not ev.stations_ok():
        ok, msg = False, "trim met but stations did not converge"
    info = TrimInfo("thrust", target, n, final, method)
    return ev.result(trim=info, n_iterations=n, residual=final, converged=ok, message=msg)


def trim_coaxial(coaxial, operating, target_CT: float, mode: str = "torque-balance",
                 settings: BEMTSettings = BEMTSettings(), collective_range: CollectiveRange = CollectiveRange()
                 ) -> CoaxialResult:
    """Coaxial trimmed to a system thrust CT = CTu + CTl (one rotor's disk area).

    mode "torque-balance": CQu = CQl (the paper's and Harrington's trim);
    mode "equal-thrust": CTu = CTl = CT/2.

    Newton-Raphson on both collectives with the exact BEMT Jacobian (the lower rotor's dependence on
    the upper collective through the slipstream, Eqs. 18-19, by the chain rule), a second start from
    the upper rotor trimmed alone to half the thrust, then nested Brent searches (docs/theory.md,
    "Trims"). Where the lower rotor runs at its own speed (``operating.lower_speed_ratio`` s), the
    conditions hold in SI: CT = CTu + s^2 CTl, torque balance CQu = s^2 CQl, equal thrust
    CTu = s^2 CTl (each rotor's coefficients on its own tip speed; docs/theory.md, "Rotors at
    different speeds").

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial (:class:`~coaxrotor.geometry.CoaxialRotor`; its ``wake_contraction`` r_c sets
        the upper slipstream).
    operating : OperatingPoint
        Upper rotor speed, climb speed, air and the lower rotor's speed ratio.
    target_CT : float
        System thrust coefficient CW = CTu + CTl [-] on one rotor's disk area and the upper rotor's
        tip speed.
    mode : {"torque-balance", "equal-thrust"}, optional
        The second trim condition (default "torque-balance").
    settings : BEMTSettings, optional
        Solver options (default: the paper's).
    collective_range : CollectiveRange, optional
        Collectives searched for both rotors [rad] (default -10 .. 40 deg).

    Returns
    -------
    CoaxialResult
        The fixed-collective solve at the trimmed collectives, with ``trim`` (a
        :class:`~coaxrotor.results.TrimInfo`); ``converged`` False with the reason ("stall: ...",
        "no torque balance within the collective range ...", "negative thrust: ...", "energy
        created ...") where the trim cannot be met.
    """
    target = finite_float("target_CT", target_CT)
    choice("mode", mode, TRIM_MODES)
    prep = prepare_coaxial(coaxial, settings)
    air = RotorAir(operating, prep.upper.radius)
    ev = CoaxialEvaluator(prep, air, settings)
    scale = max(abs(target), 1e-6)
    lo_, hi_ = collective_range.low, collective_range.high
    x0 = (
        min(max(_initial_collective(prep.upper, (0.55 if mode == "torque-balance" else 0.5) * target,
                                    air.climb_ratio), lo_), hi_),
        min(max(_initial_collective(prep.lower, (0.45 if mode == "torque-balance" else 0.5) * target,
                                    air.climb_ratio, 1.6), lo_), hi_),
    )
    ok, x, n_it, res, totals = _newton_coaxial(ev, target, mode, x0, collective_range, scale)
    if not ok:
        # a second start, both rotors at the collective of the upper rotor trimmed alone to half the
        # thrust (far from hover, e.g. a proprotor in axial flight, the hover momentum estimate above
        # can put the lower rotor in stall)
        half = trim_rotor(prep.upper, operating, 0.5 * target, settings, collective_range)
        if half.converged:
            x1 = np.full(2, half.collective)
            ok, x, n2, res, totals = _newton_coaxial(ev, target, mode, x1, collective_range, scale)
            n_it += n2
    if ok and not ev.final_cold:
        # the answer must be the fixed-collective solve at x (stations started cold): check it, and
        # where the warm-started path ended on another station root, repeat Newton with cold evaluations
        ok, x, totals, res, n_extra = _cold_check(ev, target, mode, x, collective_range, scale, res)
        n_it += n_extra
    if ok:
        info = TrimInfo(mode, target, n_it, res, "newton")
        if totals[0] < 0.0 or totals[2] < 0.0:
            return ev.result(info, False, "negative thrust: the trim needs a rotor with negative thrust")
        return ev.result(info, True, "converged")
    return _coaxial_bracketing(ev, target, mode, collective_range, scale, n_it)


def _cold_check(ev: "CoaxialEvaluator", target, mode, x, bounds, scale, res):
    """Re-evaluate a converged coaxial trim cold (as :func:`solve_coaxial`); accept where it still
    meets the tolerance, else run Newton again from x with every evaluation cold. Returns
    (ok, x, totals, residual, n_evaluations) with the model left at x, cold."""
    totals, derivs = ev.run(float(x[0]), float(x[1]), cold=True)
    _, _, res_cold = _coaxial_residuals(totals, derivs, target, mode, scale)
    if res_cold <= max(RELATIVE_TOLERANCE, res) * 1.01 + 1e-15 and ev.stations_ok():
        return True, x, totals, res_cold, 1
    ev.cold = True
    try:
        ok, x2, n2, res2, totals2 = _newton_coaxial(ev, target, mode, x, bounds, scale)
    finally:
        ev.cold = False
    return ok, x2, totals2, res2, 1 + n2


def _coaxial_residuals(totals, derivs, target, mode, scale):
    CTu, CQu, CTl, CQl = totals
    dCTu, dCQu, dCTl_u, dCQl_u, dCTl_l, dCQl_l, dCTu_l, dCQu_l = derivs
    if mode == "torque-balance":
        qscale = max(abs(CQu), abs(CQl), 1e-12)
        g = (CTu + CTl - target, CQu - CQl)
        J = ((dCTu + dCTl_u, dCTu_l + dCTl_l), (dCQu - dCQl_u, dCQu_l - dCQl_l))
        res = max(abs(g[0]) / scale, abs(g[1]) / qscale)
    else:
        half = 0.5 * target
        g = (CTu - half, CTl - half)
        J = ((dCTu, dCTu_l), (dCTl_u, dCTl_l))
        res = max(abs(g[0]), abs(g[1])) / scale
    return g, J, res


def _newton_coaxial(ev: CoaxialEvaluator, target, mode, x0, bounds, scale, max_iter=60):
    """Newton-Raphson on (collective_upper, collective_lower) with the BEMT Jacobian through the trim
    driver (steps limited to 0.1 rad and damped by backtracking, so that a nearly singular Jacobian,
    both rotors at high pitch in axial flight, cannot make the iteration oscillate; Newton stops at a
    rotor past stall, thrust falling with its collective). Returns (ok, x, n_evaluations, residual,
    totals) with the model left at x."""
    last = {}

    def evaluate(x):
        # near the answer (quadratic convergence: the next step lands within the tolerance) the
        # stations start cold, as solve_coaxial starts them, so the final evaluation is that solve
        # and needs no separate cold check (ev.final_cold)
        cold = ev.cold or last.get("res", math.inf) < COLD_FINISH
        totals, derivs = ev.run(float(x[0]), float(x[1]), cold=cold)
        g, J, res = _coaxial_residuals(totals, derivs, target, mode, scale)
        last["x"], last["totals"], last["res"], last["cold"] = (float(x[0]), float(x[1])), totals, res, cold
        return ControlResiduals(g, J, res, newton_usable=derivs[0] > 0.0 and derivs[4] > 0.0,
                                settled=ev.stations_ok())

    sol, _ = solve_newton(evaluate, x0, bounds.low, bounds.high, max_evaluations=max_iter, max_step=0.1)
    if last["x"] != sol.x:
        evaluate(sol.x)
    ev.final_cold = last["cold"]
    return sol.converged, sol.x, sol.n_evaluations, sol.residual, last["totals"]


def _coaxial_bracketing(ev: CoaxialEvaluator, cw, mode, bounds, scale, n_prev):
    """Nested Brent: for each upper collective find the lower collective meeting the thrust
    condition (CTu + CTl = CW, or CTl = CW/2), then the upper collective meeting the second
    (CQu = CQl, or CTu = CW/2). Needs no derivatives; used when Newton fails. Every evaluation is
    cold (as :func:`solve_coaxial`), so the nested functions depend on the collectives alone and a
    bracket found on the grid is a bracket for Brent; the driver's ``bracketed_root`` never raises."""
    count = [n_prev]
    last = {}

    def thrust_miss(cu, cl):
        count[0] += 1
        CTu, CQu, CTl, CQl = ev.run(cu, cl, cold=True)[0]
        return (CTu + CTl - cw) if mode == "torque-balance" else (CTl - 0.5 * cw)

    def inner(cu):
        """(cl or None, the best cl, its thrust miss)."""
        h = lambda cl: thrust_miss(cu, cl)
        found, (xs, vals) = find_brackets(h, bounds.low, bounds.high, n=16)
        if not found:
            finite = np.isfinite(vals)
            if not finite.any():
                return None, xs[len(xs) // 2], math.inf
            k = int(np.nanargmin(np.where(finite, np.abs(vals), np.nan)))
            return None, float(xs[k]), float(vals[k])
        cl, _ = bracketed_root(h, *found[0])
        miss = h(cl)
        if not (math.isfinite(miss) and abs(miss) <= TRIM_LIMIT * scale):
            return None, cl, miss
        return cl, cl, miss

    def outer(cu):
        cl, cl_best, miss = inner(cu)
        if cl is None:
            if abs(miss) < abs(last.get("fail", (0.0, 0.0, math.inf))[2]):
                last["fail"] = (cu, cl_best, miss)
            return math.nan
        count[0] += 1
        CTu, CQu, CTl, CQl = ev.run(cu, cl, cold=True)[0]
        return (CQu - CQl) if mode == "torque-balance" else (CTu - 0.5 * cw)

    found, (xs, vals) = find_brackets(outer, bounds.low, bounds.high, n=16)
    vals = np.asarray(vals, dtype=float)
    what = "torque balance" if mode == "torque-balance" else "equal thrust"
    if found:
        cu, _ = bracketed_root(outer, *found[0])
        cl, cl_best, miss = inner(cu)
        if cl is not None:
            totals, derivs = ev.run(cu, cl, cold=True)
            _, _, res = _coaxial_residuals(totals, derivs, cw, mode, scale)
            ok = res <= TRIM_LIMIT and ev.stations_ok()
            if ok:
                msg = "converged"
            elif res > TRIM_LIMIT:
                msg = f"bracketing ended with relative residual {res:.3g} (limit {TRIM_LIMIT:g})"
            else:
                msg = "trim met but stations did not converge"
            if ok and (totals[2] < 0.0 or totals[0] < 0.0):
                ok, msg = False, "negative thrust: the trim needs a rotor with negative thrust"
            info = TrimInfo(mode, cw, count[0], res, "bracketing")
            return ev.result(info, ok, msg)
        # the thrust condition failed at the root of the outer function: report as without a bracket
        vals = np.where(np.isfinite(vals), vals, np.nan)
    finite = np.isfinite(vals)
    if not np.any(finite):
        cu, cl, miss = last.get("fail", (xs[len(xs) // 2], xs[len(xs) // 2], math.inf))
        totals, derivs = ev.run(cu, cl, cold=True)
        _, _, res = _coaxial_residuals(totals, derivs, cw, mode, scale)
        info = TrimInfo(mode, cw, count[0], res, "bracketing")
        return ev.result(info, False, "stall: no collectives in the range reach the target thrust "
                                      f"CT = {cw:.6g} (closest miss {miss:.3g})")
    k = int(np.nanargmin(np.abs(np.where(finite, vals, np.nan))))
    cl, cl_best, _ = inner(xs[k])
    totals, derivs = ev.run(float(xs[k]), float(cl_best), cold=True)
    _, _, res = _coaxial_residuals(totals, derivs, cw, mode, scale)
    info = TrimInfo(mode, cw, count[0], res, "bracketing")
    return ev.result(info, False, f"no {what} within the collective range (closest |residual| = "
                                  f"{abs(vals[k]):.3g} at upper collective {math.degrees(xs[k]):.2f} deg)")
