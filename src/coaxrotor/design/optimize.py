"""Multi-point gradient optimisation of a coaxial proprotor (beyond the paper).

The paper's hybrid blade averages two point designs; here the pitch and chord of both rotors are
optimised together for several flight conditions at once.

Design variables (:class:`Parameterisation`): on each rotor the twist (pitch relative to r = 0.75)
and the chord, each a clamped cubic B-spline over the lifting span with a few coefficients
(smooth, manufacturable), plus the upper and lower collectives of every condition (each condition
is flown at its own trim). Bounds: twist coefficients within +-``twist_limit``; chord coefficients
between ``chord_min`` and ``chord_max`` times the reference chord (a B-spline lies inside the
range of its coefficients, so the chord does too).

Objective: maximise sum_i w_i m_i / sum_i w_i over the conditions, m_i one of "FM" (Eq. 30,
thrust-sharing figure of merit, for hover), "eta" (Eq. 31, propulsive efficiency) or "composite"
(Eq. 35, composite efficiency).

Constraints at every condition: system thrust CTu + CTl = CT_i and torque balance CQu = CQl
(equalities); on every annulus of both rotors the section lift below Cl_max - margin, imposed as
alpha <= alpha_lim(M), the angle of attack at which the section's attached-flow lift reaches
Cl_max - margin at the local Mach number (equivalent to cl <= Cl_max - margin below stall and,
unlike a constraint on cl itself, not satisfied again past stall where the lift falls); these are
aggregated over groups of 10 adjacent annuli by Kreisselmeier-Steinhauser functions (conservative
by at most 0.33 deg), which keeps SLSQP's subproblem small. Each rotor carries at least 5 % of the
thrust (no windmilling rotor); optionally the chord is non-increasing from root to tip. The
thrust-weighted solidity of each rotor is held at the reference value (or only the net solidity
when ``solidity_split`` is on), so designs compare at the same blade area.

Gradients are exact (:mod:`coaxrotor.design.sensitivity`: implicit differentiation of the BEMT
annulus equations and the chain rule through the upper slipstream); SLSQP (scipy) solves the
problem. Every evaluation is checked for feasibility and the best feasible design is kept, so an
optimiser failure or an infeasible request still returns the best feasible point found, with the
reason in ``message``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy.interpolate import BSpline
from scipy.optimize import minimize

from .._validation import InputError, choice, finite_float, in_range, positive_int
from ..airfoils import AnalyticSection
from ..bemt import BEMTSettings
from ..bemt.solver import RotorAir, prepare_coaxial
from ..geometry import DEFAULT_WAKE_CONTRACTION, Blade, CoaxialRotor, Rotor
from ..metrics import composite_efficiency, figure_of_merit_thrust_sharing, propulsive_efficiency
from ..operating import OperatingPoint, require_equal_rotor_speeds
from .ideal import REFERENCE_RADIUS
from .sensitivity import coaxial_sensitivities

METRICS = ("FM", "eta", "composite")
SQRT2 = math.sqrt(2.0)
MIN_THRUST_SHARE = 0.05  # each rotor carries at least 5 % of the required system thrust
KS_GROUP_SIZE = 10  # annuli per aggregated lift-limit constraint
KS_RHO = 400.0  # [1/rad] KS aggregation parameter


# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DesignCondition:
    """One flight condition of a multi-point design.

    Parameters
    ----------
    name : str
        Label.
    CT : float
        Required system thrust coefficient CTu + CTl [-] (one rotor's disk area; > 0).
    operating : OperatingPoint
        Rotor speed (both rotors at one speed), air and axial speed.
    metric : str, optional
        ``"FM"`` (Eq. 30; default), ``"eta"`` (Eq. 31; needs an axial speed) or ``"composite"`` (Eq. 35).
    weight : float, optional
        Weight in the objective (> 0; default 1).
    wake_contraction : float, optional
        r_c [-] at this condition (default 0.82; the paper: 0.82 in hover, 0.95 in axial flight).
    """

    name: str
    CT: float
    operating: OperatingPoint
    metric: str = "FM"
    weight: float = 1.0
    wake_contraction: float = DEFAULT_WAKE_CONTRACTION

    def __post_init__(self):
        if not isinstance(self.operating, OperatingPoint):
            raise InputError(f"condition {self.name!r}: operating", self.operating, "a coaxrotor.OperatingPoint")
        require_equal_rotor_speeds(self.operating, f"the design optimiser (condition {self.name!r})")
        v = finite_float(f"condition {self.name!r}: CT", self.CT)
        if not v > 0:
            raise InputError(f"condition {self.name!r}: CT", self.CT, "a positive thrust coefficient")
        choice(f"condition {self.name!r}: metric", self.metric, METRICS)
        w = finite_float(f"condition {self.name!r}: weight", self.weight)
        if not w > 0:
            raise InputError(f"condition {self.name!r}: weight", self.weight, "a positive weight")
        in_range(f"condition {self.name!r}: wake_contraction", self.wake_contraction, 0.0, 1.0, low_open=True)
        if self.metric == "eta" and not self.operating.climb_speed > 0:
            raise InputError(f"condition {self.name!r}: metric", self.metric,
                             "'FM' or 'composite' at zero axial speed (the propulsive efficiency is zero in hover)")


@dataclass(frozen=True)
class Parameterisation:
    """Smooth low-dimensional blade description (see the module docstring).

    Parameters
    ----------
    n_twist : int, optional
        B-spline coefficients of each rotor's twist (>= 4; default 8).
    n_chord : int, optional
        B-spline coefficients of each rotor's chord (>= 4; default 6).
    twist_limit : float, optional
        Bound on the twist coefficients, +-[rad] (default 60 deg).
    chord_min : float, optional
        Lower bound on the chord coefficients, times the reference chord [-] (default 0.4).
    chord_max : float, optional
        Upper bound on the chord coefficients, times the reference chord [-] (default 2.5).
    collective_range : tuple of float, optional
        Bounds of the collectives [rad] (default -20 .. 85 deg).
    solidity_split : bool, optional
        Hold only the net solidity, letting it split between the rotors (default False: each rotor's).
    monotone_chord : bool, optional
        Constrain the chord coefficients to be non-increasing from root to tip, which makes the chord
        itself non-increasing: a tapered, manufacturable planform (default True).
    """

    n_twist: int = 8
    n_chord: int = 6
    twist_limit: float = math.radians(60.0)
    chord_min: float = 0.4
    chord_max: float = 2.5
    collective_range: tuple = (math.radians(-20.0), math.radians(85.0))
    solidity_split: bool = False
    monotone_chord: bool = True

    def __post_init__(self):
        for name in ("n_twist", "n_chord"):
            v = positive_int(name, getattr(self, name))
            if v < 4:
                raise InputError(name, v, "at least 4 coefficients (cubic B-spline)")
        in_range("twist_limit", self.twist_limit, 0.0, math.pi / 2, low_open=True)
        in_range("chord_min", self.chord_min, 0.0, 10.0, low_open=True)
        in_range("chord_max", self.chord_max, 0.0, 10.0, low_open=True)
        if not self.chord_max > self.chord_min:
            raise InputError("chord_max", self.chord_max, f"a value above chord_min = {self.chord_min}")
        lo, hi = self.collective_range
        if not (-math.pi / 2 <= lo < hi <= math.pi / 2):
            raise InputError("collective_range", self.collective_range, "an increasing pair inside (-90, 90) deg")


def _basis(x: np.ndarray, a: float, b: float, n: int) -> np.ndarray:
    """Clamped cubic B-spline basis on [a, b] with n coefficients, evaluated at x (len(x) x n)."""
    k = 3
    inner = np.linspace(a, b, n - k + 1)
    t = np.concatenate([[a] * k, inner, [b] * k])
    xx = np.clip(np.asarray(x, dtype=float), a, b)
    out = np.empty((xx.size, n))
    for i in range(n):
        c = np.zeros(n)
        c[i] = 1.0
        out[:, i] = BSpline(t, c, k, extrapolate=False)(xx)
    out[np.isnan(out)] = 0.0
    # the right end of a clamped spline: the last basis function is 1 at b
    out[xx >= b, :] = 0.0
    out[xx >= b, -1] = 1.0
    return out


@dataclass(frozen=True)
class BladeGeometry:
    """Pitch relative to 0.75 R and chord of both rotors at stations r.

    Parameters
    ----------
    r : numpy.ndarray
        Stations r = y/R [-].
    twist_upper : numpy.ndarray
        Upper-rotor twist (pitch relative to 0.75 R) [rad].
    twist_lower : numpy.ndarray
        Lower-rotor twist [rad].
    chord_upper : numpy.ndarray
        Upper-rotor chord [m].
    chord_lower : numpy.ndarray
        Lower-rotor chord [m].
    """

    r: np.ndarray
    twist_upper: np.ndarray
    twist_lower: np.ndarray
    chord_upper: np.ndarray
    chord_lower: np.ndarray


@dataclass(frozen=True)
class ConditionPerformance:
    """A design at one condition, trimmed by the package's standard trim (:func:`condition_performance`).

    Parameters
    ----------
    name : str
        The condition.
    metric : str
        Its metric name.
    value : float
        The metric [-] (NaN where no valid torque-balanced, positive-thrust point exists).
    CT : float
        System thrust coefficient [-].
    CT_upper : float
        Upper-rotor thrust coefficient [-].
    CT_lower : float
        Lower-rotor thrust coefficient [-].
    CP : float
        System power coefficient [-].
    torque_imbalance : float
        (CQu - CQl) / CQu [-].
    FM : float
        Eq. 30 [-] (NaN in axial flight).
    eta : float
        Eq. 31 [-].
    eta_composite : float
        Eq. 35 [-].
    collective_upper : float
        Upper collective [rad].
    collective_lower : float
        Lower collective [rad].
    min_stall_margin : float
        Smallest alpha_lim - alpha over the stations [rad] (< 0: beyond Cl_max - margin).
    converged : bool
        The trim converged.
    message : str
        The trim's message.
    """

    name: str
    metric: str
    value: float  # the metric
    CT: float
    CT_upper: float
    CT_lower: float
    CP: float
    torque_imbalance: float  # (CQu - CQl) / CQu
    FM: float  # Eq. 30 (nan in axial flight)
    eta: float  # Eq. 31
    eta_composite: float  # Eq. 35
    collective_upper: float
    collective_lower: float
    min_stall_margin: float  # min over stations of alpha_lim - alpha [rad] (< 0: beyond Cl_max - margin)
    converged: bool
    message: str


@dataclass(frozen=True)
class OptimisationResult:
    """Outcome of :func:`optimise`.

    Parameters
    ----------
    coaxial : CoaxialRotor
        The best feasible design (or, when none was feasible, the least infeasible one).
    geometry : BladeGeometry
        Its twist and chord at the annuli.
    objective : float
        Weighted mean metric of the design [-] (standard trim).
    performance : tuple of ConditionPerformance
        The design at each condition, trimmed by the package's standard trim.
    start_objective : float
        The same for the starting design.
    start_performance : tuple of ConditionPerformance
        The starting design at each condition.
    feasible : bool
        The design meets every constraint.
    converged : bool
        SLSQP converged to a feasible point.
    message : str
        ``"converged"``, or what happened.
    n_iterations : int
        SLSQP iterations.
    n_evaluations : int
        Problem evaluations.
    residual : float
        Largest scaled constraint violation of the returned design.
    history : tuple
        (objective, violation) per SLSQP iteration.
    wall_time : float
        Wall time [s].
    x : numpy.ndarray
        The design vector.
    """

    coaxial: CoaxialRotor
    geometry: BladeGeometry
    objective: float
    performance: tuple
    start_objective: float
    start_performance: tuple
    feasible: bool
    converged: bool
    message: str
    n_iterations: int
    n_evaluations: int
    residual: float  # largest scaled constraint violation of the returned design
    history: tuple  # (objective, violation) per SLSQP iteration
    wall_time: float
    x: np.ndarray


# ---------------------------------------------------------------------------------------------
def _alpha_limit_table(section, cl_limit: float):
    """alpha(M) at which the section's lift first reaches ``cl_limit`` (attached branch), on a
    Mach grid; returns (mach grid, alpha_lim) for np.interp."""
    mach = np.linspace(0.0, 0.95, 39)
    alpha = np.radians(np.linspace(-5.0, 45.0, 5001))
    lim = np.empty(mach.size)
    for i, m in enumerate(mach):
        cl = np.asarray(section.evaluate(alpha, None, float(m)).cl)
        above = np.nonzero(cl >= cl_limit)[0]
        if above.size == 0:
            lim[i] = alpha[int(np.argmax(cl))]
        else:
            k = int(above[0])
            if k == 0:
                lim[i] = alpha[0]
            else:
                c0, c1 = cl[k - 1], cl[k]
                lim[i] = alpha[k - 1] + (cl_limit - c0) / (c1 - c0) * (alpha[k] - alpha[k - 1])
    return mach, lim


def _section_of(blade: Blade):
    if isinstance(blade.section, (list, tuple)) or (callable(blade.section) and not hasattr(blade.section, "evaluate")):
        raise InputError("blade.section", blade.section, "one section model for the whole blade (optimiser)")
    return blade.section


class Problem:
    """A multi-point design problem (see :func:`optimise`).

    Evaluates the objective, the constraints and their exact gradients at a design vector.

    Parameters
    ----------
    template : CoaxialRotor
        Planform family (radius, blades, root cut-out, one section per blade) of both rotors.
    conditions : sequence of DesignCondition
        The flight conditions.
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``; no swirl).
    parameterisation : Parameterisation, optional
        The blade description.
    solidity : float, optional
        Thrust-weighted solidity per rotor to hold [-] (default: the template's mean).
    cl_max : float, optional
        Maximum lift coefficient [-] (default: the section's).
    cl_margin : float, optional
        Lift limit cl <= cl_max - cl_margin [-] (default 0.1).
    """

    def __init__(self, template: CoaxialRotor, conditions: Sequence[DesignCondition],
                 settings: BEMTSettings = BEMTSettings(), parameterisation: Parameterisation = Parameterisation(),
                 solidity: float | None = None, cl_max: float | None = None, cl_margin: float = 0.1):
        if not isinstance(template, CoaxialRotor):
            raise InputError("template", template, "a coaxrotor.CoaxialRotor")
        conditions = tuple(conditions)
        if not conditions:
            raise InputError("conditions", conditions, "at least one DesignCondition")
        for c in conditions:
            if not isinstance(c, DesignCondition):
                raise InputError("conditions", c, "DesignCondition objects")
        if not isinstance(parameterisation, Parameterisation):
            raise InputError("parameterisation", parameterisation, "a Parameterisation")
        if settings.swirl:
            raise InputError("settings.swirl", settings.swirl, "false for the optimiser")
        bu, bl = template.upper.blade, template.lower.blade
        if not math.isclose(bu.root_cutout, bl.root_cutout) or bu.n_blades != bl.n_blades:
            raise InputError("template", "rotors", "the same root cut-out and blade count on both rotors")
        self.template = template
        self.conditions = conditions
        self.settings = settings
        self.par = parameterisation
        self.section = _section_of(bu)
        _section_of(bl)
        if cl_max is None:
            cl_max = getattr(self.section, "cl_max", None)
            if cl_max is None or cl_max >= 5.0:
                raise InputError("cl_max", cl_max, "a maximum lift coefficient (the section has no stall limit)")
        self.cl_max = float(cl_max)
        self.cl_margin = in_range("cl_margin", cl_margin, 0.0, 1.0)
        self.mach_grid, self.alpha_lim = _alpha_limit_table(self.section, self.cl_max - self.cl_margin)
        self.dalpha_lim = np.gradient(self.alpha_lim, self.mach_grid)
        # discretisation
        self.prep = prepare_coaxial(template, settings)
        self.r = self.prep.upper.r
        self.n = self.r.size
        r0 = bu.root_cutout
        self.r0 = r0
        P = self.par
        self.Bt = _basis(self.r, r0, 1.0, P.n_twist)
        self.Bt = self.Bt - _basis(np.array([REFERENCE_RADIUS]), r0, 1.0, P.n_twist)
        self.Bc = _basis(self.r, r0, 1.0, P.n_chord)
        self.nb = bu.n_blades
        self.radius = bu.radius
        sig_ref = solidity if solidity is not None else 0.5 * (bu.solidity + bl.solidity)
        self.solidity = in_range("solidity", sig_ref, 0.0, 1.0, low_open=True)
        self.c_ref = self.solidity * math.pi * self.radius / self.nb
        # thrust-weighted solidity functional (as Blade.solidity of the exported blade, whose chord
        # is held constant inboard of the root cut-out)
        xs = np.linspace(r0, 1.0, 2001)
        Bx = _basis(xs, r0, 1.0, P.n_chord) * xs[:, None] ** 2
        integ = 3.0 * np.sum(0.5 * (Bx[1:] + Bx[:-1]) * np.diff(xs)[:, None], axis=0)
        integ += _basis(np.array([r0]), r0, 1.0, P.n_chord)[0] * r0**3
        self.sigma_functional = self.nb * self.c_ref / (math.pi * self.radius) * integ
        # variable layout
        nt, nc = P.n_twist, P.n_chord
        self.sl = {"tu": slice(0, nt), "cu": slice(nt, nt + nc), "tl": slice(nt + nc, 2 * nt + nc),
                   "cl": slice(2 * nt + nc, 2 * nt + 2 * nc)}
        self.n_shape = 2 * nt + 2 * nc
        self.n_x = self.n_shape + 2 * len(conditions)
        self.airs = [RotorAir(c.operating, self.radius) for c in conditions]
        self.guesses = [None] * len(conditions)
        self.cq_scale = None
        self._cache_key = None
        self._cache = None
        self.n_evaluations = 0
        self.best = None  # (objective, x) of the best feasible evaluation
        self.least = None  # (violation, x) of the least infeasible evaluation
        self.feasibility_tolerance = 1e-6
        # lift-limit constraints aggregated over groups of adjacent annuli (see _ks_groups)
        edges = np.linspace(0, self.n, max(1, self.n // KS_GROUP_SIZE) + 1).round().astype(int)
        self.groups = [np.arange(a, b) for a, b in zip(edges[:-1], edges[1:]) if b > a]
        self.floors = None  # per-condition lower bounds on the metric (require_improvement)

    # ---- variables ------------------------------------------------------------------------------
    def bounds(self):
        """Return the (low, high) bounds of every design variable."""
        P = self.par
        b = []
        b += [(-P.twist_limit, P.twist_limit)] * P.n_twist + [(P.chord_min, P.chord_max)] * P.n_chord
        b += [(-P.twist_limit, P.twist_limit)] * P.n_twist + [(P.chord_min, P.chord_max)] * P.n_chord
        b += [P.collective_range] * (2 * len(self.conditions))
        return b

    def geometry(self, x) -> BladeGeometry:
        """Return the twist [rad] and chord [m] of both rotors at the annuli for a design vector.

        Parameters
        ----------
        x : array_like
            Design vector.

        Returns
        -------
        BladeGeometry
        """
        x = np.asarray(x, dtype=float)
        return BladeGeometry(self.r, self.Bt @ x[self.sl["tu"]], self.Bt @ x[self.sl["tl"]],
                             self.c_ref * (self.Bc @ x[self.sl["cu"]]), self.c_ref * (self.Bc @ x[self.sl["cl"]]))

    def collectives(self, x, i):
        """Return the (upper, lower) collectives [rad] of condition ``i`` in the design vector.

        Parameters
        ----------
        x : array_like
            Design vector.
        i : int
            Condition index.
        """
        k = self.n_shape + 2 * i
        return float(x[k]), float(x[k + 1])

    def fit(self, twist_upper, twist_lower, chord_upper, chord_lower, collectives) -> np.ndarray:
        """Least-squares design vector for given station twist, chord and collectives.

        Clipped to the bounds.

        Parameters
        ----------
        twist_upper : numpy.ndarray
            Upper-rotor twist relative to 0.75 R [rad] at the annuli.
        twist_lower : numpy.ndarray
            Lower-rotor twist [rad].
        chord_upper : numpy.ndarray
            Upper-rotor chord [m].
        chord_lower : numpy.ndarray
            Lower-rotor chord [m].
        collectives : sequence of (float, float)
            (upper, lower) collective [rad] per condition.

        Returns
        -------
        numpy.ndarray
            The design vector.
        """
        x = np.zeros(self.n_x)
        x[self.sl["tu"]] = np.linalg.lstsq(self.Bt, twist_upper, rcond=None)[0]
        x[self.sl["tl"]] = np.linalg.lstsq(self.Bt, twist_lower, rcond=None)[0]
        x[self.sl["cu"]] = np.linalg.lstsq(self.Bc, np.asarray(chord_upper) / self.c_ref, rcond=None)[0]
        x[self.sl["cl"]] = np.linalg.lstsq(self.Bc, np.asarray(chord_lower) / self.c_ref, rcond=None)[0]
        for i, (cu, cl) in enumerate(collectives):
            x[self.n_shape + 2 * i] = cu
            x[self.n_shape + 2 * i + 1] = cl
        lo = np.array([b[0] for b in self.bounds()])
        hi = np.array([b[1] for b in self.bounds()])
        return np.clip(x, lo, hi)

    # ---- evaluation ------------------------------------------------------------------------------
    def evaluate(self, x):
        """Evaluate objective, constraints and their gradients at ``x`` (cached for the last x).

        Parameters
        ----------
        x : array_like
            Design vector.

        Returns
        -------
        tuple
            ``(objective, grad, eq, eq_jac, ineq, ineq_jac, per-condition data, violation)``: the objective
            is minus the weighted mean metric; constraints as SLSQP takes them (eq = 0, ineq >= 0).
        """
        x = np.asarray(x, dtype=float)
        key = x.tobytes()
        if key == self._cache_key:
            return self._cache
        self.n_evaluations += 1
        g = self.geometry(x)
        nx = self.n_x
        n = self.n
        Z = np.zeros((n, nx))
        Jtu = Z.copy()
        Jtu[:, self.sl["tu"]] = self.Bt
        Jtl = Z.copy()
        Jtl[:, self.sl["tl"]] = self.Bt
        Jcu = Z.copy()
        Jcu[:, self.sl["cu"]] = self.c_ref * self.Bc
        Jcl = Z.copy()
        Jcl[:, self.sl["cl"]] = self.c_ref * self.Bc
        wsum = sum(c.weight for c in self.conditions)
        obj = 0.0
        grad = np.zeros(nx)
        eqs, eq_j, ins, in_j, data = [], [], [], [], []
        for i, (c, air) in enumerate(zip(self.conditions, self.airs)):
            cu, cl = self.collectives(x, i)
            ku = self.n_shape + 2 * i
            Jtu_i = Jtu.copy()
            Jtu_i[:, ku] = 1.0
            Jtl_i = Jtl.copy()
            Jtl_i[:, ku + 1] = 1.0
            s = coaxial_sensitivities(self.prep, air, cu + g.twist_upper, g.chord_upper, cl + g.twist_lower,
                                      g.chord_lower, Jtu_i, Jcu, Jtl_i, Jcl, self.settings, c.wake_contraction,
                                      self.guesses[i])
            self.guesses[i] = (s.out_upper[0].copy(), s.out_lower[0].copy())
            u, lo = s.upper, s.lower
            CP = u.CQ + lo.CQ
            dCP = u.dCQ + lo.dCQ
            li = air.climb_ratio
            m, dm = _metric(c.metric, u.CT, lo.CT, u.dCT, lo.dCT, CP, dCP, li)
            obj -= c.weight * m / wsum
            grad -= c.weight * dm / wsum
            if self.cq_scale is None or len(self.cq_scale) <= i:
                self.cq_scale = (self.cq_scale or []) + [max(0.5 * abs(CP), 1e-8)]
            qs = self.cq_scale[i]
            eqs += [(u.CT + lo.CT) / c.CT - 1.0, (u.CQ - lo.CQ) / qs]
            eq_j += [(u.dCT + lo.dCT) / c.CT, (u.dCQ - lo.dCQ) / qs]
            for rs in (u, lo):
                lim = np.interp(rs.mach, self.mach_grid, self.alpha_lim)
                dlim = np.interp(rs.mach, self.mach_grid, self.dalpha_lim)
                gv, gj = _ks_groups(rs.alpha - lim, rs.dalpha - dlim[:, None] * rs.dmach, self.groups)
                ins.append(-gv)
                in_j.append(-gj)
            data.append((s, m))
            if self.floors is not None:
                ins.append(np.array([m - self.floors[i]]))
                in_j.append(dm[None, :])
            # both rotors keep a positive share of the thrust (no windmilling rotor)
            ins.append(np.array([u.CT / c.CT - MIN_THRUST_SHARE, lo.CT / c.CT - MIN_THRUST_SHARE]))
            in_j.append(np.vstack([u.dCT / c.CT, lo.dCT / c.CT]))
        # solidity
        fu = self.sigma_functional @ x[self.sl["cu"]]
        fl = self.sigma_functional @ x[self.sl["cl"]]
        ju = np.zeros(nx)
        ju[self.sl["cu"]] = self.sigma_functional
        jl = np.zeros(nx)
        jl[self.sl["cl"]] = self.sigma_functional
        eqs.append((fu + fl) / (2 * self.solidity) - 1.0)
        eq_j.append((ju + jl) / (2 * self.solidity))
        if not self.par.solidity_split:
            eqs.append((fu - fl) / self.solidity)
            eq_j.append((ju - jl) / self.solidity)
        if self.par.monotone_chord:
            nc = self.par.n_chord
            for rot in ("cu", "cl"):
                st0 = self.sl[rot].start
                Dk = np.zeros((nc - 1, nx))
                for k in range(nc - 1):
                    Dk[k, st0 + k] = 1.0
                    Dk[k, st0 + k + 1] = -1.0
                ins.append(Dk @ x)
                in_j.append(Dk)
        eq = np.array(eqs)
        eqJ = np.vstack(eq_j)
        ineq = np.concatenate(ins)
        ineqJ = np.vstack(in_j)
        viol = max(float(np.max(np.abs(eq))), float(max(0.0, -np.min(ineq))))
        if all(s.converged for s, _ in data):
            if viol <= self.feasibility_tolerance:
                if self.best is None or obj < self.best[0]:
                    self.best = (obj, x.copy())
            if self.least is None or viol < self.least[0]:
                self.least = (viol, x.copy())
        res = (obj, grad, eq, eqJ, ineq, ineqJ, data, viol)
        self._cache_key, self._cache = key, res
        return res

    # ---- export ----------------------------------------------------------------------------------
    def coaxial(self, x) -> CoaxialRotor:
        """Return the design as a CoaxialRotor.

        Twist and chord are tabulated at the root cut-out, the annulus midpoints and the tip (exact at
        the annuli of the same discretisation).

        Parameters
        ----------
        x : array_like
            Design vector.

        Returns
        -------
        CoaxialRotor
        """
        st = np.concatenate([[self.r0], self.r, [1.0]])
        x = np.asarray(x, dtype=float)
        Bt = _basis(st, self.r0, 1.0, self.par.n_twist) - _basis(np.array([REFERENCE_RADIUS]), self.r0, 1.0,
                                                                  self.par.n_twist)
        Bc = _basis(st, self.r0, 1.0, self.par.n_chord)
        tu, tl = Bt @ x[self.sl["tu"]], Bt @ x[self.sl["tl"]]
        cu, cl = self.c_ref * (Bc @ x[self.sl["cu"]]), self.c_ref * (Bc @ x[self.sl["cl"]])
        t = self.template

        def blade(b, tw, ch):
            return Blade(radius=b.radius, n_blades=b.n_blades, chord=ch, twist=tw, root_cutout=b.root_cutout,
                         section=b.section, stations=st)

        return CoaxialRotor(Rotor(blade(t.upper.blade, tu, cu), t.upper.rotation),
                            Rotor(blade(t.lower.blade, tl, cl), t.lower.rotation), t.separation, t.wake_contraction,
                            t.index_angle)


def _ks_groups(g, dg, groups):
    """Kreisselmeier-Steinhauser aggregate of g (n,) over each group of annuli, with its gradient:
    KS = max g + ln(sum exp(rho (g - max g))) / rho >= max g, conservative by at most
    ln(group size) / rho (0.33 deg of angle of attack for 10 annuli and rho = 400 / rad)."""
    vals = np.empty(len(groups))
    jac = np.empty((len(groups), dg.shape[1]))
    for k, idx in enumerate(groups):
        gk = g[idx]
        m = float(np.max(gk))
        e = np.exp(KS_RHO * (gk - m))
        se = float(np.sum(e))
        vals[k] = m + math.log(se) / KS_RHO
        jac[k] = (e / se) @ dg[idx]
    return vals, jac


def _metric(metric, ctu, ctl, dctu, dctl, CP, dCP, li):
    """Value and gradient of a condition's metric (Eqs. 30, 31, 35)."""
    cu, cl = max(ctu, 0.0), max(ctl, 0.0)
    if metric == "FM":
        num = cu**1.5 + cl**1.5
        dnum = 1.5 * math.sqrt(cu) * dctu + 1.5 * math.sqrt(cl) * dctl
        m = num / (SQRT2 * CP)
        return m, dnum / (SQRT2 * CP) - m * dCP / CP
    if metric == "eta":
        ct = ctu + ctl
        m = ct * li / CP
        return m, li * (dctu + dctl) / CP - m * dCP / CP

    def pid(c):
        s = math.sqrt(li * li + 2 * c)
        return c * (0.5 * s - 0.5 * li), 0.5 * s - 0.5 * li + c / (2 * s) if s > 0 else 0.0

    pu, dpu = pid(cu)
    pl, dpl = pid(cl)
    num = (ctu + ctl) * li + pu + pl
    dnum = li * (dctu + dctl) + dpu * dctu + dpl * dctl
    m = num / CP
    return m, dnum / CP - m * dCP / CP


# ---------------------------------------------------------------------------------------------
def condition_performance(coaxial: CoaxialRotor, condition: DesignCondition, settings: BEMTSettings,
                          alpha_limit=None) -> ConditionPerformance:
    """A design at one condition, trimmed by the package's standard trim, with the condition's metric.

    Torque balance at the required thrust.

    Parameters
    ----------
    coaxial : CoaxialRotor
        The design.
    condition : DesignCondition
        The condition (its r_c is applied).
    settings : BEMTSettings
        BEMT settings.
    alpha_limit : tuple, optional
        ``(mach grid, alpha_lim [rad])`` for the stall margin (None: NaN margin).

    Returns
    -------
    ConditionPerformance
    """
    from ..trim import trim_coaxial

    res = trim_coaxial(coaxial.with_wake_contraction(condition.wake_contraction), condition.operating, condition.CT,
                       "torque-balance", settings)
    li = res.climb_ratio
    fm = float(figure_of_merit_thrust_sharing(res.upper.CT, res.lower.CT, res.CP)) if li == 0 else math.nan
    eta = float(propulsive_efficiency(res.CT, res.CP, li))
    comp = float(composite_efficiency(res.upper.CT, res.lower.CT, res.CP, li))
    val = {"FM": fm, "eta": eta, "composite": comp}[condition.metric]
    if not res.converged or res.upper.CT <= 0 or res.lower.CT <= 0:
        val = math.nan  # no valid torque-balanced, positive-thrust operating point
    margin = math.nan
    if alpha_limit is not None:
        mach, lim = alpha_limit
        margin = float(min(np.min(np.interp(rr.mach, mach, lim) - rr.angle_of_attack) for rr in (res.upper, res.lower)))
    return ConditionPerformance(condition.name, condition.metric, val, res.CT, res.upper.CT, res.lower.CT, res.CP,
                                res.torque_imbalance / max(abs(res.upper.CQ), 1e-14), fm, eta, comp,
                                res.upper.collective, res.lower.collective, margin, res.converged, res.message)


def objective_of(performances, conditions) -> float:
    """Return the weighted mean of the conditions' metrics, sum w_i m_i / sum w_i [-].

    Parameters
    ----------
    performances : sequence of ConditionPerformance
        One per condition.
    conditions : sequence of DesignCondition
        Their weights.
    """
    wsum = sum(c.weight for c in conditions)
    return sum(c.weight * p.value for p, c in zip(performances, conditions)) / wsum


def optimise(template: CoaxialRotor, conditions: Sequence[DesignCondition], start: CoaxialRotor,
             settings: BEMTSettings = BEMTSettings(), parameterisation: Parameterisation = Parameterisation(), *,
             solidity: float | None = None, cl_max: float | None = None, cl_margin: float = 0.1,
             max_iterations: int = 150, tolerance: float = 1e-9, require_improvement: bool = False,
             progress: Callable[[int, float, float], None] | None = None) -> OptimisationResult:
    """Multi-point optimisation of twist and chord of both rotors (see the module docstring).

    Parameters
    ----------
    template : CoaxialRotor
        Planform family (radius, blades, root cut-out, sections) of both rotors.
    conditions : sequence of DesignCondition
        The flight conditions with their required thrust, metric and weight.
    start : CoaxialRotor
        A starting design (e.g. the paper's hybrid blade); its twist and chord are fitted to the
        parameterisation and each condition trimmed for the starting collectives.
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``; no swirl).
    parameterisation : Parameterisation, optional
        The blade description (default ``Parameterisation()``).
    solidity : float, optional
        Thrust-weighted solidity per rotor to hold [-] (default: the template's mean).
    cl_max : float, optional
        Maximum lift coefficient [-] (default: the section's).
    cl_margin : float, optional
        The lift limit is cl <= cl_max - cl_margin (default 0.1).
    max_iterations : int, optional
        SLSQP iterations (default 150).
    tolerance : float, optional
        SLSQP's ``ftol`` (default 1e-9).
    require_improvement : bool, optional
        Also constrain every condition's metric to be at least the start design's (a Pareto
        improvement on every condition rather than only on the weighted sum). Default False.
    progress : callable, optional
        Called as ``progress(iteration, objective, constraint violation)`` after every SLSQP iteration
        (the CLI shows it with tqdm); physics code does not print.

    Returns
    -------
    OptimisationResult
    """
    t0 = time.perf_counter()
    prob = Problem(template, conditions, settings, parameterisation, solidity, cl_max, cl_margin)
    positive_int("max_iterations", max_iterations)
    if not isinstance(start, CoaxialRotor):
        raise InputError("start", start, "a coaxrotor.CoaxialRotor (e.g. the hybrid design)")
    # start: fit the start's twist and chord, trim each condition for its collectives
    r = prob.r
    sb_u, sb_l = start.upper.blade, start.lower.blade
    tw_u = sb_u.twist_at(r) - float(sb_u.twist_at(np.array([REFERENCE_RADIUS]))[0])
    tw_l = sb_l.twist_at(r) - float(sb_l.twist_at(np.array([REFERENCE_RADIUS]))[0])
    x_fit = prob.fit(tw_u, tw_l, sb_u.chord_at(r), sb_l.chord_at(r), [(0.2, 0.2)] * len(conditions))
    start_fit = prob.coaxial(x_fit)
    alpha_tab = (prob.mach_grid, prob.alpha_lim)
    start_perf = tuple(condition_performance(start, c, settings, alpha_tab) for c in conditions)
    fit_perf = [condition_performance(start_fit, c, settings, alpha_tab) for c in conditions]
    for i, p in enumerate(fit_perf):
        # collectives of the fitted blade: the start blade's twist is referred to 0.75R like ours
        x_fit[prob.n_shape + 2 * i] = p.collective_upper
        x_fit[prob.n_shape + 2 * i + 1] = p.collective_lower
    lo = np.array([b[0] for b in prob.bounds()])
    hi = np.array([b[1] for b in prob.bounds()])
    x0 = np.clip(x_fit, lo, hi)
    if require_improvement:
        # a start that cannot fly a condition (nan) imposes no floor there
        prob.floors = [p.value if math.isfinite(p.value) else -1.0 for p in start_perf]
    history = []
    it = [0]

    def fun(x):
        e = prob.evaluate(x)
        return e[0], e[1]

    def cb(x):
        it[0] += 1
        e = prob.evaluate(x)
        history.append((float(-e[0]), float(e[7])))
        if progress is not None:
            progress(it[0], float(-e[0]), float(e[7]))

    cons = [{"type": "eq", "fun": lambda x: prob.evaluate(x)[2], "jac": lambda x: prob.evaluate(x)[3]},
            {"type": "ineq", "fun": lambda x: prob.evaluate(x)[4], "jac": lambda x: prob.evaluate(x)[5]}]
    prob.evaluate(x0)
    try:
        sol = minimize(fun, x0, jac=True, method="SLSQP", bounds=prob.bounds(), constraints=cons, callback=cb,
                       options={"maxiter": int(max_iterations), "ftol": float(tolerance)})
        sol_x, sol_ok, sol_msg, sol_nit = sol.x, bool(sol.success), str(sol.message), int(sol.nit)
    except (ValueError, FloatingPointError, np.linalg.LinAlgError) as e:  # pragma: no cover - defensive
        sol_x, sol_ok, sol_msg, sol_nit = x0, False, f"SLSQP stopped: {e}", it[0]
    e_final = prob.evaluate(sol_x)
    if sol_ok and e_final[7] <= prob.feasibility_tolerance:
        x_best, feasible, converged = sol_x, True, True
        message = "converged"
    elif prob.best is not None:
        x_best, feasible, converged = prob.best[1], True, False
        message = (f"optimiser ended without converging ({sol_msg}); returned the best feasible design found")
    else:
        x_best = prob.least[1] if prob.least is not None else sol_x
        feasible, converged = False, False
        ev = prob.evaluate(x_best)
        message = (f"infeasible: no design met all constraints ({_worst(prob, ev)}); returned the least infeasible "
                   f"design found (largest scaled violation {ev[7]:.3g})")
    ev = prob.evaluate(x_best)
    design = prob.coaxial(x_best)
    perf = tuple(condition_performance(design, c, settings, alpha_tab) for c in conditions)
    if feasible and not all(p.converged for p in perf):
        message += "; note: the standard trim of the exported blade did not converge at " + ", ".join(
            p.name for p in perf if not p.converged)
    return OptimisationResult(design, prob.geometry(x_best), objective_of(perf, conditions), perf,
                              objective_of(start_perf, conditions), start_perf, feasible, converged, message,
                              sol_nit, prob.n_evaluations, float(ev[7]), tuple(history),
                              time.perf_counter() - t0, np.array(x_best))


def _optimise_task(shared, start):
    template, conditions, settings, parameterisation, kwargs = shared
    return optimise(template, conditions, start, settings, parameterisation, **kwargs)


def optimise_multistart(template: CoaxialRotor, conditions: Sequence[DesignCondition], starts: Sequence[CoaxialRotor],
                        settings: BEMTSettings = BEMTSettings(), parameterisation: Parameterisation = Parameterisation(),
                        *, scheduler: str | None = "synchronous", workers: int | None = None, client=None,
                        **kwargs) -> tuple[OptimisationResult, ...]:
    """:func:`optimise` from several starting designs, scheduled on the sweep engine.

    :func:`coaxrotor.sweep.runner.map_tasks`: in this process by default, ``scheduler=None`` a local
    Dask cluster, an address a cluster, or ``client``.

    Parameters
    ----------
    template : CoaxialRotor
        Planform family of both rotors.
    conditions : sequence of DesignCondition
        The flight conditions.
    starts : sequence of CoaxialRotor
        Starting designs (at least one).
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``; no swirl).
    parameterisation : Parameterisation, optional
        The blade description (default ``Parameterisation()``).
    scheduler : str or None, optional
        ``"synchronous"`` (default), None (a local Dask cluster) or a scheduler address.
    workers : int, optional
        Worker processes of a local cluster.
    client : distributed.Client, optional
        A client to use.
    **kwargs
        Passed to :func:`optimise` (not ``progress``).

    Returns
    -------
    tuple of OptimisationResult
        Best first: feasible before infeasible, then by objective.
    """
    from ..sweep.runner import map_tasks

    if not starts:
        raise InputError("starts", starts, "at least one starting design")
    kwargs.pop("progress", None)
    found = []
    map_tasks(_optimise_task, list(starts), found.append, scheduler=scheduler, workers=workers, client=client,
              shared=(template, tuple(conditions), settings, parameterisation, kwargs))
    return tuple(sorted(found, key=lambda r: (not r.feasible, -r.objective if math.isfinite(r.objective) else math.inf)))


def _worst(prob: Problem, ev) -> str:
    eq, ineq = ev[2], ev[4]
    names = []
    for c in prob.conditions:
        names += [f"thrust at {c.name}", f"torque balance at {c.name}"]
    names += ["net solidity"] + ([] if prob.par.solidity_split else ["solidity split"])
    k = int(np.argmax(np.abs(eq)))
    worst_eq = (abs(float(eq[k])), names[k])
    kk = int(np.argmin(ineq))
    n_floor = 1 if prob.floors is not None else 0
    ng = len(prob.groups)
    per_cond = 2 * ng + n_floor + 2
    ci = kk // per_cond
    k_in = kk % per_cond
    if ci >= len(prob.conditions):
        what = "non-increasing chord"
    elif k_in >= 2 * ng + n_floor:
        what = f"positive thrust on both rotors at {prob.conditions[ci].name}"
    elif k_in >= 2 * ng:
        what = f"{prob.conditions[ci].metric} at {prob.conditions[ci].name} no worse than the start"
    else:
        rot = "upper" if k_in < ng else "lower"
        idx = prob.groups[k_in % ng]
        what = (f"lift limit on the {rot} rotor at {prob.conditions[ci].name} "
                f"(r = {prob.r[idx[0]]:.2f}-{prob.r[idx[-1]]:.2f})")
    worst_in = (max(0.0, -float(ineq[kk])), what)
    w = max(worst_eq, worst_in)
    return f"worst: {w[1]}, violation {w[0]:.3g}"


START_KINDS = ("hybrid", "ideal", "template")


def starting_design(template: CoaxialRotor, conditions: Sequence[DesignCondition],
                    settings: BEMTSettings = BEMTSettings(), kind: str = "hybrid", weight: float = 0.5) -> CoaxialRotor:
    """Return a starting design for :func:`optimise`.

    The ideals use the attached-flow lift curve of analytic sections (as the paper designs).

    Parameters
    ----------
    template : CoaxialRotor
        Planform family of both rotors.
    conditions : sequence of DesignCondition
        The flight conditions.
    settings : BEMTSettings, optional
        BEMT settings (default ``BEMTSettings()``; no swirl).
    kind : str, optional
        ``"hybrid"`` (default): the paper's hybrid blade, ``weight`` x the ideal design for the first
        hover condition + (1 - weight) x the ideal design for the first axial-flight condition (the
        ideal for the only one when all conditions are of one kind); ``"ideal"``: the ideal design for
        the first condition; ``"template"``: the template's own twist and chord.
    weight : float, optional
        The hybrid's weight of the hover ideal (default 0.5).

    Returns
    -------
    CoaxialRotor
    """
    from .ideal import hybrid_design, ideal_coaxial

    choice("start", kind, START_KINDS)
    if kind == "template":
        return template
    conditions = tuple(conditions)
    sec = template.upper.blade.section
    lift = "linear" if isinstance(sec, AnalyticSection) else "section"

    def ideal(c):
        return ideal_coaxial(template, c.operating, c.CT, "torque-balance", c.wake_contraction, settings,
                             design_lift=lift)

    if kind == "ideal":
        return ideal(conditions[0]).coaxial
    hover = [c for c in conditions if c.operating.climb_speed == 0]
    axial = [c for c in conditions if c.operating.climb_speed > 0]
    if hover and axial:
        return hybrid_design(ideal(hover[0]), ideal(axial[0]), weight, hover[0].wake_contraction).coaxial
    return ideal(conditions[0]).coaxial
