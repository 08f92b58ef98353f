"""Performance maps of a designed coaxial: torque-balanced collective sweeps in hover and axial flight.

The paper's axial-flight studies (Figs. 34-39, 43-45, 49-51, 53) are "calculated for a series of
increasing values of reference blade pitch (collective pitch) over a range of tip speed ratios"
with a torque balance at each point. Here the reference pitch is the mean collective
theta_0 = (theta_u + theta_l)/2 of the two rotors (each rotor's collective is its pitch at
r = 0.75, the design twist being relative to it), and the torque balance is met by a differential
collective delta: theta_u = theta_0 + delta, theta_l = theta_0 - delta, with delta found by the
trim driver (Newton with the exact derivative, then Brent) on CQu - CQl. A point with no torque balance for |delta| <= 15 deg
is reported as such (the paper: efficiency "limited ... because a torque balance between the
upper and lower rotors cannot be achieved"). The hover FM curves (Figs. 32-33, 46, 48) are the
same sweep at lambda_inf = 0, carried on past stall so that the curves double back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from .._validation import InputError
from ..bemt import BEMTSettings, prepare_coaxial, prepare_rotor, solve_coaxial, solve_rotor
from ..bemt.solver import RotorAir
from ..controls import solve_scalar
from ..geometry import CoaxialRotor, Rotor
from ..metrics import (
    composite_efficiency,
    figure_of_merit,
    figure_of_merit_coleman,
    figure_of_merit_thrust_sharing,
    propulsive_efficiency,
)
from ..operating import OperatingPoint
from ..results import CoaxialResult
from ..trim import CoaxialEvaluator

MAX_DIFFERENTIAL = math.radians(15.0)


@dataclass(frozen=True)
class BalancedPoint:
    """One torque-balanced operating point at a mean collective (or the reason it failed).

    Parameters
    ----------
    mean_collective : float
        theta_0 = (theta_u + theta_l) / 2 [rad].
    climb_ratio : float
        lambda_inf [-].
    result : CoaxialResult or None
        The coaxial solution at the returned differential collective.
    torque_balanced : bool
        A differential collective within +-15 deg balanced the torques.
    message : str
        ``"converged"``, or why not.
    n_iterations : int, optional
        Coaxial solves used.
    residual : float, optional
        |CQu - CQl| / CQu at the returned point [-].
    """

    mean_collective: float  # [rad]
    climb_ratio: float
    result: CoaxialResult | None
    torque_balanced: bool
    message: str
    n_iterations: int = 0  # coaxial solves used
    residual: float = math.nan  # |CQu - CQl| / CQu at the returned point

    @property
    def converged(self) -> bool:
        """Alias of :attr:`ok`."""
        return self.ok

    @property
    def ok(self) -> bool:
        """The torque balance was met and the BEMT solution converged."""
        return self.torque_balanced and self.result is not None and self.result.converged


def torque_balanced(coaxial, operating: OperatingPoint, mean_collective: float,
                    settings: BEMTSettings = BEMTSettings(),
                    delta_guess: float = 0.0) -> BalancedPoint:
    """Solve the differential collective delta for CQu = CQl at the mean collective theta_0.

    With the trim driver (:func:`coaxrotor.controls.solve_scalar`): Newton on the relative imbalance
    with the BEMT's exact derivative d(CQu - CQl)/d delta = dCQu/dtheta_u - dCQl/dtheta_u + dCQl/dtheta_l,
    then a scan of |delta| <= 15 deg and Brent's method, taking the balance nearest ``delta_guess``.
    theta_u = theta_0 + delta, theta_l = theta_0 - delta.

    Parameters
    ----------
    coaxial : CoaxialRotor or PreparedCoaxial
        The coaxial (prepared once by :func:`balanced_sweep`).
    operating : OperatingPoint
        Flight condition.
    mean_collective : float
        theta_0 [rad].
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``).
    delta_guess : float, optional
        Starting (and preferred) differential collective [rad] (default 0).

    Returns
    -------
    BalancedPoint
    """
    prep = prepare_coaxial(coaxial, settings)
    li = operating.climb_ratio(prep.upper.radius)
    air = RotorAir(operating, prep.upper.radius)
    ev = CoaxialEvaluator(prep, air, settings)
    count = [0]

    def evaluate(d):
        count[0] += 1
        (CTu, CQu, CTl, CQl), (dCTu, dCQu, dCTl_u, dCQl_u, dCTl_l, dCQl_l, dCTu_l, dCQu_l) = ev.run(
            mean_collective + d, mean_collective - d)
        q = max(abs(CQu), abs(CQl), 1e-300)
        return (CQu - CQl) / q, (dCQu - dCQu_l - dCQl_u + dCQl_l) / q

    lim = MAX_DIFFERENTIAL
    sol = solve_scalar(evaluate, min(max(delta_guess, -lim), lim), -lim, lim, max_step=math.radians(3.0),
                       scan_points=25, prefer=delta_guess)
    d = sol.x[0]
    res = solve_coaxial(prep, operating, mean_collective + d, mean_collective - d, settings)
    if not sol.converged:
        return BalancedPoint(mean_collective, li, res, False,
                             f"no torque balance for a differential collective within +-{math.degrees(lim):.0f} deg "
                             f"(smallest |CQu - CQl| / CQ = {sol.residual:.3g})", count[0] + 1, _imbalance(res))
    return BalancedPoint(mean_collective, li, res, True, "converged" if res.converged else res.message,
                         count[0] + 1, _imbalance(res))


def _imbalance(res) -> float:
    return abs(res.torque_imbalance) / max(abs(res.upper.CQ), 1e-300)


def balanced_sweep(coaxial, operating: OperatingPoint, mean_collectives: Sequence[float],
                   settings: BEMTSettings = BEMTSettings()) -> list[BalancedPoint]:
    """Torque-balanced points over mean collectives at one operating point (continuation in delta).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial.
    operating : OperatingPoint
        Flight condition.
    mean_collectives : sequence of float
        theta_0 values [rad].
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``).

    Returns
    -------
    list of BalancedPoint
    """
    prep = prepare_coaxial(coaxial, settings)
    pts = []
    guess = 0.0
    for th in mean_collectives:
        p = torque_balanced(prep, operating, float(th), settings, guess)
        if p.torque_balanced:
            guess = p.result.upper.collective - float(th)
        pts.append(p)
    return pts


@dataclass(frozen=True)
class AxialMap:
    """A (mean collective x tip speed ratio) map of torque-balanced points.

    The arrays are indexed [i_collective, j_ratio]; NaN where no valid torque-balanced point with
    positive thrust exists.

    Parameters
    ----------
    mean_collective : numpy.ndarray
        theta_0 values [rad].
    climb_ratio : numpy.ndarray
        lambda_inf values [-].
    CT : numpy.ndarray
        System thrust coefficient [-].
    CT_upper : numpy.ndarray
        Upper-rotor thrust coefficient [-].
    CT_lower : numpy.ndarray
        Lower-rotor thrust coefficient [-].
    CP : numpy.ndarray
        System power coefficient [-].
    CP_upper : numpy.ndarray
        Upper-rotor power coefficient [-].
    CP_lower : numpy.ndarray
        Lower-rotor power coefficient [-].
    eta : numpy.ndarray
        System propulsive efficiency, Eq. 31 [-].
    eta_upper : numpy.ndarray
        Upper-rotor efficiency, Eq. 32 [-].
    eta_lower : numpy.ndarray
        Lower-rotor efficiency, Eq. 33 [-].
    eta_composite : numpy.ndarray
        Composite efficiency, Eq. 35 [-].
    FM_thrust_sharing : numpy.ndarray
        Figure of merit, Eq. 30 [-] (meaningful at lambda_inf = 0).
    FM_coleman : numpy.ndarray
        Figure of merit, Eq. 23 [-].
    FM_upper : numpy.ndarray
        Upper rotor's own FM [-].
    FM_lower : numpy.ndarray
        Lower rotor's own FM [-].
    torque_balanced : numpy.ndarray
        Whether each point is valid (bool).
    stalled_fraction : numpy.ndarray
        Span fraction of both rotors with |alpha| past the section's stall angle [-].
    message : numpy.ndarray
        Per point, 'converged' or why not (str).
    """

    mean_collective: np.ndarray  # [rad]
    climb_ratio: np.ndarray
    CT: np.ndarray
    CT_upper: np.ndarray
    CT_lower: np.ndarray
    CP: np.ndarray
    CP_upper: np.ndarray
    CP_lower: np.ndarray
    eta: np.ndarray  # Eq. 31
    eta_upper: np.ndarray  # Eq. 32
    eta_lower: np.ndarray  # Eq. 33
    eta_composite: np.ndarray  # Eq. 35
    FM_thrust_sharing: np.ndarray  # Eq. 30 (meaningful at lambda_inf = 0)
    FM_coleman: np.ndarray  # Eq. 23
    FM_upper: np.ndarray
    FM_lower: np.ndarray
    torque_balanced: np.ndarray  # bool
    stalled_fraction: np.ndarray  # span fraction (both rotors) with |cl| at or past Cl_max
    message: np.ndarray  # str per point

    def rows(self):
        """Return the map as a CSV table: ``(header, rows)``, one row per point, collectives in degrees."""
        header = ["mean_collective_deg", "climb_ratio", "torque_balanced", "CT", "CT_upper", "CT_lower", "CP",
                  "CP_upper", "CP_lower", "eta", "eta_upper", "eta_lower", "eta_composite", "FM_thrust_sharing",
                  "FM_coleman", "FM_upper", "FM_lower", "stalled_fraction", "message"]
        rows = []
        for i in range(self.mean_collective.size):
            for j in range(self.climb_ratio.size):
                rows.append([math.degrees(self.mean_collective[i]), float(self.climb_ratio[j]),
                             bool(self.torque_balanced[i, j])]
                            + [float(getattr(self, k)[i, j]) for k in header[3:-1]] + [str(self.message[i, j])])
        return header, rows


def _stalled_fraction(res, cl_max_fn) -> float:
    tot = 0.0
    bad = 0.0
    for rr in (res.upper, res.lower):
        lim = cl_max_fn(rr)
        stalled = np.abs(rr.angle_of_attack) > lim
        bad += float(np.sum(rr.dr[stalled]))
        tot += float(np.sum(rr.dr))
    return bad / tot


def _stall_angles_for(coaxial: CoaxialRotor):
    """A function RotorResult -> per-station stall angle of attack [rad] (sections with
    ``stall_angles(mach)``, tabulated over Mach number once; infinite otherwise)."""
    sec = coaxial.upper.blade.section
    if isinstance(sec, (list, tuple)) or not hasattr(sec, "stall_angles"):
        return lambda rr: np.full(rr.r.shape, np.inf)
    mach = np.linspace(0.0, 0.99, 100)
    alpha_s = np.array([sec.stall_angles(float(m))[0] for m in mach])
    return lambda rr: np.interp(rr.mach, mach, alpha_s)


def axial_map(coaxial: CoaxialRotor, operating_for: Callable[[float], OperatingPoint],
              mean_collectives: Sequence[float], climb_ratios: Sequence[float],
              settings: BEMTSettings = BEMTSettings()) -> AxialMap:
    """Torque-balanced performance over mean collectives and tip speed ratios lambda_inf (Eqs. 23, 30-35).

    Points with negative thrust of either rotor are marked (brake/windmill states are not propulsive).

    Parameters
    ----------
    coaxial : CoaxialRotor
        The coaxial.
    operating_for : callable
        ``operating_for(lambda_inf) -> OperatingPoint``.
    mean_collectives : sequence of float
        theta_0 values [rad].
    climb_ratios : sequence of float
        lambda_inf values [-].
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``).

    Returns
    -------
    AxialMap
    """
    prep = prepare_coaxial(coaxial, settings)
    th = np.asarray(mean_collectives, dtype=float)
    li = np.asarray(climb_ratios, dtype=float)
    shape = (th.size, li.size)
    arrs = {k: np.full(shape, np.nan) for k in ("CT", "CT_upper", "CT_lower", "CP", "CP_upper", "CP_lower", "eta",
                                                 "eta_upper", "eta_lower", "eta_composite", "FM_thrust_sharing",
                                                 "FM_coleman", "FM_upper", "FM_lower", "stalled_fraction")}
    tb = np.zeros(shape, dtype=bool)
    msg = np.full(shape, "", dtype=object)
    stall_fn = _stall_angles_for(coaxial)
    for i, t in enumerate(th):
        guess = 0.0
        for j, lam in enumerate(li):
            op = operating_for(float(lam))
            p = torque_balanced(prep, op, float(t), settings, guess)
            msg[i, j] = p.message
            if not p.torque_balanced:
                continue
            r = p.result
            guess = r.upper.collective - float(t)
            if not r.converged:
                msg[i, j] = r.message
                continue
            if r.CT <= 0 or r.upper.CT <= 0 or r.lower.CT <= 0:
                msg[i, j] = "negative thrust (windmill/brake state): not propulsive"
                continue
            tb[i, j] = True
            arrs["CT"][i, j] = r.CT
            arrs["CT_upper"][i, j] = r.upper.CT
            arrs["CT_lower"][i, j] = r.lower.CT
            arrs["CP"][i, j] = r.CP
            arrs["CP_upper"][i, j] = r.upper.CP
            arrs["CP_lower"][i, j] = r.lower.CP
            arrs["eta"][i, j] = propulsive_efficiency(r.CT, r.CP, lam)
            arrs["eta_upper"][i, j] = propulsive_efficiency(r.upper.CT, r.upper.CP, lam)
            arrs["eta_lower"][i, j] = propulsive_efficiency(r.lower.CT, r.lower.CP, lam)
            arrs["eta_composite"][i, j] = composite_efficiency(r.upper.CT, r.lower.CT, r.CP, lam)
            arrs["FM_thrust_sharing"][i, j] = figure_of_merit_thrust_sharing(r.upper.CT, r.lower.CT, r.CP)
            arrs["FM_coleman"][i, j] = figure_of_merit_coleman(r.CT, r.CP)
            arrs["FM_upper"][i, j] = figure_of_merit(r.upper.CT, r.upper.CP)
            arrs["FM_lower"][i, j] = figure_of_merit(r.lower.CT, r.lower.CP)
            arrs["stalled_fraction"][i, j] = _stalled_fraction(r, stall_fn)
    return AxialMap(th, li, **arrs, torque_balanced=tb, message=msg)


@dataclass(frozen=True)
class IsolatedMap:
    """Isolated-rotor performance over collectives and tip speed ratios (NaN for negative thrust).

    Arrays indexed [i_collective, j_ratio].

    Parameters
    ----------
    collective : numpy.ndarray
        Collectives [rad].
    climb_ratio : numpy.ndarray
        lambda_inf values [-].
    CT : numpy.ndarray
        Thrust coefficient [-].
    CP : numpy.ndarray
        Power coefficient [-].
    eta : numpy.ndarray
        Propulsive efficiency [-].
    """

    collective: np.ndarray
    climb_ratio: np.ndarray
    CT: np.ndarray
    CP: np.ndarray
    eta: np.ndarray

    def rows(self):
        """Return the map as a CSV table: ``(header, rows)``, collectives in degrees."""
        header = ["collective_deg", "climb_ratio", "CT", "CP", "eta"]
        rows = [[math.degrees(self.collective[i]), float(self.climb_ratio[j]), float(self.CT[i, j]),
                 float(self.CP[i, j]), float(self.eta[i, j])]
                for i in range(self.collective.size) for j in range(self.climb_ratio.size)]
        return header, rows


def isolated_map(rotor: Rotor, operating_for: Callable[[float], OperatingPoint], collectives: Sequence[float],
                 climb_ratios: Sequence[float], settings: BEMTSettings = BEMTSettings()) -> IsolatedMap:
    """The rotor alone (e.g. the upper rotor of a coaxial, Figs. 38-39) at fixed collectives.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    operating_for : callable
        ``operating_for(lambda_inf) -> OperatingPoint``.
    collectives : sequence of float
        Collectives [rad].
    climb_ratios : sequence of float
        lambda_inf values [-].
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``).

    Returns
    -------
    IsolatedMap
    """
    if not isinstance(rotor, Rotor):
        raise InputError("rotor", rotor, "a coaxrotor.Rotor")
    prep = prepare_rotor(rotor, settings)
    th = np.asarray(collectives, dtype=float)
    li = np.asarray(climb_ratios, dtype=float)
    CT = np.full((th.size, li.size), np.nan)
    CP = CT.copy()
    eta = CT.copy()
    for i, t in enumerate(th):
        for j, lam in enumerate(li):
            r = solve_rotor(prep, operating_for(float(lam)), float(t), settings)
            if not r.converged or r.CT <= 0:
                continue
            CT[i, j], CP[i, j] = r.CT, r.CP
            eta[i, j] = propulsive_efficiency(r.CT, r.CP, lam)
    return IsolatedMap(th, li, CT, CP, eta)
