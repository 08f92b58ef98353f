"""Time-marching schemes for Lagrangian wake markers in (psi, zeta) form, swappable and testable alone.

The governing equation of the wake markers (paper Eq. 20; Bhagwat & Leishman, JAHS 46(1), 2001,
the paper's Ref. 16) is

    d r / d psi + d r / d zeta = V(r) / Omega,

where r(psi, zeta) is the position, in the inertial frame, of the marker trailed wake age zeta ago
when the blade was at psi - zeta, V the local velocity (free stream plus induced) and Omega the
rotor speed. With equal steps d = Delta psi = Delta zeta the markers live on the grid
r(k, l) = r(psi_k, zeta_l); age 0 is the boundary condition (the trailing point on the blade).
Along a characteristic psi - zeta = const the equation is the ODE dr/dt = V(r), so every scheme
here maps r(k-1, l-1) to r(k, l); the oldest age leaves the grid (the wake is truncated there).

A problem (:class:`MarkerProblem`) supplies the boundary positions and the derivative of a state
(the marker velocities); the state (:class:`~coaxrotor.fvm.state.WakeState`) holds the positions
as "families", arrays of shape (n_lines, n_ages, 3), so filaments of different lengths (short
near-wake trailers, long tip vortices) march together. A scheme's ``advance(problem, state)``
returns the next state and owns no positions, so schemes can be swapped on one state and a saved
state marches on exactly (docs/fvm.md, "Solver structure"). Problems whose velocity depends on
the positions only (``coaxrotor.fvm.canonical``) enter through :class:`PositionProblem`.

Schemes (``make_integrator``):

``"euler"``
    r(k, l) = r(k-1, l-1) + dt V(k-1, l-1), dt = d / Omega. First order, one velocity sweep.
``"pc2c"`` (the default of ``FVMSettings``, in the rotating frame)
    the ``"pc2b"`` scheme with c = 0: central differences about the cell centre (k-1/2, l-1/2),
    i.e. the trapezoidal rule with the four-corner velocity average. Second order, no parasitic
    modes (two time levels).
``"pc2b"``
    Bhagwat & Leishman's PC2B. Predictor (explicit along the characteristic):
    r~(k, l) = r(k-1, l-1) + dt V(r(k-1, l-1)).
    Corrector: r(k, l) = r(k-1, l-1) + dt Vbar + c [T(l) + T(l-1)], with Vbar the average of the
    velocity at the four corners of the (psi, zeta) cell, two on the previous corrected geometry
    (k-1, l-1), (k-1, l) and two on the predicted one (k, l-1), (k, l), and
    T(l) = r(k, l) - 3 r(k-1, l) + 3 r(k-2, l) - r(k-3, l) the backward third difference in psi.
    Writing the psi derivative at the cell centre as the average over ages l and l-1 of the
    four-point, second-order backward difference [3 r_k - r_{k-1} - 3 r_{k-2} + r_{k-3}] / (4 d)
    (Bhagwat & Leishman 2001) and the zeta derivative as the central difference gives exactly this
    form with c = 1/8, the published scheme (``PC2B_CONSTANT``); any other c is a variant (the
    1/16 of a public copy of the original code among them) and keeps second order (T = O(d^3));
    c changes the error constant and the damping of saw-tooth modes. T(l) contains the unknown
    r(k, l) linearly and T(l-1) the value just corrected at age l-1, so the corrector is solved
    exactly by one sweep from age 1 outward:
    (1 - c) r(k, l) = r(k-1, l-1) + dt Vbar + c [-3 r(k-1, l) + 3 r(k-2, l) - r(k-3, l) + T(l-1)].
    No iteration; two velocity sweeps per step. The first three steps, which lack the history T
    needs, use c = 0.

Frames (``frame`` of :class:`PredictorCorrector`, ``FVMSettings.marching_frame``): the markers of
one age at successive time levels were trailed at successive blade azimuths, so in the inertial
frame ("inertial", as published) the fixed-age differences T and the off-characteristic corners
of Vbar carry the blades' rotation: an error of order c d^2 R (and d^2 R for Vbar), which on a
rotor wake at 10 deg steps is larger than first-order Euler's (docs/fvm.md, FVM-B). "rotating"
(default) turns the older levels and those two corners about the shaft by the blade's rotation
per step (the problem's ``rotation_senses``, +1 or -1 per line) before differencing: the same
scheme written for the blade-frame positions, still second order, and exact in the rotation of a
wake that is steady in the blade frame (hover and axial flight). The characteristic itself,
r(k-1, l-1) -> r(k, l), stays in the inertial frame.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Protocol, Sequence

import numpy as np
from numba import njit

from .._validation import InputError, choice, finite_float
from .state import Evaluation, WakeState

#: PC2B constant c of Bhagwat & Leishman's published scheme: 1/8 follows from averaging the
#: second-order backward psi differences over ages l and l-1 (module docstring). Other constants
#: (e.g. the 1/16 of a public copy of the original code) are variants, given as ``pc2b_constant``.
PC2B_CONSTANT = 0.125
DEFAULT_PC2B_CONSTANT = PC2B_CONSTANT
INTEGRATORS = ("pc2b", "pc2c", "euler")
#: where the fixed-age (psi) differences and the four-corner velocity average are taken
MARCHING_FRAMES = ("rotating", "inertial")


def _rotate(x: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """Rotate (n_lines, n_ages, 3) vectors about z by per-line angles (cos, sin of shape (n_lines, 1))."""
    out = np.empty_like(x)
    out[..., 0] = cos * x[..., 0] - sin * x[..., 1]
    out[..., 1] = sin * x[..., 0] + cos * x[..., 1]
    out[..., 2] = x[..., 2]
    return out


class MarkerProblem(Protocol):
    """What an integrator needs from a wake problem: the state's derivative and its boundary.

    ``derivative(state, accept)`` returns an :class:`~coaxrotor.fvm.state.Evaluation`: the velocity
    [m/s] at every marker of ``state`` (its whole geometry at level ``state.time_index``) and the
    state to continue from. ``accept`` is True when the positions are the accepted (corrected)
    geometry of the level, so the problem may commit what it solved there (the rotor wake's
    filament strengths); False for predicted geometries. The state is never modified.
    ``boundary(k, state)`` gives the age-0 positions [m] at level k, one (n_lines, 3) array per
    family. Rotating-frame schemes also read ``rotation_senses`` (per family, +1 or -1 per line)."""

    #: dt = step_angle / rotor_speed [s]; step_angle = Delta psi = Delta zeta [rad]
    step_angle: float
    rotor_speed: float

    def boundary(self, k: int, state: WakeState) -> list[np.ndarray]:
        """Age-0 positions [m] at time level k for the controls of ``state``, one (n_lines, 3) array per family."""

    def derivative(self, state: WakeState, accept: bool) -> Evaluation:
        """Velocities [m/s] at the markers of ``state`` and the state to continue from (``accept``:
        the positions are the accepted geometry of the level)."""


class PositionProblem:
    """A problem whose velocity depends on the marker positions only, ``velocity(k, positions, final)``
    and ``boundary(k)`` (the canonical problems of ``coaxrotor.fvm.canonical``), as a
    :class:`MarkerProblem` (its states carry positions only).

    Parameters
    ----------
    problem : object
        With ``step_angle`` [rad], ``rotor_speed`` [rad/s], ``boundary(k)``,
        ``velocity(k, positions, final)`` and, for the rotating frame, ``rotation_senses``."""

    def __init__(self, problem):
        self.problem = problem
        self.step_angle = problem.step_angle
        self.rotor_speed = problem.rotor_speed

    @property
    def rotation_senses(self):
        """The wrapped problem's rotation senses per family (None if it has none)."""
        return getattr(self.problem, "rotation_senses", None)

    def boundary(self, k: int, state: WakeState) -> list[np.ndarray]:
        """Returns the age-0 positions [m] at level ``k`` (the wrapped problem's ``boundary(k)``; ``state`` unused)."""
        return self.problem.boundary(k)

    def derivative(self, state: WakeState, accept: bool) -> Evaluation:
        """Returns an ``Evaluation``: the velocities [m/s] at the markers of ``state`` (the wrapped
        ``velocity(k, positions, accept)``) and the state itself, unchanged."""
        return Evaluation(self.problem.velocity(state.time_index, list(state.positions), accept), state)


def _shift(prev: np.ndarray, inc: np.ndarray, dt: float) -> np.ndarray:
    """r(k, l) = r(k-1, l-1) + dt inc(k-1, l-1) for l >= 1 (age 0 left for the boundary)."""
    out = np.empty_like(prev)
    out[:, 1:] = prev[:, :-1] + dt * inc[:, :-1]
    return out


def _characteristic_step(prev, velocities, bound, dt) -> list[np.ndarray]:
    """Explicit step along the characteristics, every family, age 0 from ``bound``."""
    out = []
    for p, v, b in zip(prev, velocities, bound):
        r = _shift(p, v, dt)
        r[:, 0] = b
        out.append(r)
    return out


@njit(cache=True)
def _pc2b_sweep(new, base, r1, r2, r3, c):
    """Solve (1-c) r(k,l) = base(l) + c[-3 r1(l) + 3 r2(l) - r3(l) + T(l-1)] outward in age l."""
    n_lines, n_ages, _ = new.shape
    inv = 1.0 / (1.0 - c)
    for i in range(n_lines):
        for l in range(1, n_ages):
            for q in range(3):
                t_prev = new[i, l - 1, q] - 3.0 * r1[i, l - 1, q] + 3.0 * r2[i, l - 1, q] - r3[i, l - 1, q]
                hist = -3.0 * r1[i, l, q] + 3.0 * r2[i, l, q] - r3[i, l, q]
                new[i, l, q] = (base[i, l, q] + c * (hist + t_prev)) * inv


class _Scheme(ABC):
    """What every scheme shares: ``advance`` (state in, next state out) and, for position-only
    problems (the canonical tests), a convenience that keeps one state between calls."""

    n_sweeps: int

    @abstractmethod
    def advance(self, problem: MarkerProblem, state: WakeState) -> tuple[WakeState, Evaluation]:
        """March ``state`` (level k-1) to level k.

        Returns (the state at level k, the accepted evaluation of level k-1: its velocities, blade
        solution and committed state). ``state`` is not modified; the new state keeps the two
        previous levels in ``older``."""

    # --- convenience for position-only problems: ``initialize`` then ``step`` ------------------
    def initialize(self, positions: Sequence[np.ndarray], older: Sequence[Sequence[np.ndarray]] = ()):
        """Hold the state of level 0 with ``positions`` [m] (one array per family) and optionally
        the levels before it (newest first), for :meth:`step`."""
        self.state = WakeState(time_index=0, positions=positions, older=list(older)[:2])

    @property
    def positions(self) -> list[np.ndarray]:
        """Positions [m] of the held state (:meth:`initialize`, :meth:`step`)."""
        return list(self.state.positions)

    def step(self, problem, k: int) -> list[np.ndarray]:
        """Advance the held state to level ``k`` for a position-only ``problem`` (``boundary(k)``,
        ``velocity(k, positions, final)``: :class:`PositionProblem`); returns the new positions [m]."""
        self.state, _ = self.advance(PositionProblem(problem), self.state.replace(time_index=k - 1))
        return self.positions


class PredictorCorrector(_Scheme):
    """PC2B (``constant`` c != 0) or PC2C (c = 0); see the module docstring.

    Parameters
    ----------
    constant : float
        c in [0, 0.5); 1/8 is the published PC2B (``PC2B_CONSTANT``).
    frame : str
        "inertial" takes the fixed-age differences on the inertial positions, as published;
        "rotating" takes them in the frame that turns with the blades that trailed each line (the
        problem's ``rotation_senses``): the older levels and the off-characteristic corner
        velocities are rotated about the shaft to the current blade azimuth first."""

    n_sweeps = 2

    def __init__(self, constant: float = DEFAULT_PC2B_CONSTANT, frame: str = "inertial"):
        c = finite_float("pc2b_constant", constant)
        if not 0.0 <= c < 0.5:
            raise InputError("pc2b_constant", constant, "a number in [0, 0.5)")
        self.constant = c
        self.frame = choice("marching_frame", frame, MARCHING_FRAMES)
        self.name = "pc2c" if c == 0.0 else "pc2b"
        self._rot_cache: dict = {}

    def _rotations(self, problem, fam: int, n_lines: int):
        """(cos, sin) of j * step * sense for j = 1, 2, 3 (and -1), per line of family ``fam``."""
        senses = getattr(problem, "rotation_senses", None)
        if senses is None:
            raise InputError("marching_frame", self.frame, "a problem with rotation_senses for the rotating frame")
        sense = np.asarray(senses[fam], dtype=float).reshape(n_lines, 1)
        key = (fam, float(problem.step_angle), sense.tobytes())
        got = self._rot_cache.get(key)
        if got is None:
            got = {j: (np.cos(j * problem.step_angle * sense), np.sin(j * problem.step_angle * sense))
                   for j in (-1, 1, 2, 3)}  # fmt: skip
            self._rot_cache[key] = got
        return got

    def advance(self, problem: MarkerProblem, state: WakeState) -> tuple[WakeState, Evaluation]:
        """Predictor, corrector (two derivative evaluations) from ``state`` with ``problem``'s
        derivative. Returns (state at the next level, accepted evaluation), as :meth:`_Scheme.advance`."""
        k = state.time_index + 1
        dt = problem.step_angle / problem.rotor_speed
        prev = state.positions
        accepted = problem.derivative(state, True)
        bound = problem.boundary(k, accepted.state)
        older = (prev,) + state.older[:1]
        predicted = accepted.state.replace(time_index=k, positions=_characteristic_step(prev, accepted.velocities, bound, dt),
                                           older=older)  # fmt: skip
        guess = problem.derivative(predicted, False)
        v_old, v_new = accepted.velocities, guess.velocities
        # levels k-1, k-2, k-3 for the psi differences
        history = (prev,) + state.older
        c = self.constant if len(history) >= 3 else 0.0
        out = []
        rotating = self.frame == "rotating"
        for fam, (p, vo, vn, b) in enumerate(zip(prev, v_old, v_new, bound)):
            if rotating:
                rots = self._rotations(problem, fam, p.shape[0])
                # corners off the characteristic turned to the azimuth of the blade that trails them
                vbar = 0.25 * (vo[:, :-1] + _rotate(vo[:, 1:], *rots[1]) + _rotate(vn[:, :-1], *rots[-1]) + vn[:, 1:])
            else:
                vbar = 0.25 * (vo[:, :-1] + vo[:, 1:] + vn[:, :-1] + vn[:, 1:])  # cell (k-1/2, l-1/2), l >= 1
            base = np.empty_like(p)
            base[:, 1:] = p[:, :-1] + dt * vbar
            new = np.empty_like(p)
            new[:, 0] = b
            if c == 0.0:
                new[:, 1:] = base[:, 1:]
            elif rotating:
                h = history
                _pc2b_sweep(new, base, _rotate(h[0][fam], *rots[1]), _rotate(h[1][fam], *rots[2]),
                            _rotate(h[2][fam], *rots[3]), c)  # fmt: skip
            else:
                _pc2b_sweep(new, base, history[0][fam], history[1][fam], history[2][fam], c)
            out.append(new)
        return guess.state.replace(positions=out), accepted


class ExplicitEuler(_Scheme):
    """First-order explicit scheme along the characteristics (one velocity sweep per step)."""

    name = "euler"
    n_sweeps = 1

    def advance(self, problem: MarkerProblem, state: WakeState) -> tuple[WakeState, Evaluation]:
        """One explicit step (one derivative evaluation) from ``state`` with ``problem``'s derivative.
        Returns (state at the next level, accepted evaluation), as :meth:`_Scheme.advance`."""
        k = state.time_index + 1
        dt = problem.step_angle / problem.rotor_speed
        accepted = problem.derivative(state, True)
        bound = problem.boundary(k, accepted.state)
        out = _characteristic_step(state.positions, accepted.velocities, bound, dt)
        return accepted.state.replace(time_index=k, positions=out, older=(state.positions,) + state.older[:1]), accepted


def make_integrator(name: str = "pc2b", pc2b_constant: float = DEFAULT_PC2B_CONSTANT, frame: str = "inertial"):
    """Returns the scheme ``name``: ``"pc2b"`` (constant c = ``pc2b_constant``, 1/8 as published),
    ``"pc2c"`` (c = 0) or ``"euler"``; ``frame`` of the predictor-corrector's fixed-age
    differences, "inertial" (as published) or "rotating"."""
    choice("integrator", name, INTEGRATORS)
    if name == "euler":
        return ExplicitEuler()
    if name == "pc2c":
        return PredictorCorrector(0.0, frame)
    return PredictorCorrector(pc2b_constant, frame)


def pc2b_amplification(constant: float, growth_per_step: complex, wavenumber: float) -> np.ndarray:
    """Roots G of the von Neumann amplification polynomial of the PC2B scheme (c = ``constant``).

    Model problem: dr/dt = lam r along the characteristics with lam dt = ``growth_per_step``
    (complex; 0 is pure convection) and a Fourier mode r(k, l) = G^k exp(i theta l) in wake age,
    theta = ``wavenumber`` [rad per step]. The exact solution has the single root
    G = exp(-i theta + lam dt); the others are parasitic modes of the three-level psi difference,
    which must stay inside the unit circle. Returns the roots (complex array). For pure convection the parasitic roots reach |G| = 1
    at c = 1/8 (the published PC2B: an undamped saw-tooth mode, G = -1 at theta = 0) and stay below
    0.72 for c = 1/16; c = 0 (PC2C) has none (docs/fvm.md)."""
    c = float(constant)
    e = np.exp(-1j * float(wavenumber))
    ld = complex(growth_per_step)
    # (1-c) r(k,l) = r(k-1,l-1) + ld/4 [r(k-1,l-1) + r(k-1,l) + rp(k,l-1) + rp(k,l)]
    #                + c [-3 r(k-1,l) + 3 r(k-2,l) - r(k-3,l) + T(l-1)],  rp = predictor
    a3 = (1.0 - c) - c * e
    a2 = -e - 0.25 * ld * (e + 1.0 + (1.0 + ld) * e * e + (1.0 + ld) * e) + 3.0 * c + 3.0 * c * e
    a1 = -3.0 * c - 3.0 * c * e
    a0 = c + c * e
    if c == 0.0:
        return np.roots([a3, a2])
    return np.roots([a3, a2, a1, a0])
