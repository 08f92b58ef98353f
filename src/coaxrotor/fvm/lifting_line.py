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
from numba import njit
from scipy.linalg import lu_factor

from ..airfoils import pack_sections
from ..airfoils.kernels import section_eval_many
from .induction import FlowConditions, WakeInduction
from .kernels import lumped_trailer_strengths
from .settings import FVMSettings
from .state import WakeDiverged
from .topology import AttachedElements, WakeTopology


_E_Z = np.array([0.0, 0.0, 1.0])


def _mapped(components: np.ndarray, strength_map_T) -> np.ndarray:
    """(m, S) velocity components per unit segment strength and the transpose (U, S) of a sparse
    (S, U) strength map -> (m, U) components per unit unknown.

    A sparse product, not dense matmul: these small products must not start BLAS threads, whose
    busy-waiting would compete with the compiled Biot-Savart threads for the cores."""
    return np.asarray(strength_map_T @ components.T).T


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
        # the velocity components the iteration needs: normal at the control points, tangential
        # (e_t) and axial (e_z) at the quarter chords; rows (3n,) per unit segment strength
        rows_at = np.concatenate([cp, qc, qc])
        rows_along = np.concatenate([normals, e_t, np.broadcast_to(_E_Z, qc.shape)])
        comps = ind.influence(rows_at, att.starts, att.ends, att.cores, rows_along)  # (3n, n_seg)
        per_bound = _mapped(comps, att.m_full_T)  # per unit bound circulation (3n, n_unknowns)
        per_lumped = _mapped(comps, att.m_nw_T)  # per unit lumped (near-wake) circulation
        # first filament segments (age 0 -> 1): strength = newest trailer strength
        f0c = ind.first_segment_cores(strength[:, 0])
        per_fresh = ind.influence(rows_at, fil_pos[:, 0], fil_pos[:, 1], f0c, rows_along)  # (3n, n_fl)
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
        lu, piv = lu_factor(a_mat, check_finite=False)
        flow = self.flow
        dth = np.array(dtheta0, dtype=float)
        gamma = np.array(gamma0, dtype=float)
        fresh, lumped = np.empty(topo.n_fl), np.empty(topo.n_unknowns)
        ut, up, alpha, cd = (np.zeros(n_cp) for _ in range(4))
        n_iterations, residual = _decambering(
            lu, piv.astype(np.int64), trailers_cp, qc_map, w_n_fixed, ut_cp, ut_fixed_qc, up_fixed_qc, pitch,
            self.mid_chord, flow.density, flow.viscosity, flow.speed_of_sound, self.section_kinds,
            self.section_params, self.section_blob, *topo.band_maps, s.circulation_iterations,
            s.circulation_tolerance, s.circulation_relaxation, gamma, dth, fresh, lumped, ut, up, alpha, cd,
        )  # fmt: skip
        mid_chord = self.mid_chord
        speed = np.hypot(ut, up)
        cl_circ = 2.0 * gamma / (np.maximum(speed, 1e-9) * mid_chord)
        if not (np.all(np.isfinite(gamma)) and np.all(np.isfinite(dth))):
            raise WakeDiverged("non-finite bound circulation")
        self.timings["blade_solve"] += time.perf_counter() - t0
        return BladeSolution(
            gamma=gamma, fresh=fresh, lumped=lumped, dtheta=dth, residual=residual, n_iterations=n_iterations,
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


@njit(error_model="numpy", cache=True)
def _decambering(lu, piv, trailers_cp, qc_map, w_n_fixed, ut_cp, ut_fixed_qc, up_fixed_qc, pitch, mid_chord, density,
                 viscosity, speed_of_sound, kinds, params, blob, width, band_lo, band_hi, band_tip, panel_band,
                 fl_below, fl_above, fl_sign, iterations, tolerance, relaxation, gamma, dtheta, fresh, lumped, ut, up,
                 alpha, cd):  # fmt: skip
    """The decambering iteration of :meth:`LiftingLine.solve` (serves it alone; module docstring):
    per iteration the tangency condition with the pitch correction, solved with the LU factors
    (``scipy.linalg.lu_factor``: ``lu``, 0-based ``piv``) of the normal-influence matrix, the
    trailers' strengths of the previous iterate (``kernels.lumped_trailer_strengths``), the
    quarter-chord velocities (``qc_map`` rows: tangential, then axial, per unit [bound; fresh;
    lumped] circulation), the section data (``airfoils.kernels.section_eval_many``) and the
    correction dtheta += relaxation (cl_section - cl_circ) / (2 pi), until max |cl_section -
    cl_circ| < ``tolerance`` or ``iterations``. ``gamma`` and ``dtheta`` hold the warm start and
    are overwritten with the result, as are ``fresh``, ``lumped``, ``ut``, ``up``, ``alpha`` and
    ``cd``. Returns (iterations done, last residual)."""
    n = gamma.size
    n_fl = fresh.size
    m = n_fl + n
    trailers = np.empty(m)
    rhs = np.empty(n)
    cl_sec = np.empty(n)
    reynolds = np.empty(n)
    mach = np.empty(n)
    speed = np.empty(n)
    diff = np.empty(n)
    lumped_trailer_strengths(gamma, width, band_lo, band_hi, band_tip, panel_band, fl_below, fl_above, fl_sign,
                             fresh, lumped)  # fmt: skip
    residual = np.inf
    done = 0
    for it in range(iterations):
        done = it + 1
        trailers[:n_fl] = fresh
        trailers[n_fl:] = lumped
        for i in range(n):
            acc = 0.0
            for j in range(m):
                acc += trailers_cp[i, j] * trailers[j]
            rhs[i] = -(w_n_fixed[i] + acc) - dtheta[i] * ut_cp[i]
        # LU solve: row interchanges, unit lower, upper triangle
        for i in range(n):
            k = piv[i]
            if k != i:
                t = rhs[i]
                rhs[i] = rhs[k]
                rhs[k] = t
        for i in range(n):
            acc = rhs[i]
            for j in range(i):
                acc -= lu[i, j] * rhs[j]
            rhs[i] = acc
        for i in range(n - 1, -1, -1):
            acc = rhs[i]
            for j in range(i + 1, n):
                acc -= lu[i, j] * rhs[j]
            rhs[i] = acc / lu[i, i]
        gamma[:] = rhs
        for i in range(n):
            at = 0.0
            az = 0.0
            for j in range(n):
                at += qc_map[i, j] * gamma[j]
                az += qc_map[n + i, j] * gamma[j]
            for j in range(m):
                at += qc_map[i, n + j] * trailers[j]
                az += qc_map[n + i, n + j] * trailers[j]
            ut[i] = ut_fixed_qc[i] - at
            up[i] = up_fixed_qc[i] - az
            speed[i] = math.hypot(ut[i], up[i])
            alpha[i] = pitch[i] - math.atan2(up[i], ut[i])
            reynolds[i] = density * speed[i] * mid_chord[i] / viscosity
            mach[i] = speed[i] / speed_of_sound
        section_eval_many(kinds, params, blob, alpha, reynolds, mach, cl_sec, cd)
        residual = 0.0
        for i in range(n):
            diff[i] = cl_sec[i] - 2.0 * gamma[i] / (max(speed[i], 1e-9) * mid_chord[i])
            residual = max(residual, abs(diff[i]))
        lumped_trailer_strengths(gamma, width, band_lo, band_hi, band_tip, panel_band, fl_below, fl_above, fl_sign,
                                 fresh, lumped)  # fmt: skip
        if residual < tolerance:
            break
        for i in range(n):
            dtheta[i] += relaxation * diff[i] / (2.0 * math.pi)
    return done, residual
