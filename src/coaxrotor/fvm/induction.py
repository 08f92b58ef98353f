"""Velocities induced by the wake's vortex elements, shared by the blade solve and the marker march.

:class:`FlowConditions` holds the air and the motion (SI); :class:`WakeInduction` turns the
topology's segment sets into velocities: viscous core radii of the filaments
(``cores.core_radius``, the Squire / Bhagwat-Leishman core growth of docs/theory.md) and the
desingularised Biot-Savart sums of the backend (``kernels``), timed.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..operating import OperatingPoint
from .backend import get_backend
from .cores import core_radius
from .settings import FVMSettings
from .topology import WakeTopology


@dataclass(frozen=True)
class FlowConditions:
    """Air and rotor motion of a free-wake run, SI.

    radius [m] (of the upper or only rotor, the reference); rotor_speed Omega [rad/s]; tip_speed
    Omega R [m/s]; climb_speed V [m/s] (the free stream is -V e_z); density [kg/m^3]; viscosity
    [Pa s]; kinematic_viscosity [m^2/s]; speed_of_sound [m/s]."""

    radius: float
    rotor_speed: float
    tip_speed: float
    climb_speed: float
    density: float
    viscosity: float
    kinematic_viscosity: float
    speed_of_sound: float

    @classmethod
    def of(cls, operating: OperatingPoint, radius: float) -> "FlowConditions":
        """Returns the conditions of ``operating`` (an ``OperatingPoint``) for a rotor of ``radius`` [m]."""
        atm = operating.atmosphere
        return cls(
            radius=radius, rotor_speed=operating.rotor_speed_for(radius), tip_speed=operating.tip_speed_for(radius),
            climb_speed=operating.climb_speed, density=atm.density, viscosity=atm.viscosity,
            kinematic_viscosity=atm.viscosity / atm.density, speed_of_sound=atm.speed_of_sound,
        )  # fmt: skip

    @property
    def free_stream(self) -> np.ndarray:
        """Uniform flow [m/s] of the climb, -V e_z."""
        return np.array([0.0, 0.0, -self.climb_speed])


def far_wake_speed(system_CT: float, climb_speed: float, tip_speed: float) -> float:
    """Returns the descent speed [m/s] of the far wake: the fully developed slipstream of momentum theory,
    V + 2 v_i with v_i from the system thrust coefficient ``system_CT`` on one disk (the two
    slipstreams of a coaxial have merged there): lambda_i = -lambda_c/2 + sqrt(lambda_c^2/4 + CT/2)
    (docs/theory.md, momentum theory). climb_speed V and tip_speed Omega R in m/s."""
    lc = climb_speed / tip_speed
    ct = max(float(system_CT), 1e-5)
    li = -0.5 * lc + math.sqrt(0.25 * lc * lc + 0.5 * ct)
    return (lc + 2.0 * li) * tip_speed


class WakeInduction:
    """Core radii and Biot-Savart sums for one wake.

    Parameters
    ----------
    topology : WakeTopology
        The lines and their segment sets.
    flow : FlowConditions
        Viscosity and rotor speed (core growth with wake age).
    settings : FVMSettings
        ``core_model``, ``squire_coefficient``, ``core_age_offset`` [rad], ``initial_core_radius``
        [m], ``backend``.
    timings : dict
        Accumulates the wall time [s] of the sums under ``"biot_savart"``.
    """

    def __init__(self, topology: WakeTopology, flow: FlowConditions, settings: FVMSettings, timings: dict):
        self.topology = topology
        self.flow = flow
        self.settings = settings
        self.backend = get_backend(settings.backend)
        self.timings = timings

    def filament_core(self, ages, circulation, floor) -> np.ndarray:
        """Returns the viscous core radius [m] (``cores.core_radius``) of filament segments of wake ``ages``
        [rad] and ``circulation`` [m^2/s], at least ``floor`` [m] (inboard filaments)."""
        s = self.settings
        rc = core_radius(
            ages, circulation, self.flow.kinematic_viscosity, self.flow.rotor_speed,
            squire_coefficient=s.squire_coefficient, age_offset=s.core_age_offset,
            initial_radius=s.initial_core_radius,
        )  # fmt: skip
        return np.maximum(rc, floor)

    def filament_sources(self, fil_pos, strength, include_first=True):
        """Free and far-wake filament segments (``WakeTopology.filament_segments``) with their cores.

        ``fil_pos`` (n_fl, L + 1, 3) markers [m]; ``strength`` (n_fl, L) [m^2/s]; ``include_first``
        whether the newest segments are included. Returns (starts [m], ends [m], circulation
        [m^2/s], core radii [m])."""
        starts, ends, gam, ages, floor = self.topology.filament_segments(fil_pos, strength, include_first)
        return starts, ends, gam, self.filament_core(ages, gam, floor)

    def first_segment_cores(self, strength0) -> np.ndarray:
        """Returns the core radii [m] of the newest filament segments (age 0 -> 1, strengths ``strength0`` [m^2/s])."""
        t = self.topology
        return self.filament_core(np.full(t.n_fl, 0.5 * t.step_angle), strength0, t.fl_min_core)

    def induced(self, points, starts, ends, gam, cores) -> np.ndarray:
        """Returns the velocity [m/s] (n, 3) induced at ``points`` (n, 3) [m] by the segments starts -> ends
        [m] of circulation ``gam`` [m^2/s] and core radii ``cores`` [m] (summed, ``core_model``)."""
        t0 = time.perf_counter()
        out = self.backend.induced_velocity_soa(
            np.ascontiguousarray(points.T), np.ascontiguousarray(starts.T), np.ascontiguousarray(ends.T),
            np.ascontiguousarray(gam), np.ascontiguousarray(cores), self.settings.core_model,
            precision=self.settings.precision,
        ).T  # fmt: skip
        self.timings["biot_savart"] += time.perf_counter() - t0
        return out

    def influence(self, points, starts, ends, cores, directions=None) -> np.ndarray:
        """Returns the velocity [m/s] per unit circulation (n_points, n_segments, 3) of every segment
        ``starts`` -> ``ends`` [m] with core radii ``cores`` [m] at every one of ``points`` [m]; with
        ``directions`` (a unit vector per point) its components along them (n_points, n_segments)."""
        return self.backend.influence(points, starts, ends, cores, self.settings.core_model, directions)
