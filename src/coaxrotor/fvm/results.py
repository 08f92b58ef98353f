"""Frozen result types of the free-vortex wake solver.

Conventions (docs/theory.md): every coefficient uses ONE rotor's disk area A = pi R^2 and its tip
speed Omega R; CT = T / (rho A (Omega R)^2), CQ = Q / (rho A (Omega R)^2 R), CP = CQ in coefficient
form. Spanwise distributions are per unit r = y/R and are time averages over the last
``averaging_revolutions`` revolutions of the settings (4 by default) and over the blades of each rotor.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..results import Normalisation, RotorSystem


@dataclass(frozen=True)
class WakeGeometry:
    """Snapshot of the vortex wake at one time level (for VTK output and figures).

    Parameters
    ----------
    filaments : numpy.ndarray, shape (n_lines, n_ages, 3)
        Marker positions [m] of the trailed (tip, root and optional inboard) vortex filaments.
    filament_rotor : numpy.ndarray, shape (n_lines,)
        Rotor index of each line (0 upper or single, 1 lower).
    filament_blade : numpy.ndarray, shape (n_lines,)
        Blade index of each line within its rotor.
    filament_radius : numpy.ndarray, shape (n_lines,)
        Release radius r = y/R [-] of each line.
    filament_circulation : numpy.ndarray, shape (n_lines, n_ages-1)
        Signed segment circulation [m^2/s] (rotation sense times the circulation of the bound vortex
        that trailed it).
    filament_core_radius : numpy.ndarray, shape (n_lines, n_ages-1)
        Viscous core radius of each segment [m].
    free_ages : int
        Markers with age index <= free_ages are free; the rest form the far wake.
    near_wake : numpy.ndarray, shape (n_lines, n_ages, 3)
        Near-wake trailer markers [m].
    near_wake_rotor : numpy.ndarray
        Rotor index of each near-wake line.
    blades : numpy.ndarray, shape (n_blades, n_nodes, 3)
        Quarter-chord lines of the blades [m].
    blade_rotor : numpy.ndarray, shape (n_blades,)
        Rotor index of each blade.
    step_angle : float
        Time step as rotor azimuth Delta psi [rad].
    time_index : int
        The time level of the snapshot.
    radius : float
        Rotor tip radius R [m].
    rotor_planes : tuple of float
        Axial position z of each rotor's hub plane [m] (upper first).
    """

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
    """One rotor of a free-vortex-wake solution (time averaged over the last ``averaging_revolutions``).

    Parameters
    ----------
    r : numpy.ndarray
        Panel mid-span stations r = y/R [-].
    inflow : numpy.ndarray
        Total inflow ratio lambda = U_P / (Omega R) [-] at the quarter-chord line (positive down
        through the disk).
    dCT_dr : numpy.ndarray
        Thrust coefficient per unit r [-].
    dCQ_dr : numpy.ndarray
        Torque (= power) coefficient per unit r [-].
    cl : numpy.ndarray
        Section lift coefficient [-].
    cd : numpy.ndarray
        Section drag coefficient [-].
    alpha : numpy.ndarray
        Section angle of attack [rad].
    circulation : numpy.ndarray
        Bound circulation Gamma [m^2/s].
    collective : float
        Collective pitch at r = 0 [rad] (twist added along the blade).
    CT : float
        Rotor thrust coefficient [-].
    CQ : float
        Rotor torque coefficient [-].
    CP : float
        Rotor power coefficient [-] (= CQ).
    CT_history : numpy.ndarray
        Revolution-averaged CT of every simulated revolution (the convergence history).
    CQ_history : numpy.ndarray
        Revolution-averaged CQ of every simulated revolution.
    rotation : str
        ``"counterclockwise"`` or ``"clockwise"``.
    n_blades : int
        Number of blades.
    solidity : float
        The rotor's (thrust-weighted) solidity sigma [-].
    """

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

    CT, CQ, CP, figure_of_merit, efficiency and torque_imbalance are the system totals of the one
    rotor-pair family :class:`coaxrotor.results.RotorSystem` (sums over the rotors, one rotor's disk
    area), as for the coaxial BEMT.

    Parameters
    ----------
    converged : bool
        The wake reached a periodic state within the tolerance (solve) or the trim targets were met (trim).
    message : str
        Why not, where ``converged`` is false.
    n_iterations : int
        Simulated rotor revolutions.
    residual : float
        The convergence measure (solve: the largest change of a rotor's CT between the last two
        revolutions; trim: the largest normalised trim residual).
    reference_area : float
        One rotor's disk area A = pi R^2 [m^2].
    tip_speed : float
        Tip speed Omega R [m/s].
    density : float
        Air density rho [kg/m^3].
    rotors : tuple of FVMRotorResult
        One (single rotor) or two (upper, lower).
    wake_contraction : float
        Radius / R [-] of the upper (or only) rotor's tip vortices where they cross the plane
        ``contraction_plane_distance`` below that rotor, averaged over the tip vortices; NaN if the
        wake does not reach it.
    far_wake_contraction : float
        The developed contraction [-]: the median tip-vortex radius / R of the upper (or only) rotor
        over wake ages of one to two revolutions.
    contraction_plane_distance : float
        Distance [m] below the upper rotor of the plane of ``wake_contraction`` (the lower rotor's plane
        for a coaxial, the same distance for a single rotor).
    wake : WakeGeometry or None
        The final wake geometry (None where the settings' ``keep_wake`` is false).
    settings : FVMSettings
        The settings of the run.
    target_CT : float or None, optional
        The trim target [-] (None for a plain solve).
    n_trim_updates : int, optional
        Control updates of the trim (0 for a plain solve).
    climb_ratio : float, optional
        lambda_inf = V / (Omega R) [-] of the run.
    timings : dict, optional
        Wall-clock seconds by activity.
    averaged_revolutions : int, optional
        Revolutions the reported loads are averaged over: ``averaging_revolutions`` of the
        settings for a plain solve; a trim's window of settled revolutions (A to 2 A).
    """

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
    averaged_revolutions: int = 1

    @property
    def success(self) -> bool:
        """Alias of ``converged`` (SciPy's name)."""
        return self.converged

    @property
    def normalisation(self):
        """The coefficients' basis as the shared ``coaxrotor.results.Normalisation``."""
        return Normalisation(self.reference_area, self.tip_speed, self.density, float(np.sqrt(self.reference_area / np.pi)))

    @property
    def upper(self) -> FVMRotorResult:
        """The upper (or only) rotor's :class:`FVMRotorResult`."""
        return self.rotors[0]

    @property
    def lower(self) -> FVMRotorResult:
        """The lower rotor's :class:`FVMRotorResult` (AttributeError for a single rotor)."""
        if len(self.rotors) < 2:
            raise AttributeError("a single-rotor solution has no lower rotor")
        return self.rotors[1]

    @property
    def rotor(self) -> FVMRotorResult:
        """The only rotor's :class:`FVMRotorResult` (AttributeError for a coaxial)."""
        if len(self.rotors) != 1:
            raise AttributeError("a coaxial solution has .upper and .lower, not .rotor")
        return self.rotors[0]

