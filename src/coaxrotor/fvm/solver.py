"""Free-vortex wake analysis of single and coaxial rotors in hover and axial flight.

Model (paper, "FVM Analysis of a Coaxial"; Leishman, Bhagwat & Bagai, J. Aircraft 39(5), 2002):

* Blades: rigid, Weissinger-L lifting surfaces (``coaxrotor.fvm.blades``). The bound circulation of
  every panel of every blade of both rotors is solved at every time step from flow tangency at
  the three-quarter-chord control points, with the induced velocity of the whole wake, the bound
  vortices, the chordwise legs and the near wake (the influence of all blades on each other).
* Section data enter through a circulation (decambering) iteration: the Weissinger-L solution is
  a flat plate with lift slope 2 pi; the section model's cl at the angle of attack seen at the
  quarter-chord line (alpha = theta - phi, phi = atan(U_P / U_T)) corrects the pitch used in the
  tangency condition, theta_eff = theta + dtheta, dtheta <- dtheta + w (cl_section - cl_circ) / (2 pi),
  with cl_circ = 2 Gamma / (U c), until both agree (cf. Mukherjee & Gopalarathnam's decambering).
* Wake: the trailed vorticity of every blade is kept as a full sheet (one trailer per panel edge)
  for ``near_wake_extent`` behind the trailing edge, closed by a spanwise line there; the sheet
  keeps its shape and descends at the blade's local inflow (the "prescribed" near wake). It is
  lumped into K free filaments per blade (K = 1: the tip vortex with the peak bound circulation,
  and a root vortex released at the centroid of the inboard trailed vorticity), so every vortex
  line is closed or leaves through the wake end; at a release node the filament's first ages are
  that node's near-wake trailer. The filaments are Lagrangian markers (Eq. 20) marched by PC2B
  (``coaxrotor.fvm.integrators``) with Biot-Savart velocities (``coaxrotor.fvm.backend``) and
  desingularised cores growing with wake age (``coaxrotor.fvm.cores``); they become free where the
  near wake ends. The wake beyond ``free_wake_revolutions`` is a far wake that keeps its helical
  shape and descends at the momentum slipstream speed V + 2 v_i of the system thrust.
* Self-induction of curved filaments: straight segments meeting at a marker induce nothing there,
  so a circular arc's local self-induced velocity is lost. It is restored by the local induction
  term Gamma kappa b / (4 pi) ln(sqrt(l1 l2) / delta) (l1, l2: the adjacent segment lengths,
  kappa b: the discrete curvature binormal through the three markers, delta = rc exp(C)/2 the cut-off
  that reproduces Saffman's thin-ring speed for the core model, ``cores.local_cutoff_length``),
  so a discretised vortex ring moves at its analytic speed (tests/unit/test_fvm_kernels.py).
* Markers on the trailing edge (age 0) do not see their own blade's bound vortex and legs: the
  lumped bound vortex would induce there a normal velocity the continuous loading does not.
* Loads: Kutta-Joukowski lift rho U Gamma and section drag 1/2 rho U^2 c cd, resolved with the
  inflow angle into thrust and torque, integrated over the panels and blades.

Coordinates are inertial, z up (thrust), the upper (or only) rotor at z = 0 and the lower rotor at
z = -separation; rotation senses and the index angle come from the geometry. The climb speed V
enters as a uniform flow -V e_z. Results use one rotor's disk area (docs/theory.md).

Code layout (docs/fvm.md, "Solver structure"): the wake is a state plus a derivative function, as
in OpenFAST's OLAF. ``state.WakeState`` holds what the march advances (marker positions, filament
strengths, warm starts, controls); ``wake.RotorWakeProblem.derivative`` gives its marker velocities,
solving the blades first (``lifting_line``) with the lines and strength maps of ``topology`` and the
Biot-Savart sums of ``induction``; the schemes of ``integrators`` map a state to the next. This
module holds the march, the trim and the public functions.
"""

from __future__ import annotations

import math
import time
from typing import Callable, Sequence

import numpy as np

from .._validation import InputError, finite_float
from ..controls import newton_step
from ..geometry import CoaxialRotor, Rotor
from ..operating import OperatingPoint
from .blades import discretize_blade
from .induction import far_wake_speed
from .integrators import make_integrator
from .results import FVMRotorResult, FVMSolution
from .settings import FVMSettings
from .state import WakeDiverged, WakeState
from .topology import RotorEntry
from .wake import DIVERGED_SPEED_RATIO, RotorWakeProblem

__all__ = ["DIVERGED_CT", "DIVERGED_SPEED_RATIO", "RotorWakeProblem", "WakeDiverged", "WakeState", "solve_fvm",
           "trim_fvm", "trim_sweep_fvm"]  # fmt: skip

Progress = Callable[[float, str], None]

#: a revolution-averaged |CT| above this (or a marker speed above DIVERGED_SPEED_RATIO tip speeds)
#: marks a diverged wake
DIVERGED_CT = 1.0
# a trim residual below this many trim tolerances may be the free wake's revolution-to-revolution
# wander: the trim averages more revolutions before it updates the collectives on it (_trim_loop)
TRIM_WANDER_FACTOR = 3.0
# an averaged trim (averaging_revolutions A > 1) lets its window of settled revolutions grow to
# this many times A before it acts on a small miss: the mean of a longer window wanders less
TRIM_WINDOW_FACTOR = 2


def _entries(system, collectives) -> tuple[list[RotorEntry], tuple[float, ...]]:
    """Rotor entries (without discretisation) and the validated collectives [rad] of ``system``."""
    if isinstance(system, CoaxialRotor):
        rotors = [system.upper, system.lower]
        heights = [0.0, -system.separation]
        phases = [0.0, system.index_angle]
        if np.ndim(collectives) != 1 or len(collectives) != 2:
            raise InputError("collectives", collectives, "(upper, lower) collective pitch [rad] for a coaxial rotor")
    elif isinstance(system, Rotor):
        rotors = [system]
        heights = [0.0]
        phases = [0.0]
        collectives = np.atleast_1d(collectives)
        if collectives.size != 1:
            raise InputError("collectives", collectives, "one collective pitch [rad] for a single rotor")
    else:
        raise InputError("rotor", system, "a coaxrotor.Rotor or coaxrotor.CoaxialRotor")
    return list(zip(rotors, heights, phases)), tuple(finite_float("collective", c) for c in collectives)


def _check_operating(system, operating):
    if not isinstance(operating, OperatingPoint):
        raise InputError("operating", operating, "a coaxrotor.OperatingPoint")
    ratio = getattr(operating, "lower_speed_ratio", 1.0)
    if isinstance(system, CoaxialRotor) and ratio != 1.0:
        raise InputError("operating.lower_speed_ratio", ratio,
                         "1 (equal rotor speeds): the free wake is periodic in one revolution of both rotors")  # fmt: skip


def _build(system, operating, collectives, settings) -> tuple[RotorWakeProblem, FVMSettings]:
    """The wake problem of ``system`` at ``operating`` with ``collectives`` [rad], and the settings used."""
    _check_operating(system, operating)
    settings = FVMSettings() if settings is None else settings
    if not isinstance(settings, FVMSettings):
        raise InputError("settings", settings, "a coaxrotor.fvm.FVMSettings")
    rotors, collectives = _entries(system, collectives)
    entries = [
        RotorEntry(rot, discretize_blade(rot, settings.n_panels, settings.panel_spacing, settings.trailed_filaments),
                   rot.rotation_sign, z, ph)
        for rot, z, ph in rotors
    ]  # fmt: skip
    return RotorWakeProblem(entries, operating, settings, collectives), settings


class _March:
    """Time march shared by the solve and the trim: one :class:`WakeState` advanced by the
    integrator of the settings, the loads of every accepted level, and revolution averages."""

    def __init__(self, problem: RotorWakeProblem, settings: FVMSettings):
        self.problem = problem
        self.settings = settings
        self.integrator = make_integrator(settings.integrator, settings.pc2b_constant, settings.marching_frame)
        self.state: WakeState | None = None
        self.records: list[dict] = []
        self.revolution_totals: list[list[tuple[float, float]]] = []

    @property
    def k(self) -> int:
        """Time level of the current state."""
        return self.state.time_index

    @property
    def collectives(self) -> np.ndarray:
        """Current collectives [rad] per rotor."""
        return np.array(self.state.collectives)

    def set_collectives(self, collectives):
        """Continue with ``collectives`` [rad] per rotor (a trim update)."""
        self.state = self.state.replace(collectives=tuple(float(c) for c in collectives))

    def start(self, state: WakeState | None = None):
        """Begin from ``state`` (a checkpoint) or from the problem's starting wake."""
        self.state = self.problem.start_state() if state is None else state

    def _record(self, evaluation):
        self.records.append({"level": evaluation.state.time_index, "rotors": self.problem.rotor_loads(evaluation.blade)})

    def step(self):
        """Advance the state one time level, recording the loads of the level it leaves."""
        self.state, accepted = self.integrator.advance(self.problem, self.state)
        self._record(accepted)

    def revolution(self):
        """March one revolution; returns the per-rotor (CT, CQ) averaged over it."""
        p = self.problem
        start = len(self.records)
        for _ in range(p.steps_per_rev):
            self.step()
        recs = self.records[start:]
        tot = [
            (float(np.mean([r["rotors"][i]["CT"] for r in recs])), float(np.mean([r["rotors"][i]["CQ"] for r in recs])))
            for i in range(len(p.entries))
        ]
        if not all(math.isfinite(ct) and math.isfinite(cq) and abs(ct) < DIVERGED_CT for ct, cq in tot):
            raise WakeDiverged(f"revolution-averaged loads {tot} (|CT| >= {DIVERGED_CT:g} or not finite)")
        self.revolution_totals.append(tot)
        v_far = far_wake_speed(sum(t[0] for t in tot), p.climb_speed, p.tip_speed)
        self.state = self.state.replace(far_wake_speed=v_far)
        return tot

    def window_totals(self, n: int):
        """Per-rotor (CT, CQ) averaged over the last ``n`` revolutions (every revolution has the same
        number of levels, so this is the mean over the levels)."""
        window = self.revolution_totals[-n:]
        return [(float(np.mean([t[i][0] for t in window])), float(np.mean([t[i][1] for t in window])))
                for i in range(len(window[0]))]

    def ct_histories(self) -> list[np.ndarray]:
        """Each rotor's revolution-averaged CT, revolution 1 first."""
        return [np.array([t[i][0] for t in self.revolution_totals]) for i in range(len(self.problem.entries))]

    def finish(self):
        """Accept and record the last level (its corrected geometry has not been evaluated yet)."""
        accepted = self.problem.derivative(self.state, True)
        self.state = accepted.state
        self._record(accepted)


def window_change(histories: Sequence[np.ndarray], n_avg: int, end: int | None = None) -> float:
    """The periodicity measure of :func:`solve_fvm`: the largest relative difference, over the
    rotors, between CT averaged over the ``n_avg`` revolutions ending at revolution ``end`` and
    over the ``n_avg`` before them (``end`` None: the last revolution; needs ``end`` >= 2 ``n_avg``).

    Parameters
    ----------
    histories : sequence of numpy.ndarray
        Each rotor's revolution-averaged CT, revolution 1 first.
    n_avg : int
        Revolutions per window.
    end : int, optional
        The last revolution of the later window (1-based).

    Returns
    -------
    float
        The relative change [-].
    """
    out = 0.0
    for h in histories:
        e = h.size if end is None else end
        last, prev = h[e - n_avg:e].mean(), h[e - 2 * n_avg:e - n_avg].mean()
        out = max(out, abs(last - prev) / max(abs(last), 1e-6))
    return float(out)


def _solution(march: _March, converged, message, residual, target_CT=None, n_updates=0, t_start=None,
              history_from=0, window=None):  # fmt: skip
    """The result of a march: loads averaged over the last ``window`` revolutions (default the
    settings' ``averaging_revolutions``)."""
    p = march.problem
    s = march.settings
    window = int(window or s.averaging_revolutions)
    recs = march.records[-p.steps_per_rev * window:]
    rotors = []
    for i, e in enumerate(p.entries):
        def avg(key):
            return np.mean([r["rotors"][i][key] for r in recs], axis=0)

        ct = float(avg("CT"))
        cq = float(avg("CQ"))
        rotors.append(
            FVMRotorResult(
                r=e.disc.mid_r.copy(), inflow=avg("inflow"), dCT_dr=avg("dCT_dr"), dCQ_dr=avg("dCQ_dr"),
                cl=avg("cl"), cd=avg("cd"), alpha=avg("alpha"), circulation=avg("circulation"),
                collective=march.state.collectives[i], CT=ct, CQ=cq, CP=cq,
                CT_history=np.array([t[i][0] for t in march.revolution_totals[history_from:]]),
                CQ_history=np.array([t[i][1] for t in march.revolution_totals[history_from:]]),
                rotation=e.rotor.rotation, n_blades=e.disc.n_blades, solidity=e.rotor.solidity,
            )  # fmt: skip
        )
    pos = march.state.positions
    if s.contraction_plane_distance is not None:
        h = s.contraction_plane_distance
    elif len(p.entries) == 2:
        h = -p.entries[1].hub_height
    else:
        h = 0.2 * p.radius
    contraction = p.tip_vortex_radius_at(pos, p.entries[0].hub_height - h) if h > 0 else float("nan")
    timings = dict(p.timings)
    if t_start is not None:
        timings["total"] = time.perf_counter() - t_start
    return FVMSolution(
        converged=bool(converged), message=message, n_iterations=len(march.revolution_totals) - history_from,
        residual=float(residual), reference_area=math.pi * p.radius**2, tip_speed=p.tip_speed,
        density=p.density, rotors=tuple(rotors), wake_contraction=contraction,
        far_wake_contraction=p.tip_vortex_developed_radius(pos), contraction_plane_distance=h,
        wake=p.wake_geometry(march.state) if s.keep_wake else None, settings=s, target_CT=target_CT,
        n_trim_updates=n_updates, climb_ratio=p.climb_speed / p.tip_speed, timings=timings,
        averaged_revolutions=min(window, len(march.revolution_totals)),
    )  # fmt: skip


def _failed(problem, settings, message, target_CT=None, march=None):
    """A non-converged solution without loads (NaN totals), for failures before any revolution."""
    state = None if march is None else march.state
    collectives = problem.initial_collectives if state is None else state.collectives
    rotors = tuple(
        FVMRotorResult(
            r=e.disc.mid_r.copy(), inflow=np.full(e.disc.n_panels, np.nan), dCT_dr=np.full(e.disc.n_panels, np.nan),
            dCQ_dr=np.full(e.disc.n_panels, np.nan), cl=np.full(e.disc.n_panels, np.nan),
            cd=np.full(e.disc.n_panels, np.nan), alpha=np.full(e.disc.n_panels, np.nan),
            circulation=np.full(e.disc.n_panels, np.nan), collective=c, CT=float("nan"),
            CQ=float("nan"), CP=float("nan"), CT_history=np.zeros(0), CQ_history=np.zeros(0),
            rotation=e.rotor.rotation, n_blades=e.disc.n_blades, solidity=e.rotor.solidity,
        )  # fmt: skip
        for e, c in zip(problem.entries, collectives)
    )
    return FVMSolution(
        converged=False, message=message, n_iterations=0 if march is None else len(march.revolution_totals),
        residual=float("nan"), reference_area=math.pi * problem.radius**2, tip_speed=problem.tip_speed,
        density=problem.density, rotors=rotors,
        wake_contraction=float("nan"), far_wake_contraction=float("nan"), contraction_plane_distance=float("nan"),
        wake=None, settings=settings, target_CT=target_CT,
    )  # fmt: skip


def solve_fvm(rotor, operating: OperatingPoint, collectives, settings: FVMSettings | None = None,
              progress: Progress | None = None) -> FVMSolution:  # fmt: skip
    """Free-vortex wake solution at fixed collective pitch.

    The wake is marched from a prescribed helix until every rotor's CT averaged over the last
    ``settings.averaging_revolutions`` (A) revolutions differs by less than
    ``settings.convergence_tolerance`` (relative) from its average over the A revolutions before
    (the free wake of a coaxial wanders slowly from revolution to revolution; one revolution is a
    sample of it), after at least ``effective_min_revolutions`` and at most ``max_revolutions``.
    A wake that diverges gives ``converged=False`` with the reason, never an exception.

    Parameters
    ----------
    rotor : Rotor or CoaxialRotor
        The rotor system (a coaxial's rotors must turn at the same speed).
    operating : OperatingPoint
        Rotor speed, climb speed [m/s] and air.
    collectives : float or (float, float)
        Collective pitch [rad] at r = 0 (the blade twist is added): a number for a single rotor,
        (upper, lower) for a coaxial.
    settings : FVMSettings, optional
        Discretisation and march (the converged defaults if None).
    progress : callable, optional
        ``progress(fraction, text)``, called after every revolution.

    Returns
    -------
    FVMSolution
        Loads averaged over the last ``averaging_revolutions``, per rotor and in total, the
        convergence history and (``keep_wake``) the final wake geometry.

    Raises
    ------
    InputError
        Invalid rotor, operating point, collectives or settings; a coaxial with
        ``operating.lower_speed_ratio`` != 1.
    """
    problem, settings = _build(rotor, operating, collectives, settings)
    t_start = time.perf_counter()
    march = _March(problem, settings)
    try:
        march.start()
        n_max = int(math.ceil(settings.max_revolutions))
        n_min = int(math.ceil(settings.effective_min_revolutions))
        change = float("inf")
        converged = False
        n_avg = settings.averaging_revolutions
        for rev in range(1, n_max + 1):
            tot = march.revolution()
            if rev >= 2 * n_avg:  # the last averaging window against the one before it
                change = window_change(march.ct_histories(), n_avg)
            if progress is not None:
                progress(rev / n_max, f"revolution {rev}: CT = {sum(t[0] for t in tot):.5f}, change {change:.2e}")
            if rev >= n_min and change < settings.convergence_tolerance:
                converged = True
                break
        march.finish()
    except WakeDiverged as exc:
        return _failed(problem, settings, f"wake diverged: {exc}", march=march)
    n_revs = len(march.revolution_totals)
    short = ""
    if not converged and not math.isfinite(change) and n_revs >= 2:
        # fewer revolutions than two averaging windows: the change between the shorter windows that
        # fit, so that the residual is a number (the run cannot have converged)
        k = min(n_avg, n_revs // 2)
        change = window_change(march.ct_histories(), k)
        short = f", over {k}-revolution windows: {2 * n_avg} revolutions are needed to compare two averaging windows"
    message = (
        f"periodic to {change:.1e} after {n_revs} revolutions"
        if converged
        else f"not periodic after {n_revs} revolutions (last CT change {change:.2e}{short})"
    )
    if progress is not None:
        progress(1.0, message)
    return _solution(march, converged, message, change, t_start=t_start)


def trim_fvm(rotor, operating: OperatingPoint, target_CT: float, settings: FVMSettings | None = None,
             progress: Progress | None = None, initial_collectives=None) -> FVMSolution:  # fmt: skip
    """Trim the collectives to a thrust target while the wake is marched.

    Single rotor: CT = target_CT. Coaxial: system CT_u + CT_l = target_CT with torque balance
    CQ_u = CQ_l (the paper's trim: "requirements for torque balance CQu - CQl = 0 at a net system
    thrust CTu + CTl = CW were imposed by finding a trim Jacobian and iterating the controls").

    After ``trim_start_revolution`` revolutions, and then at most every ``trim_settle_revolutions``,
    the residuals F = (CT - target, CQ_u - CQ_l) of the loads averaged over the revolutions flown
    since the last update (at most ``averaging_revolutions``, A, until A have settled, then up to
    ``TRIM_WINDOW_FACTOR`` x A settled ones) update the collectives by a Newton step
    theta <- theta - J^-1 F, limited to ``max_collective_step``; a residual within a few
    tolerances waits for the window to fill (it may be the wake's wander). J is the
    frozen-wake Jacobian (blade circulation re-solved with perturbed collectives, wake and filament
    strengths fixed), which over-estimates the slope (the inflow does not respond), so the steps are
    under-relaxed. Converged when both residuals are within ``trim_tolerance`` (relative to the
    target CT and to the mean rotor CQ, with the absolute floors ``trim_thrust_floor`` and
    ``trim_torque_floor``) over a window of at least A revolutions that all follow the last update
    by more than ``trim_settle_revolutions``: the window the result reports
    (``averaged_revolutions``). A target outside
    ``collective_limits``, a wake that diverges or ``max_revolutions`` give converged=False with
    the reason (and the loads of the last averaging window, never NaN unless the wake diverged before the
    first revolution).

    Parameters
    ----------
    rotor : Rotor or CoaxialRotor
        The rotor system (a coaxial's rotors must turn at the same speed).
    operating : OperatingPoint
        Rotor speed, climb speed [m/s] and air.
    target_CT : float
        Thrust coefficient to trim to (system CT_u + CT_l for a coaxial; one disk's area and tip
        speed).
    settings : FVMSettings, optional
        Discretisation, march and trim (the converged defaults if None).
    progress : callable, optional
        ``progress(fraction, text)``, called after every revolution.
    initial_collectives : float or (float, float), optional
        Starting collective(s) [rad] at r = 0; default a uniform-inflow momentum estimate.

    Returns
    -------
    FVMSolution
        The trimmed solution (``collective`` per rotor, ``n_trim_updates``, ``target_CT``).
    """
    return trim_sweep_fvm(rotor, operating, [target_CT], settings, progress, initial_collectives)[0]


def trim_sweep_fvm(rotor, operating: OperatingPoint, targets: Sequence[float], settings: FVMSettings | None = None,
                   progress: Progress | None = None, initial_collectives=None) -> list[FVMSolution]:  # fmt: skip
    """Trim to several thrust targets in turn, continuing one wake (a thrust sweep).

    Each target is trimmed as in :func:`trim_fvm` with at most ``max_revolutions`` revolutions; the
    wake of the previous target is the starting point of the next (only the first target pays for
    the start from a prescribed wake), and the collectives are extrapolated with the last Jacobian.
    Targets are taken in the order given (sorting them keeps the steps small).

    Parameters
    ----------
    rotor : Rotor or CoaxialRotor
        The rotor system (a coaxial's rotors must turn at the same speed).
    operating : OperatingPoint
        Rotor speed, climb speed [m/s] and air.
    targets : sequence of float
        Positive thrust coefficients, trimmed in turn.
    settings : FVMSettings, optional
        As for :func:`trim_fvm`.
    progress : callable, optional
        ``progress(fraction, text)`` over the whole sweep, called after every revolution.
    initial_collectives : float or (float, float), optional
        Starting collective(s) [rad] for the first target; default a momentum estimate.

    Returns
    -------
    list of FVMSolution
        One per target, in the order given (a wake that diverges fails the remaining targets).
    """
    targets = [finite_float("target_CT", t) for t in targets]
    if not targets or any(t <= 0.0 for t in targets):
        raise InputError("target_CT", targets, "positive thrust coefficients")
    coax = isinstance(rotor, CoaxialRotor)
    if initial_collectives is None:
        initial_collectives = _trim_start(rotor, operating, targets[0])
        # a guess outside the trim's own limits (an extreme target) starts at the nearest limit
        lo_hi = (settings if isinstance(settings, FVMSettings) else FVMSettings()).collective_limits
        initial_collectives = (tuple(float(np.clip(c, *lo_hi)) for c in initial_collectives)
                               if isinstance(initial_collectives, tuple) else float(np.clip(initial_collectives, *lo_hi)))
    problem, settings = _build(rotor, operating, initial_collectives, settings)
    t_start = time.perf_counter()
    march = _March(problem, settings)
    out = []
    jac = None
    try:
        march.start()
    except WakeDiverged as exc:
        return [_failed(problem, settings, f"wake diverged: {exc}", target_CT=t) for t in targets]
    for n_target, target in enumerate(targets):
        t0 = time.perf_counter()
        rev0 = len(march.revolution_totals)
        moved = False
        if n_target > 0 and jac is not None:
            theta = march.collectives
            f = _trim_residual(march.revolution_totals[-1], target, coax)
            step = newton_step(f, jac, 3 * settings.max_collective_step)
            if step is not None:
                lo, hi = settings.collective_limits
                march.set_collectives(np.clip(theta + step, lo, hi))
                moved = True

        def report(fraction, text, n_target=n_target):
            if progress is not None:
                progress((n_target + fraction) / len(targets), text)

        try:
            converged, message, residual, n_updates, jac, window = _trim_loop(
                problem, march, target, settings, coax, report, first=(n_target == 0), jac=jac, moved=moved
            )
            march.finish()
        except WakeDiverged as exc:
            failed = _failed(problem, settings, f"wake diverged: {exc}", target_CT=target, march=march)
            out.extend([failed] * (len(targets) - n_target))
            break
        if progress is not None:
            progress((n_target + 1) / len(targets), message)
        out.append(
            _solution(march, converged, message, residual, target_CT=target, n_updates=n_updates,
                      t_start=t_start if n_target == 0 else t0, history_from=rev0, window=window)
        )  # fmt: skip
    return out


def _trim_loop(problem, march, target, settings, coax, report, first=True, jac=None, moved=False):
    """March and update the collectives until the target is met; see :func:`trim_fvm`.

    The residual is taken from the loads averaged over the revolutions flown since the last
    control update, at most ``averaging_revolutions`` (A) of them until A revolutions have followed
    the settling revolution(s) (``trim_settle_revolutions``); from then on over every settled
    revolution, up to ``TRIM_WINDOW_FACTOR`` x A (the window the result reports). Converged when
    that average is within ``trim_tolerance`` over at least A settled revolutions. A residual within
    ``TRIM_WANDER_FACTOR`` tolerances may be the wake's revolution-to-revolution wander: the march
    averages more revolutions before it acts on it (with A > 1 until the window is full, so that a
    persistent miss is measured over the longest window); a larger residual updates the
    collectives as soon as the settling revolution has passed. ``moved``: the collectives were
    just changed (a sweep's extrapolation to this target), so the first revolutions are a
    transient. Returns (converged, message, residual, control updates, Jacobian, window).
    """
    lo, hi = settings.collective_limits
    n_updates = 0
    settle = max(1, int(round(settings.trim_settle_revolutions)))
    # revolutions of this target flown before the current collectives were set (none to settle
    # from at the start of a march, whose transient effective_min_revolutions covers)
    last_update_rev = 0 if moved else -settle
    residual = float("inf")
    n_max = int(math.ceil(settings.max_revolutions))
    n_avg = settings.averaging_revolutions
    n_long = TRIM_WINDOW_FACTOR * n_avg if n_avg > 1 else n_avg
    start_rev = int(math.ceil(settings.trim_start_revolution)) if first else 1
    # a trimmed result must be periodic too: the first target converges only once the starting
    # wake has been flushed (settings.effective_min_revolutions)
    n_min = int(math.ceil(settings.effective_min_revolutions)) if first else 1
    tol = settings.trim_tolerance
    n_window = 1
    for rev in range(1, n_max + 1):
        tot = march.revolution()
        ct = sum(t[0] for t in tot)
        since_update = rev - last_update_rev  # revolutions flown at the current collectives
        settled = since_update - settle  # of them after the settling revolution(s)
        # revolutions right after an update carry its transient; converge on a window of later ones
        clean = settled >= n_avg
        n_window = min(settled, n_long) if (clean and n_avg > 1) else min(n_avg, since_update, rev)
        window = march.window_totals(n_window)
        f = _trim_residual(window, target, coax)
        cq_ref = max(np.mean([abs(t[1]) for t in window]), 1e-8)
        # relative residuals, with absolute floors at the level the revolution averages of a free
        # wake wander by (a residual below its floor counts as met)
        ct_scale = max(target, settings.trim_thrust_floor / tol)
        cq_scale = max(cq_ref, settings.trim_torque_floor / tol)
        scales = np.array([ct_scale, cq_scale] if coax else [ct_scale])
        scaled = f / scales
        residual = float(np.max(np.abs(scaled)))
        report(rev / n_max, f"revolution {rev}: CT = {ct:.5f} (target {target:.5f}), residual {residual:.2e}"
               + (f" over {n_window} revolutions" if n_avg > 1 else ""))
        if rev < start_rev:
            continue
        if residual < tol:
            if clean and rev >= n_min:
                return (True, f"trimmed to {residual:.1e} after {rev} revolutions and {n_updates} control updates"
                        + (f" (loads averaged over the last {n_window})" if n_avg > 1 else ""),
                        residual, n_updates, jac, n_window)  # fmt: skip
            continue
        if n_avg > 1:  # A settled revolutions, then a window growing to n_long of them
            young = settled < n_long
        else:  # one revolution's loads: act on them once the settling revolution has passed
            young = since_update < n_avg
        if since_update < settle or (residual < TRIM_WANDER_FACTOR * tol and young):
            continue
        theta = march.collectives
        if jac is None or n_updates % 4 == 0:
            jac = _frozen_jacobian(problem, march, theta, settings.jacobian_step, coax)
        step = newton_step(f, jac, settings.max_collective_step)
        if step is None:
            return False, "singular trim Jacobian (no thrust or torque control authority)", residual, n_updates, jac, n_window
        new = theta + step
        if np.any(new < lo) or np.any(new > hi):
            return (
                False,
                f"trim target CT = {target:.5f} not reachable within collective limits "
                f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg (reached CT = {ct:.5f})",
                residual, n_updates, jac, n_window,
            )  # fmt: skip
        march.set_collectives(new)
        n_updates += 1
        last_update_rev = rev
    if residual < tol:  # met on the last window, but that window was too short or too early
        why = (f"residual {residual:.2e} within the tolerance {tol:g}, but only {max(0, since_update - settle)} "
               f"revolution(s) flown since the last control update had settled, where {n_avg} are averaged")
    else:
        why = f"residual {residual:.2e} above the tolerance {tol:g}"
    return False, f"trim not converged after {n_max} revolutions ({why})", residual, n_updates, jac, n_window


def _trim_residual(tot, target, coax):
    if coax:
        return np.array([tot[0][0] + tot[1][0] - target, tot[0][1] - tot[1][1]])
    return np.array([tot[0][0] - target])


def _frozen_jacobian(problem: RotorWakeProblem, march: _March, theta, step, coax):
    """d(trim residual)/d(collectives) [1/rad] with the wake of the march's state frozen (forward
    differences of ``step`` [rad]); the state (the accepted geometry of its level, strengths from
    the committed level) is not modified."""
    state = march.state
    base = problem.instantaneous_totals(state, theta)
    cols = []
    for j in range(theta.size):
        th = theta.copy()
        th[j] += step
        pert = problem.instantaneous_totals(state, th)
        cols.append((_trim_residual(pert, 0.0, coax) - _trim_residual(base, 0.0, coax)) / step)
    return np.array(cols).T


def _trim_start(rotor, operating, target):
    """The collective(s) [rad] a free-wake trim starts from: the BEMT trimmed to the same target
    (the paper's settings; a coaxial with torque balance), which carries the inflow's response to
    the collective that the frozen-wake Jacobian lacks, so the march starts near its answer
    (on the quick reproduce sweeps: 150 trim revolutions instead of 166). Where the BEMT trim
    fails, the uniform-inflow estimate (:func:`_collective_guess`)."""
    from ..trim import trim_coaxial, trim_rotor

    try:
        if isinstance(rotor, CoaxialRotor):
            res = trim_coaxial(rotor, operating, target, "torque-balance")
            if res.converged:
                return (float(res.upper.collective), float(res.lower.collective))
        else:
            res = trim_rotor(rotor, operating, target)
            if res.converged:
                return float(res.collective)
    except InputError:
        pass
    return _collective_guess(rotor, operating, target)


def _collective_guess(rotor, operating, target):
    """Uniform-inflow blade-element momentum estimate of the collective(s) for a thrust target."""
    def single(rot, ct):
        sigma = rot.solidity
        a = 2.0 * math.pi
        lc = operating.climb_ratio(rot.radius)
        li = -0.5 * lc + math.sqrt(0.25 * lc * lc + ct / 2.0)
        theta75 = 6.0 * ct / (sigma * a) + 1.5 * (lc + li)
        return theta75 - float(rot.blade.twist_at(np.array([0.75]))[0])

    if isinstance(rotor, CoaxialRotor):
        # the lower rotor works in the upper's slipstream: give it a little more pitch
        tu = single(rotor.upper, 0.55 * target)
        tl = single(rotor.lower, 0.45 * target) + 0.5 * (single(rotor.lower, target) - single(rotor.lower, 0.5 * target))
        return (tu, tl)
    return single(rotor, target)
