"""Frozen result types of the free-vortex wake solver.

Conventions (THEORY.md): every coefficient uses ONE rotor's disk area A = pi R^2 and its tip speed
Omega R; CT = T / (rho A (Omega R)^2), CQ = Q / (rho A (Omega R)^2 R), CP = CQ in coefficient form.
Spanwise distributions are per unit r = y/R and are time averages over the last revolution
(``averaging_revolutions`` of the settings) and over the blades of each rotor.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..results import Normalisation, RotorSystem


@dataclass(frozen=True)
class WakeGeometry:
    """Snapshot of the vortex wake at one time level (for VTK output and figures).

    ``filaments``: marker positions (n_lines, n_ages, 3) [m] of the trailed (tip, root and
    optional inboard) vortex filaments; ``filament_rotor`` / ``filament_blade`` /
    ``filament_radius`` give the rotor index (0 upper/single, 1 lower), the blade index within
    the rotor and the release radius r = y/R of each line; ``filament_circulation`` (n_lines,
    n_ages-1) the signed segment circulation [m^2/s] (sign: rotation sense times the circulation
    of the bound vortex that trailed it); ``filament_core_radius`` (n_lines, n_ages-1) [m];
    ``free_ages``: markers with age index <= free_ages are free, the rest form the far wake.
    ``near_wake``: near-wake trailer markers (n_lines, n_ages, 3) and their rotor indices.
    ``blades``: quarter-chord lines (n_blades, n_nodes, 3) with rotor indices.
    ``step_angle`` Delta psi [rad]; ``time_index`` the level; ``radius`` R [m]."""

    filaments: np.ndarray
    filament_rotor: np.ndarray
    filament_blade: np.ndarray
    filament_radius: np.ndarray
    filament_circulation: np.ndarray
    filament_core_radius: np.ndarray
    free_ages: int
    near_wake: np.ndarray
    near_wake_rotor: np.ndarray
    blades: np.ndarray
    blade_rotor: np.ndarray
    step_angle: float
    time_index: int
    radius: float
    rotor_planes: tuple[float, ...]


@dataclass(frozen=True)
class FVMRotorResult:
    """One rotor of a free-vortex-wake solution (time averaged over the last revolution).

    r: panel mid-span stations (y/R); inflow: total inflow ratio lambda = U_P / (Omega R) at the
    quarter-chord line (positive down through the disk); dCT_dr, dCQ_dr per unit r; cl, cd and
    alpha [rad] at the section; circulation [m^2/s]; collective [rad] at r = 0 (twist added).
    CT, CQ, CP (= CQ) totals; CT_history / CQ_history: revolution averages for every simulated
    revolution (the convergence history); rotation: "counterclockwise" or "clockwise"."""

    r: np.ndarray
    inflow: np.ndarray
    dCT_dr: np.ndarray
    dCQ_dr: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    alpha: np.ndarray
    circulation: np.ndarray
    collective: float
    CT: float
    CQ: float
    CP: float
    CT_history: np.ndarray
    CQ_history: np.ndarray
    rotation: str
    n_blades: int
    solidity: float


@dataclass(frozen=True)
class FVMSolution(RotorSystem):
    """Result of :func:`coaxrotor.fvm.solve_fvm` or :func:`coaxrotor.fvm.trim_fvm`.

    ``converged``: the wake reached a periodic state within the tolerance (solve) or the trim
    targets were met (trim); ``message`` says why not otherwise. ``n_iterations``: simulated rotor
    revolutions; ``n_trim_updates``: control updates of the trim (0 for a plain solve);
    ``residual``: the convergence measure (solve: the largest change of a rotor's CT between the
    last two revolutions; trim: the largest normalised trim residual).
    Normalisation: ``reference_area`` A = pi R^2 [m^2], ``tip_speed`` Omega R [m/s],
    ``density`` [kg/m^3]. ``rotors``: one (single rotor) or two (upper, lower) FVMRotorResult;
    CT, CQ, CP, figure_of_merit, efficiency, torque_imbalance: the system totals of the one
    rotor-pair family :class:`coaxrotor.results.RotorSystem` (sums over the rotors, one rotor's disk
    area), as for the coaxial BEMT.
    ``wake_contraction``: radius / R of the upper (or only) rotor's tip vortices where they cross
    the plane ``contraction_plane_distance`` [m] below that rotor (the lower rotor's plane for a
    coaxial, the same distance for a single rotor), averaged over the tip vortices; NaN if the wake
    does not reach it. ``far_wake_contraction``: the developed contraction, the median tip-vortex radius / R of the
    upper (or only) rotor over wake ages of one to two revolutions.
    ``wake``: the final wake geometry. ``target_CT``: the trim target (None for a plain solve).
    ``timings``: wall-clock seconds by activity."""

    converged: bool
    message: str
    n_iterations: int
    residual: float
    reference_area: float
    tip_speed: float
    density: float
    rotors: tuple[FVMRotorResult, ...]
    wake_contraction: float
    far_wake_contraction: float
    contraction_plane_distance: float
    wake: WakeGeometry | None
    settings: Any
    target_CT: float | None = None
    n_trim_updates: int = 0
    climb_ratio: float = 0.0
    timings: dict = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return self.converged

    @property
    def normalisation(self):
        """The coefficients' basis as the shared ``coaxrotor.results.Normalisation``."""
        return Normalisation(self.reference_area, self.tip_speed, self.density, float(np.sqrt(self.reference_area / np.pi)))

    @property
    def upper(self) -> FVMRotorResult:
        return self.rotors[0]

    @property
    def lower(self) -> FVMRotorResult:
        if len(self.rotors) < 2:
            raise AttributeError("a single-rotor solution has no lower rotor")
        return self.rotors[1]

    @property
    def rotor(self) -> FVMRotorResult:
        if len(self.rotors) != 1:
            raise AttributeError("a coaxial solution has .upper and .lower, not .rotor")
        return self.rotors[0]

