"""Blade (lifting-line / Weissinger-L) solve of the free wake: bound circulation and section loads.

Given the wake (marker positions and filament strengths of a :class:`~coaxrotor.fvm.state.WakeState`)
and the blade poses of every blade of both rotors at one time level, the bound circulation Gamma of
every panel follows from flow tangency at the three-quarter-chord control points, with the induced
velocity of the whole wake, the bound vortices, the chordwise legs and the near wake. Section data
enter through a decambering iteration (docs/theory.md, "Free-vortex wake"; cf. Mukherjee &
Gopalarathnam): the pitch used in the tangency condition is corrected,
theta_eff = theta + dtheta, dtheta <- dtheta + w (cl_section - cl_circ) / (2 pi), with
cl_circ = 2 Gamma / (U c) and cl_section the section model's lift at the angle seen at the quarter
chord, alpha = theta - phi, phi = atan(U_P / U_T), until both agree.

Loads (:meth:`LiftingLine.rotor_loads`): Kutta-Joukowski lift rho U Gamma and section drag
1/2 rho U^2 c cd resolved with the inflow angle into thrust and torque, integrated over the panels
and averaged over each rotor's blades; coefficients on one rotor's disk area and tip speed.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from ..airfoils import pack_sections
from ..airfoils.kernels import section_eval_many
from .induction import FlowConditions, WakeInduction
from .settings import FVMSettings
from .state import WakeDiverged
from .topology import AttachedElements, WakeTopology


def _project(influence: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """(n, S, 3) unit-strength velocities at n points and a unit direction (n, 3) per point -> the
    velocity components along them (n, S)."""
    return np.einsum("isk,ik->is", influence, directions)


def _mapped(components: np.ndarray, strength_map_T) -> np.ndarray:
    """(m, S) velocity components per unit segment strength and the transpose (U, S) of a sparse
    (S, U) strength map -> (m, U) components per unit unknown.

    A sparse product, not dense matmul: these small products must not start BLAS threads, whose
    busy-waiting would compete with the compiled Biot-Savart threads for the cores."""
    return np.asarray(strength_map_T @ components.T).T


def _matvec(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """(m, U) @ (U,) without BLAS (see :func:`_mapped`)."""
    return np.einsum("iu,u->i", matrix, vector)


def pack_blade_sections(topology: WakeTopology):
    """Returns the section data of every panel of every blade of ``topology``
    (``airfoils.pack_sections``: kinds, parameters, blob), in global panel order."""
    compiled = []
    for ei, _ in topology.blades:
        blade = topology.entries[ei].rotor.blade
        compiled.extend(blade.section_at(float(r)).compile() for r in topology.entries[ei].disc.mid_r)
    return pack_sections(compiled)


@dataclass(frozen=True)
class BladeSolution:
    """Blade solution at one time level; arrays over every panel of every blade (global order).

    gamma : bound circulation [m^2/s]; fresh : (n_fl,) newest filament segment strengths [m^2/s];
    lumped : lumped band circulation per panel [m^2/s]; dtheta : decambering pitch correction
    [rad]; residual : max |cl_section - cl_circ| of the last iteration; n_iterations : decambering
    iterations; ut, up : tangential and perpendicular (down through the disk) relative velocity at
    the quarter chord [m/s]; alpha : angle of attack [rad]; cl : circulatory lift coefficient
    2 Gamma / (U c); cd : section drag coefficient; poses : ``blades.BladePose`` per blade;
    attached : the :class:`~coaxrotor.fvm.topology.AttachedElements` at this level."""

    gamma: np.ndarray
    fresh: np.ndarray
    lumped: np.ndarray
    dtheta: np.ndarray
    residual: float
    n_iterations: int
    ut: np.ndarray
    up: np.ndarray
    alpha: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    poses: list
    attached: AttachedElements


class LiftingLine:
    """Weissinger-L blade solve with section-data (decambering) iteration, for every blade at once.

    Parameters
    ----------
    topology : WakeTopology
    induction : WakeInduction
        Core radii and Biot-Savart sums.
    flow : FlowConditions
    settings : FVMSettings
        ``circulation_iterations``, ``circulation_tolerance``, ``circulation_relaxation``,
        ``core_model``.
    sections : tuple
        ``pack_blade_sections(topology)``.
    timings : dict
        Accumulates the wall time [s] of the solves under ``"blade_solve"``.
    """

    def __init__(self, topology: WakeTopology, induction: WakeInduction, flow: FlowConditions,
                 settings: FVMSettings, sections, timings: dict):  # fmt: skip
        self.topology = topology
        self.induction = induction
        self.flow = flow
        self.settings = settings
        self.section_kinds, self.section_params, self.section_blob = sections
        self.mid_chord = np.concatenate([topology.entries[ei].disc.mid_chord for ei, _ in topology.blades])
        self.timings = timings

    def blade_motion(self, points: np.ndarray) -> np.ndarray:
        """Returns the velocity [m/s] of blade points (n_panels_total, 3) [m], one per panel in global order
        (rigid rotation about the z axis of each rotor)."""
        t = self.topology
        omega = self.flow.rotor_speed
        out = np.empty_like(points)
        start = 0
        for ei, _ in t.blades:
            e = t.entries[ei]
            n = e.disc.n_panels
            p = points[start : start + n]
            out[start : start + n, 0] = -e.sign * omega * p[:, 1]
            out[start : start + n, 1] = e.sign * omega * p[:, 0]
            out[start : start + n, 2] = 0.0
            start += n
        return out

    def solve(self, poses, positions, strength, gamma0, dtheta0) -> BladeSolution:
        """Bound circulation for the blade ``poses`` in the wake ``positions`` (families, [m]) with
        filament strengths ``strength`` (n_fl, L) [m^2/s], from the warm start ``gamma0`` [m^2/s] and
        ``dtheta0`` [rad] (neither is modified). The newest filament segments take the strength
        of the solution (``BladeSolution.fresh``). Returns the :class:`BladeSolution`; raises
        ``WakeDiverged`` on non-finite values."""
        t0 = time.perf_counter()
        s = self.settings
        topo, ind = self.topology, self.induction
        fil_pos = positions[0]
        cp = np.concatenate([p.control_points for p in poses])
        qc = np.concatenate([p.quarter_chord_mid for p in poses])
        normals = np.concatenate([p.normals for p in poses])
        e_t = np.concatenate([np.broadcast_to(p.tangential, p.control_points.shape) for p in poses])
        pitch = np.concatenate([p.mid_pitch for p in poses])
        n_cp = cp.shape[0]
        targets = np.concatenate([cp, qc])
        att = topo.attached_elements(poses, positions)
        infl = ind.influence(targets, att.starts, att.ends, att.cores)  # (2n, n_seg, 3)
        # velocity components the iteration needs: normal at the control points, tangential (e_t)
        # and axial (e_z) at the quarter chords; (3n, n_seg)
        comps = np.concatenate([_project(infl[:n_cp], normals), _project(infl[n_cp:], e_t), infl[n_cp:, :, 2]])
        per_bound = _mapped(comps, att.m_full_T)  # per unit bound circulation (3n, n_unknowns)
        per_lumped = _mapped(comps, att.m_nw_T)  # per unit lumped (near-wake) circulation
        # first filament segments (age 0 -> 1): strength = newest trailer strength
        f0c = ind.first_segment_cores(strength[:, 0])
        infl_f0 = ind.influence(targets, fil_pos[:, 0], fil_pos[:, 1], f0c)  # (2n, n_fl, 3)
        per_fresh = np.concatenate([_project(infl_f0[:n_cp], normals), _project(infl_f0[n_cp:], e_t),
                                    infl_f0[n_cp:, :, 2]])  # fmt: skip
        a_mat = per_bound[:n_cp]
        # the trailers' part of the normal velocity, and the quarter-chord (e_t, e_z) velocities per
        # unit [bound; fresh; lumped] (2n, n_unknowns + n_fl + n_unknowns)
        trailers_cp = np.concatenate([per_fresh[:n_cp], -per_lumped[:n_cp]], axis=1)
        qc_map = np.concatenate([per_bound[n_cp:], per_fresh[n_cp:], -per_lumped[n_cp:]], axis=1)
        # everything else is fixed during the iteration
        fs, fe, fg, fc = ind.filament_sources(fil_pos, strength, include_first=False)
        v_fixed = ind.induced(targets, fs, fe, fg, fc) + self.flow.free_stream
        w_fixed_cp = v_fixed[:n_cp] - self.blade_motion(cp)
        w_fixed_qc = v_fixed[n_cp:] - self.blade_motion(qc)
        ut_cp = -np.einsum("ik,ik->i", w_fixed_cp, e_t)
        w_n_fixed = np.einsum("ik,ik->i", w_fixed_cp, normals)
        ut_fixed_qc = -np.einsum("ik,ik->i", w_fixed_qc, e_t)
        up_fixed_qc = -w_fixed_qc[:, 2]
        if not np.all(np.isfinite(a_mat)):
            raise WakeDiverged("non-finite blade influence matrix")
        lu = lu_factor(a_mat, check_finite=False)
        mid_chord = self.mid_chord
        flow = self.flow
        dth = np.array(dtheta0, dtype=float)
        gamma = np.array(gamma0, dtype=float)
        fresh, lumped = topo.trailer_strengths(gamma)
        cd = alpha = ut = up = np.zeros(n_cp)
        cl_sec = np.empty(n_cp)
        residual = np.inf
        for it in range(s.circulation_iterations):
            trailers = np.concatenate([fresh, lumped])
            rhs = -(w_n_fixed + _matvec(trailers_cp, trailers)) - dth * ut_cp
            gamma = lu_solve(lu, rhs, check_finite=False)
            v_qc = _matvec(qc_map, np.concatenate([gamma, trailers]))
            ut = ut_fixed_qc - v_qc[:n_cp]
            up = up_fixed_qc - v_qc[n_cp:]
            speed = np.hypot(ut, up)
            alpha = pitch - np.arctan2(up, ut)
            reynolds = flow.density * speed * mid_chord / flow.viscosity
            mach = speed / flow.speed_of_sound
            cd = np.empty(n_cp)
            section_eval_many(self.section_kinds, self.section_params, self.section_blob, alpha, reynolds, mach, cl_sec, cd)
            diff = cl_sec - 2.0 * gamma / (np.maximum(speed, 1e-9) * mid_chord)
            residual = float(np.max(np.abs(diff)))
            fresh, lumped = topo.trailer_strengths(gamma)
            if residual < s.circulation_tolerance:
                break
            dth = dth + s.circulation_relaxation * diff / (2.0 * math.pi)
        speed = np.hypot(ut, up)
        cl_circ = 2.0 * gamma / (np.maximum(speed, 1e-9) * mid_chord)
        if not (np.all(np.isfinite(gamma)) and np.all(np.isfinite(dth))):
            raise WakeDiverged("non-finite bound circulation")
        self.timings["blade_solve"] += time.perf_counter() - t0
        return BladeSolution(
            gamma=gamma, fresh=fresh, lumped=lumped, dtheta=dth, residual=residual, n_iterations=it + 1,
            ut=ut, up=up, alpha=alpha, cl=cl_circ, cd=cd, poses=poses, attached=att,
        )  # fmt: skip

    def rotor_loads(self, blade: BladeSolution) -> list[dict]:
        """Returns per rotor a dict of the loads of ``blade``: CT, CQ (on one rotor's disk area pi R^2, tip speed
        Omega R and density), dCT_dr, dCQ_dr (per unit r/R), inflow U_P / (Omega R), cl, cd,
        alpha [rad] and circulation [m^2/s] per panel, averaged over the rotor's blades."""
        t, flow = self.topology, self.flow
        rho, omega_r, R = flow.density, flow.tip_speed, flow.radius
        area = math.pi * R**2
        gamma, ut, up, cd = blade.gamma, blade.ut, blade.up, blade.cd
        speed = np.hypot(ut, up)
        phi = np.arctan2(up, ut)
        drag = 0.5 * rho * speed**2 * self.mid_chord * cd
        d_thrust = rho * gamma * ut - drag * np.sin(phi)  # N/m
        d_inplane = rho * gamma * up + drag * np.cos(phi)
        out = []
        for ei, e in enumerate(t.entries):
            disc = e.disc
            n = disc.n_panels
            idx = [gb for gb, (ej, _) in enumerate(t.blades) if ej == ei]
            sl = [slice(t.panel_offset[gb], t.panel_offset[gb] + n) for gb in idx]
            y = disc.mid_r * R
            dT = np.mean([d_thrust[s] for s in sl], axis=0)  # per blade, N/m
            dQ = np.mean([d_inplane[s] for s in sl], axis=0) * y
            nb = disc.n_blades
            q_ref = rho * area * omega_r**2
            out.append(
                dict(
                    CT=float(nb * np.sum(dT * disc.width) / q_ref),
                    CQ=float(nb * np.sum(dQ * disc.width) / (q_ref * R)),
                    dCT_dr=nb * dT * R / q_ref,
                    dCQ_dr=nb * dQ / q_ref,
                    inflow=np.mean([up[s] for s in sl], axis=0) / omega_r,
                    cl=np.mean([blade.cl[s] for s in sl], axis=0),
                    cd=np.mean([cd[s] for s in sl], axis=0),
                    alpha=np.mean([blade.alpha[s] for s in sl], axis=0),
                    circulation=np.mean([gamma[s] for s in sl], axis=0),
                )
            )
        return out
