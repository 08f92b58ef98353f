"""Ideal (inverse) design of coaxial rotors: the paper's optimum hover and axial-flight blades.

Leishman & Ananthan (2006), section "Optimum Hovering Coaxial Rotor" (and "Optimal Proprotor in
Axial Flight"); docs/theory.md and docs/design.md:

* Upper rotor: uniform disk loading, i.e. the linear thrust gradient dCTu/dr = k_u r (k_u = 2 CTu
  without root cut-out), which without tip loss is uniform inflow and the hyperbolic twist
  theta_u = theta_tip / r of Eq. 15 (the paper: "the blade twist distribution must be hyperbolic").
* Lower rotor: the same linear thrust gradient dCTl/dr = k_l r, solved with Eqs. 18 and 19, which
  gives uniform inflow inside and (a different value) outside the upper wake boundary r_c, and the
  "double hyperbolic" twist with its break at r_c.
* Trim: the thrust split CTu / CTl is found by an outer Newton-Raphson iteration so that the two
  torques balance (CQu = CQl, the paper asks for 0.05 %; here 1e-10 relative), or is fixed at
  CTu = CTl = CW/2 for equal thrust sharing.

Each rotor is designed section by section (the annuli are independent, Eq. 13): the pitch of every
annulus is found so that the converged BEMT annulus (tip loss iterated, Eq. 9-10) carries its
target thrust (``kernels.design_stations``). The linear target is normalised on the discrete
annuli, k = CT / sum(r dr), so the designed rotor carries exactly its share of the thrust, with or
without a root cut-out. With tip loss, the linear thrust gradient is kept up to the tip (the
paper's goal), which needs a larger inflow and pitch at the last stations.

The outer Newton-Raphson uses the exact derivative of the torque imbalance with respect to the
thrust split at fixed loading shape: per annulus, at a fixed target thrust the pitch moves with the
incoming inflow, d theta/d lam_in = -(dCT/d lam_in)/(dCT/d theta), and the torque follows; the
lower rotor also sees the change of the upper's slipstream (chain rule through Eq. 18).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .._validation import InputError, choice, finite_float, in_range
from ..airfoils import AnalyticSection
from ..bemt import kernels as BK
from ..bemt.solver import BEMTSettings, PreparedRotor, RotorAir, rotor_result, lower_incoming_inflow, prepare_coaxial
from ..controls import solve_scalar
from ..geometry import Blade, CoaxialRotor, Rotor
from ..operating import OperatingPoint, require_equal_rotor_speeds
from ..results import CoaxialResult, RotorResult, TrimInfo
from . import kernels as DK

DESIGN_MODES = ("torque-balance", "equal-thrust")
DESIGN_LIFT = ("section", "linear")
LOADINGS = ("uniform-inflow", "linear-thrust")
REFERENCE_RADIUS = 0.75  # the collective is the pitch at r = 0.75
TORQUE_TOLERANCE = 1e-10  # relative CQu - CQl (the paper: 0.05 %)


# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RotorDesign:
    """The inverse design of one rotor (an isolated rotor, or one rotor of a coaxial).

    Parameters
    ----------
    r : numpy.ndarray
        Design stations r = y/R [-] (the BEMT annuli).
    pitch : numpy.ndarray
        Pitch = collective + twist [rad] at the stations.
    target_dCT_dr : numpy.ndarray
        The target thrust gradient dCT/dr [-] at the stations (:func:`design_targets`).
    performance : RotorResult
        The BEMT solution of the designed blade at the design point (its station rows are those of
        the design).
    station_flags : numpy.ndarray
        Per station ``kernels.DESIGN_OK``, ``DESIGN_STALL`` or ``DESIGN_NOT_CONVERGED``.
    converged : bool
        Every station reached its target.
    message : str
        ``"converged"``, or which stations failed and why.
    n_iterations : int
        Newton steps summed over the stations.
    residual : float
        Largest relative error of a station's thrust against its target [-].
    """

    r: np.ndarray
    pitch: np.ndarray
    target_dCT_dr: np.ndarray
    performance: RotorResult
    station_flags: np.ndarray  # kernels.DESIGN_OK / DESIGN_STALL / DESIGN_NOT_CONVERGED
    converged: bool
    message: str
    n_iterations: int  # Newton steps summed over the stations
    residual: float  # largest relative error of the station thrust against its target

    @property
    def collective(self) -> float:
        """Pitch at r = 0.75 [rad] (the reference of the twist)."""
        return float(np.interp(REFERENCE_RADIUS, self.r, self.pitch))

    @property
    def twist(self) -> np.ndarray:
        """Built-in twist [rad]: pitch minus the pitch at r = 0.75."""
        return self.pitch - self.collective


@dataclass(frozen=True)
class IdealCoaxialDesign:
    """The paper's ideal coaxial rotor for one design point (:func:`ideal_coaxial`).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The designed rotor (twist = pitch - pitch at 0.75 R on each rotor, stored at the design
        stations); it flies the design point at ``collective_upper`` / ``collective_lower``.
    upper : RotorDesign
        The upper rotor's design.
    lower : RotorDesign
        The lower rotor's design.
    performance : CoaxialResult
        Its BEMT solution at the design point (see :func:`ideal_coaxial` for ``design_lift``).
    target_CT : float
        System thrust coefficient CW = CTu + CTl [-] of the design point.
    mode : str
        ``"torque-balance"`` or ``"equal-thrust"``.
    wake_contraction : float
        r_c [-] used.
    climb_ratio : float
        lambda_inf [-] of the design point.
    loading : str
        ``"uniform-inflow"`` or ``"linear-thrust"``.
    design_lift : str
        ``"section"`` or ``"linear"``.
    converged : bool
        The thrust split and both rotors' stations converged.
    message : str
        ``"converged"``, or why not.
    n_iterations : int
        Outer (thrust-split) iterations.
    residual : float
        Relative torque imbalance (torque balance) or thrust error [-].
    """

    coaxial: CoaxialRotor
    upper: RotorDesign
    lower: RotorDesign
    performance: CoaxialResult
    target_CT: float
    mode: str
    wake_contraction: float
    climb_ratio: float
    loading: str
    design_lift: str
    converged: bool
    message: str
    n_iterations: int  # outer (thrust-split) iterations
    residual: float  # relative torque imbalance (torque balance) or thrust error

    @property
    def r(self) -> np.ndarray:
        """Design stations r = y/R [-] (both rotors')."""
        return self.upper.r

    @property
    def pitch_upper(self) -> np.ndarray:
        """Upper-rotor pitch [rad] at the stations."""
        return self.upper.pitch

    @property
    def pitch_lower(self) -> np.ndarray:
        """Lower-rotor pitch [rad] at the stations."""
        return self.lower.pitch

    @property
    def collective_upper(self) -> float:
        """Upper-rotor pitch at r = 0.75 [rad]."""
        return self.upper.collective

    @property
    def collective_lower(self) -> float:
        """Lower-rotor pitch at r = 0.75 [rad]."""
        return self.lower.collective

    @property
    def CT_upper(self) -> float:
        """Upper-rotor thrust coefficient at the design point [-]."""
        return self.upper.performance.CT

    @property
    def CT_lower(self) -> float:
        """Lower-rotor thrust coefficient at the design point [-]."""
        return self.lower.performance.CT


# ---------------------------------------------------------------------------------------------
def linear_section(section):
    """Return the attached-flow (linear-lift) version of a section, as the paper designs with.

    The lift curve is continued without stall (Cl_max/Cl_min moved out of reach), drag and
    compressibility kept. Only analytic sections can be converted (InputError otherwise).

    Parameters
    ----------
    section : AnalyticSection
        The section.
    """
    if isinstance(section, AnalyticSection):
        return replace(section, cl_max=10.0, cl_min=-10.0, stall="clip")
    raise InputError("section", section, "an AnalyticSection for design_lift='linear' (use design_lift='section')")


def _design_blade(blade: Blade, design_lift: str) -> Blade:
    if design_lift == "section":
        return blade
    if isinstance(blade.section, (list, tuple)):
        return blade.replace(section=[linear_section(s) for s in blade.section])
    if callable(blade.section) and not isinstance(blade.section, AnalyticSection):
        f = blade.section
        return blade.replace(section=lambda r: linear_section(f(r)))
    return blade.replace(section=linear_section(blade.section))


def _check_settings(settings: BEMTSettings):
    if not isinstance(settings, BEMTSettings):
        raise InputError("settings", settings, "a coaxrotor.BEMTSettings")
    if getattr(settings, "upper_inflow", "isolated") != "isolated":
        raise InputError("settings.upper_inflow", settings.upper_inflow,
                         "'isolated' (the paper's ideal design assumes the upper rotor is not affected by the lower)")


def _run_design(prep: PreparedRotor, air: RotorAir, targets: np.ndarray, lam_in: np.ndarray, settings: BEMTSettings,
                theta_guess: np.ndarray | None):
    form, tip, root, swirl = settings._codes[:4]
    n = prep.r.size
    out = np.empty((BK.N_OUT, n))
    theta = np.empty(n)
    flags = np.empty(n, dtype=np.int64)
    iters = np.empty(n, dtype=np.int64)
    if theta_guess is None:
        # momentum estimate without tip loss: 4 lam (lam - lam_in) r = target, cl from the blade
        # element thrust with a lift slope of 2 pi, theta = alpha + phi
        tp = np.maximum(targets, 0.0)
        lam0 = 0.5 * lam_in + np.sqrt(0.25 * lam_in**2 + tp / (4.0 * prep.r))
        if settings.form == "small-angle":
            w2, phi0 = prep.r**2, lam0 / prep.r
        else:
            w2, phi0 = prep.r**2 + lam0**2, np.arctan2(lam0, prep.r)
        a0 = np.array([prep.rotor.blade.section_at(float(x)).linear_lift()[1] for x in (prep.r[0], prep.r[-1])]).mean()
        theta_guess = 2.0 * targets / np.maximum(prep.sigma * 2 * math.pi * w2, 1e-12) + phi0 + a0
    DK.design_stations(
        prep.r, prep.sigma, np.ascontiguousarray(targets, dtype=float), np.ascontiguousarray(lam_in, dtype=float),
        prep.chord, float(prep.n_blades), prep.root_cutout, tip, root, form, swirl, prep.kinds, prep.params, prep.blob,
        air.tip_speed, air.density, air.viscosity, air.sound, np.ascontiguousarray(theta_guess, dtype=float),
        1e-12, settings.tolerance, settings.max_iterations, out, theta, flags, iters)
    return out, theta, flags, iters


def _station_sensitivities(out):
    """Per-annulus total derivatives at fixed incoming inflow (from the solver's rows):
    A = d dCT/d theta, B = d dCT/d lam_in, C = d dCQ/d theta, D = d dCQ/d lam_in, and
    lam_theta, lam_lamin."""
    return (out[BK.O_DCT_DTHETA], out[BK.O_DCT_DLAMIN], out[BK.O_DCQ_DTHETA], out[BK.O_DCQ_DLAMIN],
            out[BK.O_DLAM_DTHETA], out[BK.O_DLAM_DLAMIN])


def _rotor_design(prep, air, targets, lam_in, theta, out, flags, iters, settings, collective_for_result=None,
                  trim=None) -> RotorDesign:
    err = np.abs(out[BK.O_DCT] - targets) / max(float(np.max(np.abs(targets))), 1e-14)
    n_stall = int(np.sum(flags == DK.DESIGN_STALL))
    n_bad = int(np.sum(flags == DK.DESIGN_NOT_CONVERGED))
    ok = n_stall == 0 and n_bad == 0
    parts = []
    if n_stall:
        rs = prep.r[flags == DK.DESIGN_STALL]
        parts.append(f"{n_stall} station(s) cannot reach the target loading (stall, r = {rs.min():.3f}-{rs.max():.3f})")
    if n_bad:
        parts.append(f"{n_bad} station(s) did not converge")
    msg = "; ".join(parts) if parts else "converged"
    coll = float(np.interp(REFERENCE_RADIUS, prep.r, theta)) if collective_for_result is None else collective_for_result
    perf = rotor_result(prep, air, coll, out, trim=trim,
                         converged=ok and not np.any(out[BK.O_STATE] == BK.STATE_NOT_CONVERGED), message=msg)
    th = theta.copy()
    th.setflags(write=False)
    tg = np.array(targets, dtype=float)
    tg.setflags(write=False)
    fl = flags.copy()
    fl.setflags(write=False)
    return RotorDesign(prep.r, th, tg, perf, fl, ok, msg, int(iters.sum()), float(err.max()))


def linear_thrust_target(r: np.ndarray, dr: np.ndarray, CT: float) -> np.ndarray:
    """Return dCT/dr = k r with k = CT / sum(r dr) (k = 2 CT on a full disk; uniform disk loading, Eq. 15).

    Parameters
    ----------
    r : numpy.ndarray
        Annulus mid-points r = y/R [-].
    dr : numpy.ndarray
        Annulus widths [-].
    CT : float
        The rotor's thrust coefficient [-].
    """
    return CT * r / float(np.dot(r, dr))


def design_targets(prep: PreparedRotor, air: RotorAir, CT: float, lam_in: np.ndarray, loading: str,
                   settings: BEMTSettings) -> np.ndarray:
    """Target thrust gradient dCT/dr at the annuli for a rotor thrust CT.

    ``"linear-thrust"``: dCT/dr = k r (the paper's goal, dCT/dr = 2 CT r on a full disk, kept to the
    tip also with tip loss); ``"uniform-inflow"``: dCT/dr = F k r, the uniform disk loading reduced by
    the tip-loss factor, for which the momentum balance 4 F lam (lam - lam_in) r = F k r (Eq. 13) gives
    a uniform inflow wherever the incoming inflow is uniform (the whole upper rotor; inside and outside
    r_c on the lower) with or without tip loss. Without tip loss (F = 1) the two are the same. k is
    found so that the annuli integrate to CT (midpoint rule).

    Parameters
    ----------
    prep : PreparedRotor
        The discretised rotor.
    air : RotorAir
        Tip speed, density, viscosity and speed of sound of the operating point.
    CT : float
        The rotor's thrust coefficient [-].
    lam_in : numpy.ndarray
        Incoming inflow ratio at the annuli [-] (lambda_inf, plus the upper wake's on the lower rotor).
    loading : str
        ``"uniform-inflow"`` or ``"linear-thrust"``.
    settings : BEMTSettings
        Its tip and root loss set F.

    Returns
    -------
    numpy.ndarray
        dCT/dr [-] at the annuli.
    """
    base = linear_thrust_target(prep.r, prep.dr, CT)
    if loading == "linear-thrust" or settings.tip_loss == "none" and settings.root_loss == "none":
        return base
    form, tip, root = settings._codes[:3]
    S = float(prep.r @ prep.dr)
    k = CT / S
    lam = np.empty(prep.r.size)
    F = np.empty(prep.r.size)
    lam_in = np.ascontiguousarray(lam_in, dtype=float)
    for _ in range(100):
        DK.uniform_inflow_loading(prep.r, lam_in, k, prep.sigma, prep.chord, float(prep.n_blades), prep.root_cutout,
                                  tip, root, form, prep.kinds, prep.params, prep.blob, air.tip_speed, air.density,
                                  air.viscosity, air.sound, lam, F)
        k_new = CT / float((F * prep.r) @ prep.dr)
        if abs(k_new - k) <= 1e-15 * abs(k):
            k = k_new
            break
        k = k_new
    DK.uniform_inflow_loading(prep.r, lam_in, k, prep.sigma, prep.chord, float(prep.n_blades), prep.root_cutout,
                              tip, root, form, prep.kinds, prep.params, prep.blob, air.tip_speed, air.density,
                              air.viscosity, air.sound, lam, F)
    return F * k * prep.r


# ---------------------------------------------------------------------------------------------
def ideal_rotor(rotor: Rotor, operating: OperatingPoint, CT: float, settings: BEMTSettings = BEMTSettings(),
                *, loading: str = "uniform-inflow", design_lift: str = "section") -> RotorDesign:
    """Ideal isolated rotor: the pitch giving dCT/dr = k r at thrust CT and the operating point's climb ratio.

    Uniform disk loading; without tip loss the hyperbolic twist theta = theta_tip / r of Eq. 15. The
    rotor's planform and sections are kept; its twist is replaced.

    Parameters
    ----------
    rotor : Rotor
        Supplies the planform (chord, blades, root cut-out, sections).
    operating : OperatingPoint
        Rotor speed, air and climb speed.
    CT : float
        Thrust coefficient [-] (> 0).
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``, the paper's); ``upper_inflow`` must be "isolated".
    loading : str, optional
        ``"uniform-inflow"`` (default) or ``"linear-thrust"`` (:func:`design_targets`).
    design_lift : str, optional
        ``"section"`` (default) designs with the blade's own section model (stall included: a target
        beyond Cl_max is flagged); ``"linear"`` designs with its attached-flow lift curve
        (:func:`linear_section`; the paper: "a lift-curve slope of 2 pi ... the Glauert correction").

    Returns
    -------
    RotorDesign
    """
    _check_settings(settings)
    choice("design_lift", design_lift, DESIGN_LIFT)
    choice("loading", loading, LOADINGS)
    CT = finite_float("CT", CT)
    if not CT > 0:
        raise InputError("CT", CT, "a positive thrust coefficient")
    if not isinstance(rotor, Rotor):
        raise InputError("rotor", rotor, "a coaxrotor.Rotor")
    from ..bemt.solver import prepare_rotor

    prep = prepare_rotor(Rotor(_design_blade(rotor.blade, design_lift), rotor.rotation), settings)
    air = RotorAir(operating, prep.radius)
    lam_in = np.full(prep.r.size, air.climb_ratio)
    targets = design_targets(prep, air, CT, lam_in, loading, settings)
    out, theta, flags, iters = _run_design(prep, air, targets, lam_in, settings, None)
    return _rotor_design(prep, air, targets, lam_in, theta, out, flags, iters, settings,
                         trim=TrimInfo("thrust", CT, 1, 0.0, "newton"))


def ideal_coaxial(coaxial: CoaxialRotor, operating: OperatingPoint, CT: float, mode: str = "torque-balance",
                  wake_contraction: float | None = None, settings: BEMTSettings = BEMTSettings(), *,
                  loading: str = "uniform-inflow", design_lift: str = "section") -> IdealCoaxialDesign:
    """The paper's ideal coaxial rotor for a system thrust CT = CTu + CTl (one rotor's disk area).

    Upper rotor Eq. 15 (uniform inflow, hyperbolic twist), lower rotor Eqs. 18-19 (the "double
    hyperbolic" twist with its break at r_c), the thrust split trimmed by Newton-Raphson on the torque
    imbalance (module docstring).

    Parameters
    ----------
    coaxial : CoaxialRotor
        Supplies the planforms (chord, blades, root cut-out, sections) of both rotors; the twist is
        replaced by the design.
    operating : OperatingPoint
        Rotor speed (both rotors at one speed), air and climb speed (lambda_inf; 0 in hover).
    CT : float
        System thrust coefficient [-] (> 0).
    mode : str, optional
        ``"torque-balance"`` (CQu = CQl, the paper's designs; default) or ``"equal-thrust"`` (CTu = CTl).
    wake_contraction : float, optional
        r_c of the upper wake at the lower rotor [-] (default: the coaxial's); the paper uses 0.707
        (ideal) for Harrington rotor 2, 0.82 in hover and 0.95 in axial flight.
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``, the paper's); ``upper_inflow`` must be "isolated".
    loading : str, optional
        ``"uniform-inflow"`` (default) or ``"linear-thrust"``; identical without tip loss (see
        :func:`design_targets`). With tip loss, "linear-thrust" keeps dCT/dr = k r up to the tip,
        which needs a high inflow at the upper rotor's tip that the streamtube carries onto the lower
        rotor just inside r_c; "uniform-inflow" keeps the inflow uniform instead.
    design_lift : str, optional
        ``"section"`` (default) designs with the blade's own section model (stall included: a target
        beyond Cl_max is flagged); ``"linear"`` designs with its attached-flow lift curve
        (:func:`linear_section`; the paper: "a lift-curve slope of 2 pi ... the Glauert correction").
        With "linear" the performance reported is that of the designed blade with its real sections,
        retrimmed to the design point.

    Returns
    -------
    IdealCoaxialDesign
    """
    _check_settings(settings)
    choice("mode", mode, DESIGN_MODES)
    choice("design_lift", design_lift, DESIGN_LIFT)
    choice("loading", loading, LOADINGS)
    CT = finite_float("CT", CT)
    if not CT > 0:
        raise InputError("CT", CT, "a positive system thrust coefficient")
    if not isinstance(coaxial, CoaxialRotor):
        raise InputError("coaxial", coaxial, "a coaxrotor.CoaxialRotor")
    require_equal_rotor_speeds(operating, "the ideal (inverse) coaxial design")
    rc = coaxial.wake_contraction if wake_contraction is None else in_range(
        "wake_contraction", wake_contraction, 0.0, 1.0, low_open=True)
    dcoax = CoaxialRotor(Rotor(_design_blade(coaxial.upper.blade, design_lift), coaxial.upper.rotation),
                         Rotor(_design_blade(coaxial.lower.blade, design_lift), coaxial.lower.rotation),
                         coaxial.separation, rc, coaxial.index_angle)
    prep = prepare_coaxial(dcoax, settings)
    air = RotorAir(operating, prep.upper.radius)
    pu, pl = prep.upper, prep.lower
    lam_in_u = np.full(pu.r.size, air.climb_ratio)
    guess = {"u": None, "l": None}

    def evaluate(ctu):
        tgt_u = design_targets(pu, air, ctu, lam_in_u, loading, settings)
        out_u, th_u, fl_u, it_u = _run_design(pu, air, tgt_u, lam_in_u, settings, guess["u"])
        lam_in_l, _vt, idx, w, inside, _src, _rc = lower_incoming_inflow(prep, out_u, air.climb_ratio, settings)
        lam_in_l = np.array(lam_in_l)
        tgt_l = design_targets(pl, air, CT - ctu, lam_in_l, loading, settings)
        out_l, th_l, fl_l, it_l = _run_design(pl, air, tgt_l, lam_in_l, settings, guess["l"])
        unit_u = tgt_u / ctu
        unit_l = tgt_l / (CT - ctu)
        if np.all(fl_u == DK.DESIGN_OK):
            guess["u"] = th_u
        if np.all(fl_l == DK.DESIGN_OK):
            guess["l"] = th_l
        CQu = float(out_u[BK.O_DCQ] @ pu.dr)
        CQl = float(out_l[BK.O_DCQ] @ pl.dr)
        # d(CQu - CQl)/dCTu at fixed loading shapes (see the module docstring)
        Au, Bu, Cu, Du, ltu, _ = _station_sensitivities(out_u)
        Al, Bl, Cl, Dl, _, _ = _station_sensitivities(out_l)
        okA_u = np.abs(Au) > 0
        okA_l = np.abs(Al) > 0
        cu_over = np.where(okA_u, Cu / np.where(okA_u, Au, 1.0), 0.0)
        cl_over = np.where(okA_l, Cl / np.where(okA_l, Al, 1.0), 0.0)
        dQu = float((cu_over * unit_u) @ pu.dr)
        dlam_u = np.where(okA_u, ltu / np.where(okA_u, Au, 1.0), 0.0) * unit_u
        if settings.lower_inflow == "disk-average":
            dmean = float(dlam_u @ (2.0 * pu.r * pu.dr))
            dlin = np.where(inside, dmean / rc**2, 0.0)
        else:
            nxt = np.minimum(idx + 1, dlam_u.size - 1)
            dlin = np.where(inside, (dlam_u[idx] * (1.0 - w) + dlam_u[nxt] * w) / rc**2, 0.0)
        dQl = float((-cl_over * unit_l + (Dl - cl_over * Bl) * dlin) @ pl.dr)
        res = (out_u, th_u, fl_u, it_u, out_l, th_l, fl_l, it_l, lam_in_l, tgt_u, tgt_l)
        return CQu - CQl, dQu - dQl, CQu, CQl, res

    n_outer = 0
    if mode == "equal-thrust":
        ctu = 0.5 * CT
        g, dg, CQu, CQl, res = evaluate(ctu)
        n_outer = 1
        residual = 0.0
        outer_ok = True
        outer_msg = "converged"
    else:
        # the trim driver on the relative torque imbalance (Newton with the exact derivative, kept
        # inside the sign-change interval, then a scan of CTu/CW in 0.05-0.95 and Brent's method)
        last = {}

        def relative(ctu):
            g, dg, CQu, CQl, res = evaluate(ctu)
            q = max(abs(CQu), abs(CQl), 1e-14)
            last["ctu"], last["res"] = ctu, res
            return g / q, dg / q

        sol = solve_scalar(relative, 0.55 * CT, 1e-6 * CT, CT * (1 - 1e-6), tolerance=TORQUE_TOLERANCE,
                           max_newton=29, scan_range=(0.05 * CT, 0.95 * CT), xtol=1e-15 * CT)
        ctu = sol.x[0]
        if last["ctu"] != ctu:
            relative(ctu)
        res = last["res"]
        n_outer, residual, outer_ok = sol.n_evaluations, sol.residual, sol.converged
        if outer_ok:
            outer_msg = "converged"
        elif sol.samples:
            vals = sol.samples[1]
            outer_msg = (f"no torque balance for thrust splits CTu/CW in 0.05-0.95 ((CQu - CQl)/CQ = "
                         f"{vals[0]:.3g} .. {vals[-1]:.3g})")
        else:
            outer_msg = f"torque balance to {residual:.2e} only"
    out_u, th_u, fl_u, it_u, out_l, th_l, fl_l, it_l, lam_in_l, tgt_u, tgt_l = res
    trim = TrimInfo(mode, CT, n_outer, residual, "newton" if mode == "equal-thrust" else sol.method)
    du = _rotor_design(pu, air, tgt_u, lam_in_u, th_u, out_u, fl_u, it_u, settings, trim=trim)
    dl = _rotor_design(pl, air, tgt_l, lam_in_l, th_l, out_l, fl_l, it_l, settings, trim=trim)
    designed = designed_coaxial(coaxial, pu.r, du.pitch, dl.pitch, rc)
    ok = outer_ok and du.converged and dl.converged
    msgs = [m for m in (outer_msg if outer_msg != "converged" else "",
                        "" if du.converged else f"upper: {du.message}",
                        "" if dl.converged else f"lower: {dl.message}") if m]
    message = "; ".join(msgs) if msgs else "converged"
    if design_lift == "section":
        perf = CoaxialResult(du.performance, dl.performance, rc, settings.lower_inflow, ok, message,
                             n_outer, residual, trim)
    else:
        from ..trim import trim_coaxial

        perf = trim_coaxial(designed, operating, CT, mode, settings)
    return IdealCoaxialDesign(designed, du, dl, perf, CT, mode, rc, air.climb_ratio, loading, design_lift, ok,
                              message, n_outer, residual)


# ---------------------------------------------------------------------------------------------
def _resampled_blade(blade: Blade, r: np.ndarray, twist: np.ndarray, chord: np.ndarray | None = None) -> Blade:
    st = np.asarray(r, dtype=float)
    section = blade.section
    if isinstance(section, (list, tuple)):
        section = [blade.section_at(float(x)) for x in st]
    th = blade.thickness_at(st)
    c = blade.chord_at(st) if chord is None else np.asarray(chord, dtype=float)
    return Blade(radius=blade.radius, n_blades=blade.n_blades, chord=c, twist=np.asarray(twist, dtype=float),
                 root_cutout=blade.root_cutout, section=section, stations=st, thickness=th)


def designed_coaxial(template: CoaxialRotor, r: np.ndarray, pitch_upper: np.ndarray, pitch_lower: np.ndarray,
                     wake_contraction: float | None = None, chord_upper: np.ndarray | None = None,
                     chord_lower: np.ndarray | None = None) -> CoaxialRotor:
    """Return a coaxial with the given pitch distributions at stations r as built-in twist.

    The twist is pitch - pitch at r = 0.75, so the collective of each rotor is its 0.75 R pitch;
    planform and sections come from ``template`` unless chords are given.

    Parameters
    ----------
    template : CoaxialRotor
        Supplies radius, blades, root cut-out, sections, spacing and index angle.
    r : numpy.ndarray
        Stations r = y/R [-].
    pitch_upper : numpy.ndarray
        Upper-rotor pitch [rad] at r.
    pitch_lower : numpy.ndarray
        Lower-rotor pitch [rad] at r.
    wake_contraction : float, optional
        r_c [-] (default the template's).
    chord_upper : numpy.ndarray, optional
        Upper-rotor chord [m] at r (default the template's).
    chord_lower : numpy.ndarray, optional
        Lower-rotor chord [m] at r (default the template's).

    Returns
    -------
    CoaxialRotor
    """
    pu = np.asarray(pitch_upper, dtype=float)
    pl = np.asarray(pitch_lower, dtype=float)
    tu = pu - float(np.interp(REFERENCE_RADIUS, r, pu))
    tl = pl - float(np.interp(REFERENCE_RADIUS, r, pl))
    bu = _resampled_blade(template.upper.blade, r, tu, chord_upper)
    bl = _resampled_blade(template.lower.blade, r, tl, chord_lower)
    rc = template.wake_contraction if wake_contraction is None else wake_contraction
    return CoaxialRotor(Rotor(bu, template.upper.rotation), Rotor(bl, template.lower.rotation),
                        template.separation, rc, template.index_angle)


@dataclass(frozen=True)
class HybridDesign:
    """A weighted average of two ideal designs' pitch distributions (paper, "Hybrid Optimum Blade Design").

    pitch = w pitch_a + (1 - w) pitch_b on each rotor.

    Parameters
    ----------
    coaxial : CoaxialRotor
        The hybrid rotor (the blended pitch as twist, :func:`designed_coaxial`).
    r : numpy.ndarray
        Stations r = y/R [-].
    pitch_upper : numpy.ndarray
        Blended upper-rotor pitch [rad].
    pitch_lower : numpy.ndarray
        Blended lower-rotor pitch [rad].
    weight : float
        w [-], the weight of design a.
    """

    coaxial: CoaxialRotor
    r: np.ndarray
    pitch_upper: np.ndarray
    pitch_lower: np.ndarray
    weight: float

    @property
    def collective_upper(self) -> float:
        """Upper-rotor pitch at r = 0.75 [rad]."""
        return float(np.interp(REFERENCE_RADIUS, self.r, self.pitch_upper))

    @property
    def collective_lower(self) -> float:
        """Lower-rotor pitch at r = 0.75 [rad]."""
        return float(np.interp(REFERENCE_RADIUS, self.r, self.pitch_lower))


def hybrid_design(a: IdealCoaxialDesign, b: IdealCoaxialDesign, weight: float = 0.5,
                  wake_contraction: float | None = None) -> HybridDesign:
    """Hybrid blade: w (pitch of design a) + (1 - w) (pitch of design b).

    The paper's example is equally weighted between the hover and axial-flight ideals (w = 0.5).

    Parameters
    ----------
    a : IdealCoaxialDesign
        First design (its planform is kept).
    b : IdealCoaxialDesign
        Second design (the same stations).
    weight : float, optional
        w in [0, 1] (default 0.5).
    wake_contraction : float, optional
        r_c [-] of the hybrid rotor (default design a's).

    Returns
    -------
    HybridDesign
    """
    w = in_range("weight", weight, 0.0, 1.0)
    if a.r.shape != b.r.shape or not np.allclose(a.r, b.r, rtol=0, atol=1e-12):
        raise InputError("b", "design stations", "the same stations as design a (same root cut-out and n_stations)")
    pu = w * a.pitch_upper + (1 - w) * b.pitch_upper
    pl = w * a.pitch_lower + (1 - w) * b.pitch_lower
    rc = a.wake_contraction if wake_contraction is None else wake_contraction
    co = designed_coaxial(a.coaxial, a.r, pu, pl, rc)
    for arr in (pu, pl):
        arr.setflags(write=False)
    return HybridDesign(co, a.r, pu, pl, w)


# ---------------------------------------------------------------------------------------------
def tapered_chord(radius: float, n_blades: int, solidity: float, taper_ratio: float, root_cutout: float):
    """Linear chord c(r) with c(root cut-out) / c(tip) = ``taper_ratio``, scaled to a thrust-weighted solidity.

    The blade's thrust-weighted solidity 3 int_0^1 sigma r^2 dr (``Blade.solidity``) equals ``solidity``.

    Parameters
    ----------
    radius : float
        Tip radius R [m].
    n_blades : int
        Number of blades N_b.
    solidity : float
        Thrust-weighted solidity sigma_e [-], in (0, 1].
    taper_ratio : float
        c(root cut-out) / c(tip) [-], in [0.2, 10].
    root_cutout : float
        r_0 [-].

    Returns
    -------
    callable
        c(r) [m] of r = y/R.
    """
    in_range("taper_ratio", taper_ratio, 0.2, 10.0)
    in_range("solidity", solidity, 0.0, 1.0, low_open=True)
    r0 = float(root_cutout)

    def shape(r):
        r = np.asarray(r, dtype=float)
        return taper_ratio - (taper_ratio - 1.0) * (r - r0) / (1.0 - r0)

    x = np.linspace(0.0, 1.0, 2001)
    f = n_blades * shape(x) / (math.pi * radius) * x**2
    sig1 = 3.0 * float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))
    c_tip = solidity / sig1
    return lambda r: c_tip * shape(r)


def constant_chord(radius: float, n_blades: int, solidity: float) -> float:
    """Return the chord [m] of an untapered blade of solidity sigma = N_b c / (pi R).

    Parameters
    ----------
    radius : float
        Tip radius R [m].
    n_blades : int
        Number of blades N_b.
    solidity : float
        sigma [-].
    """
    return solidity * math.pi * radius / n_blades


def with_planform(coaxial: CoaxialRotor, chord, root_cutout: float | None = None, section=None,
                  n_blades: int | None = None) -> CoaxialRotor:
    """Return the same rotors with a new chord and optionally root cut-out, section or blade count.

    The twist is reset to zero (the designs supply the pitch).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The rotors to change.
    chord : float or callable
        Chord [m], a number or a callable of r.
    root_cutout : float, optional
        r_0 [-] (default unchanged).
    section : SectionModel, optional
        Section model (default unchanged).
    n_blades : int, optional
        Number of blades (default unchanged).

    Returns
    -------
    CoaxialRotor
    """
    def blade(b: Blade) -> Blade:
        return Blade(radius=b.radius, n_blades=b.n_blades if n_blades is None else n_blades, chord=chord, twist=0.0,
                     root_cutout=b.root_cutout if root_cutout is None else root_cutout,
                     section=b.section if section is None else section, stations=None)

    return CoaxialRotor(Rotor(blade(coaxial.upper.blade), coaxial.upper.rotation),
                        Rotor(blade(coaxial.lower.blade), coaxial.lower.rotation),
                        coaxial.separation, coaxial.wake_contraction, coaxial.index_angle)

