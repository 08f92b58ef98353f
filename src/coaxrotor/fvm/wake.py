"""The wake of one or two rotors as a marker problem: blade kinematics, the starting wake and the
derivative (marker velocities) of a :class:`~coaxrotor.fvm.state.WakeState`.

The governing equation of the markers is the paper's Eq. 20, d r / d psi + d r / d zeta = V(r) / Omega
(``coaxrotor.fvm.integrators``); :meth:`RotorWakeProblem.derivative` gives V at every marker of a
state: it solves the blades (``lifting_line``) in that state's wake, then sums the Biot-Savart
velocities of every element (``induction``) at the free markers, adds the curvature
self-induction (``filaments``), the prescribed near-wake and far-wake motion and the free stream.
It never modifies the state; it returns the velocities, the blade solution and the state to
continue from (:class:`~coaxrotor.fvm.state.Evaluation`). The model is described in the
``coaxrotor.fvm.solver`` module docstring, docs/fvm.md and docs/theory.md.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..operating import OperatingPoint
from .blades import blade_pose
from .filaments import curvature_self_induction
from .induction import FlowConditions, WakeInduction, far_wake_speed
from .lifting_line import BladeSolution, LiftingLine, pack_blade_sections
from .results import WakeGeometry
from .settings import FVMSettings
from .state import Evaluation, WakeDiverged, WakeState
from .topology import RotorEntry, WakeTopology, root_release_from_loading

#: a marker speed above this many tip speeds marks a diverged wake
DIVERGED_SPEED_RATIO = 20.0


class RotorWakeProblem:
    """The wake of one or two rotors as a marker problem (``integrators.MarkerProblem``).

    Families of marker lines: 0 = lumped free filaments (n_fl, L + 1, 3), 1 = near-wake trailers
    (n_nwl, n_nw + 1, 3). The problem holds configuration only (rotors, air, settings, topology,
    caches and timings); everything that changes during the march is in the :class:`WakeState`.

    Parameters
    ----------
    entries : list of RotorEntry
        The rotors (upper or only first) with their blade discretisations.
    operating : OperatingPoint
        Rotor speed, climb speed [m/s] and air.
    settings : FVMSettings
    collectives : sequence of float
        Collective pitch [rad] per rotor at r = 0, the default controls of :meth:`start_state`.
    """

    def __init__(self, entries: Sequence[RotorEntry], operating: OperatingPoint, settings: FVMSettings,
                 collectives: Sequence[float]):  # fmt: skip
        self.settings = settings
        self.flow = FlowConditions.of(operating, entries[0].rotor.radius)
        self.initial_collectives = tuple(float(c) for c in collectives)
        self.step_angle = settings.azimuth_step
        self.steps_per_rev = settings.steps_per_revolution
        self.evaluations = 0
        self.timings = {"biot_savart": 0.0, "blade_solve": 0.0}
        self._pose_cache: dict = {}
        self._by_release: dict = {}
        self._sector_rows: dict = {}
        self._use(WakeTopology(entries, settings))

    def _use(self, topology: WakeTopology):
        """Make ``topology`` (and its induction and blade solve) the current one."""
        got = self._by_release.get(topology.root_release)
        if got is None:
            if not self._by_release:
                self._sections = pack_blade_sections(topology)
            ind = WakeInduction(topology, self.flow, self.settings, self.timings)
            got = (topology, ind, LiftingLine(topology, ind, self.flow, self.settings, self._sections, self.timings))
            self._by_release[topology.root_release] = got
        self.topology, self.induction, self.lifting_line = got
        self._pose_cache.clear()

    def _for(self, state: WakeState):
        """The topology of ``state`` (its root release) as the current one."""
        if state.root_release != self.topology.root_release:
            self._use(self.topology.with_root_release(state.root_release))

    # ------------------------------------------------------------------ shorthands
    @property
    def entries(self) -> list[RotorEntry]:
        """The rotors (``topology.RotorEntry``), upper or only first."""
        return self.topology.entries

    @property
    def radius(self) -> float:
        """Reference radius R [m]."""
        return self.flow.radius

    @property
    def rotor_speed(self) -> float:
        """Omega [rad/s]."""
        return self.flow.rotor_speed

    @property
    def tip_speed(self) -> float:
        """Omega R [m/s]."""
        return self.flow.tip_speed

    @property
    def climb_speed(self) -> float:
        """V [m/s]."""
        return self.flow.climb_speed

    @property
    def density(self) -> float:
        """[kg/m^3]."""
        return self.flow.density

    @property
    def n_fl(self) -> int:
        """Number of lumped free filaments."""
        return self.topology.n_fl

    @property
    def n_ages(self) -> int:
        """Segments L of every filament."""
        return self.topology.n_ages

    @property
    def rotation_senses(self) -> list[np.ndarray]:
        """Rotation sense about +z of the rotor trailing each line, per family (rotating-frame schemes)."""
        return self.topology.rotation_senses

    # ------------------------------------------------------------------ kinematics
    def blade_azimuth(self, k: int, gb: int) -> float:
        """Returns the azimuth [rad] of global blade ``gb`` at time level ``k``."""
        ei, b = self.topology.blades[gb]
        e = self.topology.entries[ei]
        return e.phase + e.sign * (k * self.step_angle + 2.0 * math.pi * b / e.disc.n_blades)

    def poses(self, k: int, collectives: Sequence[float] | None = None) -> list:
        """Returns the ``blades.BladePose`` of every blade at level ``k`` with ``collectives`` [rad] (default:
        the problem's initial ones)."""
        col = self.initial_collectives if collectives is None else tuple(float(c) for c in collectives)
        key = (k, col)
        p = self._pose_cache.get(key)
        if p is None:
            t = self.topology
            p = []
            for gb, (ei, _) in enumerate(t.blades):
                e = t.entries[ei]
                p.append(blade_pose(e.disc, self.blade_azimuth(k, gb), e.sign, e.hub_height, col[ei]))
            if len(self._pose_cache) > 8:
                self._pose_cache.clear()
            self._pose_cache[key] = p
        return p

    def boundary(self, k: int, state: WakeState | None = None) -> list[np.ndarray]:
        """Returns the age-0 marker positions [m] at level ``k``, one (n_lines, 3) array per family: the
        trailing-edge nodes the lines leave from, with the collectives of ``state`` (default: the
        initial collectives)."""
        if state is not None:
            self._for(state)
        poses = self.poses(k, None if state is None else state.collectives)
        t = self.topology
        fb = np.array([poses[gb].trailing_edge_nodes[n] for gb, n in zip(t.fl_blade, t.fl_node)]).reshape(-1, 3)
        # (0, 3) when every trailing-edge node releases a filament (trailed_filaments = n_panels)
        nb = np.array([poses[gb].trailing_edge_nodes[n] for gb, n in zip(t.nw_blade, t.nw_node)]).reshape(-1, 3)
        return [fb, nb]

    # ------------------------------------------------------------------ starting wake
    def _inflow_estimate(self, e: RotorEntry, collective: float) -> tuple[float, float, float]:
        """(climb ratio, induced inflow ratio, CT) from uniform-inflow blade-element momentum theory."""
        sigma = e.rotor.solidity
        theta75 = collective + float(e.rotor.blade.twist_at(np.array([0.75]))[0])
        lc = self.climb_speed / self.tip_speed
        a = 2.0 * math.pi
        ct = 1e-3
        for _ in range(50):
            li = -0.5 * lc + math.sqrt(0.25 * lc * lc + max(ct, 1e-4) / 2.0)
            ct = 0.5 * sigma * a * (theta75 / 3.0 - 0.5 * (lc + li))
        li = -0.5 * lc + math.sqrt(0.25 * lc * lc + max(ct, 1e-4) / 2.0)
        return lc, li, max(ct, 1e-4)

    def initial_positions(self, collectives: Sequence[float] | None = None) -> list[np.ndarray]:
        """Returns the prescribed helical wake [m] at level 0 (families as the state's positions).

        Landgrebe-type contraction r = A + (1-A) exp(-L zeta) (Landgrebe's prescribed wake as given
        in Leishman, Principles of Helicopter Aerodynamics, 2nd ed., ch. 10; A = 0.78 in hover, the
        momentum value sqrt((lc+li)/(lc+2li)) when larger, L = 0.145 + 27 CT) and a descent rate
        that grows from lc + li at the blade to the momentum far-wake value lc + 2 li over one blade
        passage; ``collectives`` [rad] default to the initial ones."""
        return self._prescribed_wake(self.initial_collectives if collectives is None else collectives)[0]

    def _prescribed_wake(self, collectives):
        """(positions, far-wake speed [m/s]) of the starting wake for ``collectives`` [rad]."""
        d = self.step_angle
        t = self.topology
        poses = self.poses(0, collectives)
        est = [self._inflow_estimate(e, c) for e, c in zip(t.entries, collectives)]
        v_far = far_wake_speed(sum(x[2] for x in est), self.climb_speed, self.tip_speed)
        fil = np.empty((t.n_fl, t.n_ages + 1, 3))
        zeta = np.arange(t.n_ages + 1) * d
        for i in range(t.n_fl):
            fil[i] = self._prescribed_line(poses, est, t.fl_blade[i], t.fl_node[i], zeta)
        nw = np.empty((t.n_nwl, t.n_nw + 1, 3))
        zeta_nw = np.arange(t.n_nw + 1) * d
        for i in range(t.n_nwl):
            nw[i] = self._prescribed_line(poses, est, t.nw_blade[i], t.nw_node[i], zeta_nw)
        return [fil, nw], v_far

    def _prescribed_line(self, poses, est, gb, node, zeta):
        ei = self.topology.blades[gb][0]
        e = self.topology.entries[ei]
        lc, li, ct = est[ei]
        a_far = max(0.78, math.sqrt((lc + li) / (lc + 2.0 * li)))
        lam = 0.145 + 27.0 * ct
        te = poses[gb].trailing_edge_nodes[node]
        rho0 = math.hypot(te[0], te[1])
        psi0 = math.atan2(te[1], te[0])
        contraction = a_far + (1.0 - a_far) * np.exp(-lam * zeta)
        zt = 2.0 * math.pi / e.disc.n_blades
        z = te[2] - self.radius * ((lc + 2.0 * li) * zeta - li * zt * (1.0 - np.exp(-zeta / zt)))
        ang = psi0 - e.sign * zeta
        return np.stack([rho0 * contraction * np.cos(ang), rho0 * contraction * np.sin(ang), z], axis=1)

    def start_state(self, collectives: Sequence[float] | None = None) -> WakeState:
        """Returns the state at level 0: the prescribed wake for ``collectives`` [rad] (default: the initial
        ones), the root filament placed from the first loading (``root_vortex="centroid"`` with one
        trailed filament), and the filament strengths matched to the blade loading by three passes."""
        col = self.initial_collectives if collectives is None else tuple(float(c) for c in collectives)
        self._use(self.topology.with_root_release(()))
        t = self.topology
        zeros = np.zeros(t.n_unknowns)
        pos, v_far = self._prescribed_wake(col)
        if self.settings.root_vortex == "centroid" and self.settings.trailed_filaments == 1:
            sol = self.lifting_line.solve(self.poses(0, col), pos, np.zeros((t.n_fl, t.n_ages)), zeros, zeros)
            self._use(t.with_root_release(root_release_from_loading(t.entries, sol.gamma, t.panel_offset, t.blades)))
            t = self.topology
            pos, v_far = self._prescribed_wake(col)
        # level 0: a few passes so the initial filament strengths match the blade loading
        strength = np.zeros((t.n_fl, t.n_ages))
        gamma, dtheta = zeros, zeros
        for _ in range(3):
            sol = self.lifting_line.solve(self.poses(0, col), pos, strength, gamma, dtheta)
            gamma, dtheta = sol.gamma, sol.dtheta
            strength = np.repeat(sol.fresh[:, None], t.n_ages, axis=1)
        return WakeState(
            time_index=0, positions=pos, strength=strength, strength_level=-1, bound_circulation=gamma,
            pitch_correction=dtheta, collectives=col, far_wake_speed=v_far, root_release=t.root_release,
        )  # fmt: skip

    # ------------------------------------------------------------------ derivative
    def solve_blades(self, state: WakeState, collectives: Sequence[float] | None = None) -> BladeSolution:
        """Returns the blade solution at the state's level in its wake (``lifting_line.LiftingLine.solve``), with
        the state's collectives or ``collectives`` [rad] (the frozen-wake trim Jacobian)."""
        self._for(state)
        k = state.time_index
        strength = self.topology.strength_for_level(state.strength, state.strength_level, k)
        poses = self.poses(k, state.collectives if collectives is None else collectives)
        return self.lifting_line.solve(poses, state.positions, strength, state.bound_circulation, state.pitch_correction)

    def strengths_after(self, state: WakeState, blade: BladeSolution) -> np.ndarray:
        """Returns the filament segment strengths (n_fl, L) [m^2/s] at the level of ``state`` once
        ``blade`` (solved on that state) gives the newest segments theirs."""
        s = self.topology.strength_for_level(state.strength, state.strength_level, state.time_index)
        s[:, 0] = blade.fresh
        return s

    def derivative(self, state: WakeState, accept: bool) -> Evaluation:
        """Marker velocities [m/s] of ``state`` (solving its blades first); ``state`` is not modified.

        ``accept`` is True when the state's positions are the accepted (corrected) geometry of its
        level: the returned state then carries the filament strengths of that level (the level is
        committed, and its loads are ``rotor_loads(evaluation.blade)``); otherwise (a predicted
        geometry) only the warm start of the next blade solve changes. Returns an ``Evaluation``
        (velocities, state to continue from, blade solution)."""
        self.evaluations += 1
        blade = self.solve_blades(state)
        strength = self.strengths_after(state, blade)
        velocities = self._velocities(state, blade, strength)
        warm = dict(bound_circulation=blade.gamma, pitch_correction=blade.dtheta)
        if accept:
            nxt = state.replace(strength=strength, strength_level=state.time_index, **warm)
        else:
            nxt = state.replace(**warm)
        return Evaluation(velocities, nxt, blade)

    def marker_velocities(self, state: WakeState, blade: BladeSolution) -> list[np.ndarray]:
        """Returns the velocity [m/s] of every marker of ``state`` given its blade solution ``blade``
        (:meth:`solve_blades` on the same state): [filaments (n_fl, L + 1, 3), near wake
        (n_nwl, n_nw + 1, 3)]. Raises ``WakeDiverged`` on non-finite or runaway velocities."""
        self._for(state)
        return self._velocities(state, blade, self.strengths_after(state, blade))

    def _velocities(self, state, blade, strength):
        t, ind = self.topology, self.induction
        k = state.time_index
        fil_pos, nw_pos = state.positions
        att = blade.attached
        att_g = att.m_full @ blade.gamma - att.m_nw @ blade.lumped
        fs, fe, fg, fc = ind.filament_sources(fil_pos, strength, include_first=True)
        src_s = np.concatenate([att.starts, fs])
        src_e = np.concatenate([att.ends, fe])
        src_g = np.concatenate([att_g, fg])
        src_c = np.concatenate([att.cores, fc])
        Lf = t.n_free
        free_nw = self.settings.near_wake == "free"
        tgt = fil_pos[:, : Lf + 1].reshape(-1, 3)
        if free_nw:
            tgt = np.concatenate([tgt, nw_pos.reshape(-1, 3)])
        sector = self._sector_targets(free_nw)
        if sector is None:
            v = ind.induced(tgt, src_s, src_e, src_g, src_c) + self.flow.free_stream
        else:  # sum at the first sector's markers, rotate to the others
            rows, source, turns = sector
            v_first = ind.induced(tgt[rows], src_s, src_e, src_g, src_c)
            v = np.einsum("tij,tj->ti", turns, v_first[source]) + self.flow.free_stream
        n_f = t.n_fl * (Lf + 1)
        v_fil_free = v[:n_f].reshape(t.n_fl, Lf + 1, 3)
        if free_nw:
            v_nw = v[n_f:].reshape(t.n_nwl, t.n_nw + 1, 3)
        else:
            v_nw, v_release = self._prescribed_near_wake_velocity(blade)
            # the filaments leave the near-wake region with it: they become free after n_nw steps
            v_fil_free[:, : t.n_nw + 1] = v_release[:, None, :]
        if self.settings.self_induction_correction:
            v_fil_free[:, 1:Lf] += self._self_induction(fil_pos[:, : Lf + 1], strength[:, :Lf])
        # trailing-edge markers: remove their own blade's bound vortex and legs
        n_att = att.n_att
        te_pts = np.concatenate([fil_pos[:, 0], nw_pos[:, 0]])
        te_owner = np.concatenate([t.fl_blade, t.nw_blade])
        own = ind.influence(te_pts, att.starts[:n_att], att.ends[:n_att], att.cores[:n_att])
        own_strength = np.where(te_owner[:, None] == att.owner[None, :n_att], att_g[None, :n_att], 0.0)
        corr = np.einsum("isk,is->ik", own, own_strength)
        v_fil_free[:, 0] -= corr[: t.n_fl]
        if free_nw:
            v_nw[:, 0] -= corr[t.n_fl :]
        v_fil = np.empty_like(fil_pos)
        v_fil[:, : Lf + 1] = v_fil_free
        if t.n_ages > Lf:
            v_fil[:, Lf + 1 :, 0:2] = 0.0
            v_fil[:, Lf + 1 :, 2] = -state.far_wake_speed
        if not (np.all(np.isfinite(v_fil)) and np.all(np.isfinite(v_nw))):
            raise WakeDiverged(f"non-finite marker velocities at step {k}")
        # a marker moving at many tip speeds (a singular core, an unstable step) is a diverged
        # wake even while its numbers are still finite
        v_peak = max(float(np.max(np.abs(v_fil))), float(np.max(np.abs(v_nw))) if v_nw.size else 0.0)
        if v_peak > DIVERGED_SPEED_RATIO * max(self.tip_speed, abs(self.climb_speed)):
            raise WakeDiverged(f"marker speed {v_peak:.3g} m/s at step {k} exceeds "
                               f"{DIVERGED_SPEED_RATIO:g} tip speeds")
        return [v_fil, v_nw]

    def _sector_targets(self, free_nw: bool):
        """The symmetric evaluation of the marker velocities (``FVMSettings.sector_symmetry``): None
        where it is off or the wake has no symmetry (g = 1), else (rows of the first sector's
        markers in the target list of :meth:`_velocities`, per target row its source among those
        rows, per target row the (3, 3) rotation about the shaft that takes the source's velocity to
        it), from ``topology.WakeTopology.sector_images``; cached per topology."""
        t = self.topology
        if not self.settings.sector_symmetry or t.sector_count == 1:
            return None
        key = t.root_release  # free_nw is the settings' near_wake, fixed for the problem
        got = self._sector_rows.get(key)
        if got is None:
            g = t.sector_count
            families = [(0, t.n_fl, t.n_free + 1)] + ([(1, t.n_nwl, t.n_nw + 1)] if free_nw else [])
            rows, source, rotation = [], [], []
            full = first = 0
            for family, n_lines, n_points in families:
                images = t.sector_images(family)
                ages = np.arange(n_points)
                rows.append(full + (images.fundamental[:, None] * n_points + ages).ravel())
                source.append(first + (images.source[:, None] * n_points + ages).ravel())
                rotation.append(np.repeat(images.rotation, n_points))
                full += n_lines * n_points
                first += images.fundamental.size * n_points
            angle = 2.0 * math.pi * np.arange(g) / g
            c, s = np.cos(angle), np.sin(angle)
            z, one = np.zeros(g), np.ones(g)
            turn = np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, one], -1)], 1)
            got = (np.concatenate(rows), np.concatenate(source), np.ascontiguousarray(turn[np.concatenate(rotation)]))
            self._sector_rows[key] = got
        return got

    def _prescribed_near_wake_velocity(self, blade: BladeSolution):
        """Near-wake trailers descend rigidly at the blade's local inflow U_P (interpolated from the
        panel mid-spans to the nodes, held constant beyond the end panels), without radial or
        tangential motion (the "prescribed" near wake); the filaments' markers of the same ages
        (1..n_nw) move the same way, so the tip vortex becomes free where the near wake ends.
        Returns (near-wake velocities, release-node velocities per filament) [m/s]."""
        t = self.topology
        out = np.zeros((t.n_nwl, t.n_nw + 1, 3))
        release = np.zeros((t.n_fl, 3))
        up = blade.up
        for gb, (ei, _) in enumerate(t.blades):
            disc = t.entries[ei].disc
            off = t.panel_offset[gb]
            node_up = np.interp(disc.node_r, disc.mid_r, up[off : off + disc.n_panels])
            sel = t.nw_blade == gb
            out[sel, :, 2] = -node_up[t.nw_node[sel]][:, None]
            sel = t.fl_blade == gb
            release[sel, 2] = -node_up[t.fl_node[sel]]
        return out, release

    def _self_induction(self, pos, strength):
        """Curvature self-induction [m/s] at interior markers 1..Lf-1 (``filaments``)."""
        g = 0.5 * (strength[:, :-1] + strength[:, 1:])
        ages = np.arange(1, pos.shape[1] - 1) * self.step_angle
        rc = self.induction.filament_core(np.broadcast_to(ages, g.shape), g, self.topology.fl_min_core[:, None])
        return curvature_self_induction(pos, strength, rc, self.settings.core_model)

    # ------------------------------------------------------------------ loads
    def rotor_loads(self, blade: BladeSolution) -> list[dict]:
        """Returns the per-rotor loads of the blade solution ``blade`` (``LiftingLine.rotor_loads``)."""
        return self.lifting_line.rotor_loads(blade)

    def instantaneous_totals(self, state: WakeState, collectives: Sequence[float]) -> list[tuple[float, float]]:
        """Returns (CT, CQ) per rotor at the level of ``state`` with its wake frozen and ``collectives`` [rad]
        (the frozen-wake trim Jacobian); the state is not modified."""
        loads = self.rotor_loads(self.solve_blades(state, collectives))
        return [(r["CT"], r["CQ"]) for r in loads]

    # ------------------------------------------------------------------ outputs
    def wake_geometry(self, state: WakeState) -> WakeGeometry:
        """Returns the markers [m], strengths [m^2/s] and core radii [m] of ``state`` as a ``WakeGeometry``."""
        self._for(state)
        t = self.topology
        fil, nw = state.positions
        strength = state.strength
        ages = (np.arange(t.n_ages) + 0.5) * self.step_angle
        cores = self.induction.filament_core(np.broadcast_to(ages, strength.shape), strength, t.fl_min_core[:, None])
        poses = self.poses(state.time_index, state.collectives)
        fl_radius = np.array([t.entries[t.fl_rotor[i]].disc.node_r[t.fl_node[i]] for i in range(t.n_fl)])
        return WakeGeometry(
            filaments=fil.copy(),
            filament_rotor=t.fl_rotor.copy(),
            filament_blade=np.array([t.blades[gb][1] for gb in t.fl_blade]),
            filament_radius=fl_radius,
            filament_circulation=strength.copy(),
            filament_core_radius=cores,
            free_ages=t.n_free,
            near_wake=nw.copy(),
            near_wake_rotor=np.array([t.blades[gb][0] for gb in t.nw_blade]),
            blades=np.array([p.quarter_chord_nodes for p in poses]) if len({p.quarter_chord_nodes.shape for p in poses}) == 1 else np.zeros((0, 0, 3)),
            blade_rotor=np.array([ei for ei, _ in t.blades]),
            step_angle=self.step_angle,
            time_index=state.time_index,
            radius=self.radius,
            rotor_planes=tuple(e.hub_height for e in t.entries),
        )

    def _tip_lines(self, rotor_index):
        t = self.topology
        return [i for i in range(t.n_fl)
                if t.fl_rotor[i] == rotor_index and t.fl_node[i] == t.entries[rotor_index].disc.n_panels]  # fmt: skip

    def tip_vortex_radius_at(self, positions, plane_z, rotor_index=0) -> float:
        """Returns the mean radius / R where the tip filaments of rotor ``rotor_index`` first cross the
        plane z = ``plane_z`` [m], from the marker ``positions`` (families) [m]; NaN if none does."""
        fil = positions[0]
        radii = []
        for i in self._tip_lines(rotor_index):
            z = fil[i, : self.topology.n_free + 1, 2]
            below = np.nonzero(z <= plane_z)[0]
            if below.size == 0 or below[0] == 0:
                continue
            j = below[0]
            t = (z[j - 1] - plane_z) / (z[j - 1] - z[j])
            p = fil[i, j - 1] + t * (fil[i, j] - fil[i, j - 1])
            radii.append(math.hypot(p[0], p[1]))
        return float(np.mean(radii)) / self.radius if radii else float("nan")

    def tip_vortex_developed_radius(self, positions, rotor_index=0) -> float:
        """Returns the median radius / R of the tip filaments of rotor ``rotor_index`` (marker
        ``positions``, families [m]) over wake ages of one to two revolutions (or the last free
        revolution if the free wake is shorter): the developed contraction."""
        fil = positions[0]
        n, n_free = self.steps_per_rev, self.topology.n_free
        lo, hi = min(n, max(n_free - n, 1)), min(2 * n, n_free)
        radii = [np.hypot(fil[i, lo : hi + 1, 0], fil[i, lo : hi + 1, 1]) for i in self._tip_lines(rotor_index)]
        return float(np.median(np.concatenate(radii))) / self.radius if radii else float("nan")
