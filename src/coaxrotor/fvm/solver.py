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
enters as a uniform flow -V e_z. Results use one rotor's disk area (THEORY.md).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy import sparse
from scipy.linalg import lu_factor, lu_solve

from .._validation import InputError, finite_float
from ..airfoils import pack_sections
from ..airfoils.kernels import section_eval_many
from ..controls import newton_step
from ..geometry import CoaxialRotor, Rotor
from ..operating import OperatingPoint
from .backend import get_backend
from .blades import BladeDiscretization, blade_pose, discretize_blade, with_root_release
from .cores import core_radius
from .filaments import curvature_self_induction
from .integrators import make_integrator
from .results import FVMRotorResult, FVMSolution, WakeGeometry
from .settings import FVMSettings

Progress = Callable[[float, str], None]


class WakeDiverged(RuntimeError):
    """Non-finite positions, velocities or circulation appeared during the time march."""


@dataclass
class _RotorEntry:
    rotor: Rotor
    disc: BladeDiscretization
    sign: int
    hub_height: float
    phase: float
    collective: float


def _contract(influence: np.ndarray, strength_map) -> np.ndarray:
    """(n, S, 3) unit-strength velocities and a sparse (S, U) strength map -> (n, U, 3).

    Sparse products, not dense matmul: these small products must not start BLAS threads, whose
    busy-waiting would compete with the compiled Biot-Savart threads for the cores."""
    n, S, _ = influence.shape
    flat = influence.transpose(1, 0, 2).reshape(S, n * 3)
    out = np.asarray(strength_map.T @ flat)  # (U, n*3)
    return out.reshape(-1, n, 3).transpose(1, 0, 2)


def _apply(per_unit: np.ndarray, values: np.ndarray) -> np.ndarray:
    """(n, U, 3) velocities per unit value times values (U,) -> (n, 3)."""
    return np.einsum("iuk,u->ik", per_unit, values)


def _lumped_bands(gamma_blade: np.ndarray, disc: BladeDiscretization) -> np.ndarray:
    """Circulation of the K lumped bands of one blade: width-weighted mean, outermost band peak."""
    k = disc.band_edges.size - 1
    out = np.empty(k)  # panels inboard of band_edges[0] (if any) carry no lumped circulation
    for b in range(k):
        sl = slice(disc.band_edges[b], disc.band_edges[b + 1])
        if b == k - 1:
            g = gamma_blade[sl]
            out[b] = g[np.argmax(np.abs(g))]
        else:
            w = disc.width[sl]
            out[b] = np.sum(gamma_blade[sl] * w) / np.sum(w)
    return out


class RotorWakeProblem:
    """The wake of one or two rotors as a marker problem (``integrators.MarkerProblem``).

    Families: 0 = lumped free filaments (n_lines, L + 1, 3), 1 = near-wake trailers
    (n_nw_lines, n_nw + 1, 3). Call :meth:`initial_positions` first."""

    def __init__(self, entries: list[_RotorEntry], operating: OperatingPoint, settings: FVMSettings):
        self.entries = entries
        self.settings = settings
        self.backend = get_backend(settings.backend)
        R = entries[0].rotor.radius
        self.radius = R
        self.rotor_speed = operating.rotor_speed_for(R)
        self.tip_speed = operating.tip_speed_for(R)
        self.climb_speed = operating.climb_speed
        atm = operating.atmosphere
        self.density = atm.density
        self.viscosity = atm.viscosity
        self.kinematic_viscosity = atm.viscosity / atm.density
        self.speed_of_sound = atm.speed_of_sound
        self.step_angle = settings.azimuth_step
        self.steps_per_rev = settings.steps_per_revolution
        d = self.step_angle
        self.n_ages = max(2, round(settings.wake_revolutions * 2.0 * math.pi / d))  # L segments
        self.n_free = min(self.n_ages, max(2, round(settings.free_wake_revolutions * 2.0 * math.pi / d)))
        self.n_nw = max(1, round(settings.near_wake_extent / d))
        self.free_stream = np.array([0.0, 0.0, -self.climb_speed])
        # blades
        self.blades = []  # (entry index, blade index)
        for ei, e in enumerate(entries):
            for b in range(e.disc.n_blades):
                self.blades.append((ei, b))
        self.n_blades_total = len(self.blades)
        self.panel_offset = np.cumsum([0] + [entries[ei].disc.n_panels for ei, _ in self.blades])
        self.n_unknowns = int(self.panel_offset[-1])
        self.root_extent: dict[int, float] = {}
        self._build_lines()
        self.far_wake_speed = 0.0  # [m/s], set by set_far_wake_speed
        # section data of every panel of every blade, packed once
        compiled = []
        for ei, _ in self.blades:
            blade = entries[ei].rotor.blade
            compiled.extend(blade.section_at(float(r)).compile() for r in entries[ei].disc.mid_r)
        self.section_kinds, self.section_params, self.section_blob = pack_sections(compiled)
        self.mid_chord = np.concatenate([entries[ei].disc.mid_chord for ei, _ in self.blades])
        # state
        self.committed_level = -1
        self.committed_strength = np.zeros((self.n_fl, self.n_ages))
        self.dtheta = np.zeros(self.n_unknowns)
        self.gamma = np.zeros(self.n_unknowns)
        self._pose_cache: dict[int, list] = {}
        self.records: list[dict] = []
        self.evaluations = 0
        self.timings = {"biot_savart": 0.0, "blade_solve": 0.0}

    def _build_lines(self):
        """Filament lines: one per band edge of every blade (the root edge unless root_vortex="none")."""
        fl_blade, fl_node, fl_rotor, fl_band_lo = [], [], [], []
        for gb, (ei, _) in enumerate(self.blades):
            disc = self.entries[ei].disc
            for bi, edge in enumerate(disc.band_edges):
                if bi == 0 and self.settings.root_vortex == "none":
                    continue
                fl_blade.append(gb)
                fl_node.append(int(edge))
                fl_rotor.append(ei)
                fl_band_lo.append(bi)
        self.fl_blade = np.array(fl_blade)
        self.fl_node = np.array(fl_node)
        self.fl_rotor = np.array(fl_rotor)
        self.fl_edge_index = np.array(fl_band_lo)
        self.fl_sign = np.array([self.entries[ei].sign for ei in fl_rotor], dtype=float)
        self.n_fl = self.fl_blade.size
        # Inboard filaments stand for a spread trailed sheet, not a rolled-up vortex: their core is
        # at least half the radial extent of the vorticity they lump (between the neighbouring band
        # centres; for the root filament of K = 1, between the root and the peak circulation).
        floor = np.zeros(self.n_fl)
        for i in range(self.n_fl):
            disc = self.entries[fl_rotor[i]].disc
            edges = disc.band_edges
            b = fl_band_lo[i]
            if b == edges.size - 1:
                continue  # the tip vortex
            r_mid = 0.5 * (disc.node_r[edges[1:]] + disc.node_r[edges[:-1]])
            if b == 0:
                extent = self.root_extent.get(fl_rotor[i], disc.node_r[edges[1]] - disc.node_r[edges[0]])
            else:
                extent = r_mid[b] - r_mid[b - 1]
            floor[i] = 0.5 * extent * self.radius
        self.fl_min_core = floor
        self.committed_strength = np.zeros((self.n_fl, self.n_ages))
        # near-wake trailers: every other node; at a release node the filament's first ages are
        # the near-wake trailer (the two would otherwise coincide)
        nw_blade, nw_node = [], []
        self.node_lines = []  # per blade: for each node (family, line index)
        for gb, (ei, _) in enumerate(self.blades):
            release = {int(n): i for i, (b, n) in enumerate(zip(fl_blade, fl_node)) if b == gb}
            lines = []
            for i in range(self.entries[ei].disc.n_panels + 1):
                if i in release:
                    lines.append((0, release[i]))
                else:
                    lines.append((1, len(nw_blade)))
                    nw_blade.append(gb)
                    nw_node.append(i)
            self.node_lines.append(lines)
        self.nw_blade = np.array(nw_blade, dtype=np.int64)
        self.nw_node = np.array(nw_node, dtype=np.int64)
        self.n_nwl = self.nw_blade.size
        #: rotation sense (about +z) of the rotor that trails each line, per family
        blade_sign = np.array([self.entries[ei].sign for ei, _ in self.blades], dtype=float)
        self.rotation_senses = [self.fl_sign.copy(), blade_sign[self.nw_blade] if self.n_nwl else np.zeros(0)]

    def set_far_wake_speed(self, system_CT: float):
        """Descent speed [m/s] of the far wake: the fully developed slipstream of momentum theory,
        V + 2 v_i with v_i from the system thrust on one disk (the two slipstreams of a coaxial
        have merged there): lambda_i = -lambda_c/2 + sqrt(lambda_c^2/4 + CT/2)."""
        lc = self.climb_speed / self.tip_speed
        ct = max(float(system_CT), 1e-5)
        li = -0.5 * lc + math.sqrt(0.25 * lc * lc + 0.5 * ct)
        self.far_wake_speed = (lc + 2.0 * li) * self.tip_speed

    def place_root_vortex(self, gamma):
        """Release the root filament (K = 1) at the node nearest the centroid of the inboard trailed
        vorticity, sum(y_i g_i) / sum(g_i) over the nodes inboard of the peak circulation
        (g_i = Gamma_i - Gamma_{i-1} > 0), of each rotor's blade-averaged circulation ``gamma``."""
        for ei, e in enumerate(self.entries):
            idx = [gb for gb, (ej, _) in enumerate(self.blades) if ej == ei]
            n = e.disc.n_panels
            g = np.mean([gamma[self.panel_offset[gb] : self.panel_offset[gb] + n] for gb in idx], axis=0)
            i_max = int(np.argmax(g))
            jumps = np.diff(np.concatenate([[0.0], g[: i_max + 1]]))  # nodes 0..i_max
            jumps = np.maximum(jumps, 0.0)
            if jumps.sum() <= 0.0:
                node = 0
            else:
                y = e.disc.node_r[: i_max + 1]
                yc = float(np.sum(y * jumps) / np.sum(jumps))
                node = int(np.argmin(np.abs(e.disc.node_r[: i_max + 1] - yc)))
            e.disc = with_root_release(e.disc, min(node, n - 1))
            self.root_extent[ei] = float(e.disc.node_r[i_max] - e.disc.node_r[0])
        self._build_lines()

    # ------------------------------------------------------------------ kinematics
    def blade_azimuth(self, k: int, gb: int) -> float:
        ei, b = self.blades[gb]
        e = self.entries[ei]
        return e.phase + e.sign * (k * self.step_angle + 2.0 * math.pi * b / e.disc.n_blades)

    def poses(self, k: int):
        p = self._pose_cache.get(k)
        if p is None:
            p = []
            for gb, (ei, _) in enumerate(self.blades):
                e = self.entries[ei]
                p.append(blade_pose(e.disc, self.blade_azimuth(k, gb), e.sign, e.hub_height, e.collective))
            if len(self._pose_cache) > 8:
                self._pose_cache.clear()
            self._pose_cache[k] = p
        return p

    def set_collectives(self, collectives: Sequence[float]):
        for e, c in zip(self.entries, collectives):
            e.collective = float(c)
        self._pose_cache.clear()

    def boundary(self, k: int) -> list[np.ndarray]:
        poses = self.poses(k)
        fb = np.array([poses[gb].trailing_edge_nodes[n] for gb, n in zip(self.fl_blade, self.fl_node)]).reshape(-1, 3)
        # (0, 3) when every trailing-edge node releases a filament (trailed_filaments = n_panels)
        nb = np.array([poses[gb].trailing_edge_nodes[n] for gb, n in zip(self.nw_blade, self.nw_node)]).reshape(-1, 3)
        return [fb, nb]

    # ------------------------------------------------------------------ initial wake
    def _inflow_estimate(self, e: _RotorEntry) -> tuple[float, float, float]:
        """(climb ratio, induced inflow ratio, CT) from uniform-inflow blade-element momentum theory."""
        sigma = e.rotor.solidity
        theta75 = e.collective + float(e.rotor.blade.twist_at(np.array([0.75]))[0])
        lc = self.climb_speed / self.tip_speed
        a = 2.0 * math.pi
        ct = 1e-3
        for _ in range(50):
            li = -0.5 * lc + math.sqrt(0.25 * lc * lc + max(ct, 1e-4) / 2.0)
            ct = 0.5 * sigma * a * (theta75 / 3.0 - 0.5 * (lc + li))
        li = -0.5 * lc + math.sqrt(0.25 * lc * lc + max(ct, 1e-4) / 2.0)
        return lc, li, max(ct, 1e-4)

    def initial_positions(self) -> list[np.ndarray]:
        """Prescribed helical wake at level 0: Landgrebe-type contraction r = A + (1-A) exp(-L zeta)
        (Landgrebe's prescribed wake as given in Leishman, Principles of Helicopter Aerodynamics, 2nd ed.,
        ch. 10; A = 0.78 in hover, the momentum
        value sqrt((lc+li)/(lc+2li)) when larger, L = 0.145 + 27 CT) and a descent rate that grows
        from lc + li at the blade to the momentum far-wake value lc + 2 li over one blade passage."""
        d = self.step_angle
        poses = self.poses(0)
        est = [self._inflow_estimate(e) for e in self.entries]
        self.set_far_wake_speed(sum(x[2] for x in est))
        fil = np.empty((self.n_fl, self.n_ages + 1, 3))
        zeta = np.arange(self.n_ages + 1) * d
        for i in range(self.n_fl):
            fil[i] = self._prescribed_line(poses, est, self.fl_blade[i], self.fl_node[i], zeta)
        nw = np.empty((self.n_nwl, self.n_nw + 1, 3))
        zeta_nw = np.arange(self.n_nw + 1) * d
        for i in range(self.n_nwl):
            nw[i] = self._prescribed_line(poses, est, self.nw_blade[i], self.nw_node[i], zeta_nw)
        return [fil, nw]

    def _prescribed_line(self, poses, est, gb, node, zeta):
        ei = self.blades[gb][0]
        e = self.entries[ei]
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

    def _node_lines(self, positions, gb):
        """Near-wake marker lines (n_nodes, n_nw + 1, 3) of every node of blade gb."""
        fil, nw = positions
        out = np.empty((len(self.node_lines[gb]), self.n_nw + 1, 3))
        for i, (fam, li) in enumerate(self.node_lines[gb]):
            out[i] = fil[li, : self.n_nw + 1] if fam == 0 else nw[li]
        return out

    # ------------------------------------------------------------------ element assembly
    def _attached_elements(self, poses, positions):
        """Segments whose strength is linear in the bound circulation, with their strength maps.

        Returns (starts, ends, core, m_full, m_nw, n_att, owner): bound + legs (first n_att rows)
        then near-wake trailers and closing lines; strength = m_full @ Gamma - m_nw @ Gamma_lumped.
        The maps, cores and owners depend on the topology only and are built once."""
        if getattr(self, "_topology", None) is None:
            self._topology = self._attached_topology()
        cores, m_full, m_nw, n_att, owner = self._topology
        starts, ends = [], []
        for gb in range(self.n_blades_total):
            qc, te = poses[gb].quarter_chord_nodes, poses[gb].trailing_edge_nodes
            starts += [qc[:-1], qc]
            ends += [qc[1:], te]
        for gb in range(self.n_blades_total):
            lines = self._node_lines(positions, gb)  # (n+1, n_nw+1, 3)
            last = lines[:, -1]
            starts += [lines[:, :-1].reshape(-1, 3), last[1:]]
            ends += [lines[:, 1:].reshape(-1, 3), last[:-1]]
        return np.concatenate(starts), np.concatenate(ends), cores, m_full, m_nw, n_att, owner

    def _attached_topology(self):
        settings = self.settings
        cores, rows, cols, vals = [], [], [], []
        owner = []
        seg = 0

        def trailer(row, off, i, n, s):
            if i >= 1:
                rows.append(row)
                cols.append(off + i - 1)
                vals.append(s)
            if i <= n - 1:
                rows.append(row)
                cols.append(off + i)
                vals.append(-s)

        for gb, (ei, _) in enumerate(self.blades):  # bound segments, then chordwise legs
            e = self.entries[ei]
            disc, n, off, s = e.disc, e.disc.n_panels, self.panel_offset[gb], e.sign
            cores += [settings.blade_core_fraction * disc.mid_chord, self._sheet_core(disc)]
            for j in range(n):
                rows.append(seg + j)
                cols.append(off + j)
                vals.append(s)
            seg += n
            for i in range(n + 1):
                trailer(seg + i, off, i, n, s)
            seg += n + 1
            owner.extend([gb] * (2 * n + 1))
        n_att = seg
        for gb, (ei, _) in enumerate(self.blades):  # near-wake trailers, then the closing line
            e = self.entries[ei]
            disc, n, off, s = e.disc, e.disc.n_panels, self.panel_offset[gb], e.sign
            cores += [np.repeat(self._sheet_core(disc), self.n_nw), settings.blade_core_fraction * disc.mid_chord]
            for i in range(n + 1):
                for l in range(self.n_nw):
                    trailer(seg + i * self.n_nw + l, off, i, n, s)
            seg += (n + 1) * self.n_nw
            for j in range(n):
                rows.append(seg + j)
                cols.append(off + j)
                vals.append(s)
            seg += n
            owner.extend([gb] * ((n + 1) * self.n_nw + n))
        m_full = sparse.csr_matrix(
            (np.array(vals, dtype=float), (np.array(rows), np.array(cols))), shape=(seg, self.n_unknowns)
        )
        keep = sparse.diags((np.arange(seg) >= n_att).astype(float))
        m_nw = (keep @ m_full).tocsr()
        return np.concatenate(cores), m_full, m_nw, n_att, np.array(owner)

    def _sheet_core(self, disc):
        """Core radius of the chordwise legs and near-wake trailers at the nodes: half the local
        trailer spacing, so the discrete trailers represent a continuous sheet. It must not depend
        on the chord: a control point sits half a panel width from its legs, and cores wider than
        that would hide the legs and leave a near-singular Weissinger-L system on narrow panels."""
        w = np.empty(disc.n_panels + 1)
        w[1:-1] = 0.5 * (disc.width[1:] + disc.width[:-1])
        w[0], w[-1] = disc.width[0], disc.width[-1]
        return 0.5 * w

    def _filament_strength_for_level(self, k: int) -> np.ndarray:
        if k == self.committed_level:
            return self.committed_strength.copy()
        if k == self.committed_level + 1:
            s = np.empty_like(self.committed_strength)
            s[:, 1:] = self.committed_strength[:, :-1]
            s[:, 0] = self.committed_strength[:, 0]
            return s
        raise RuntimeError(f"level {k} requested after level {self.committed_level} was committed")

    def _trailer_strengths(self, gamma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Newest-segment strengths of the lumped filaments and the lumped distribution per panel."""
        fresh = np.empty(self.n_fl)
        lumped_panel = np.empty(self.n_unknowns)
        bands = []
        for gb, (ei, _) in enumerate(self.blades):
            disc = self.entries[ei].disc
            off = self.panel_offset[gb]
            g = gamma[off : off + disc.n_panels]
            lb = _lumped_bands(g, disc)
            bands.append(lb)
            lumped_panel[off : off + disc.n_panels] = np.where(disc.panel_band >= 0, lb[disc.panel_band], 0.0)
        for i in range(self.n_fl):
            lb = bands[self.fl_blade[i]]
            b = self.fl_edge_index[i]
            below = lb[b - 1] if b >= 1 else 0.0
            above = lb[b] if b < lb.size else 0.0
            fresh[i] = self.fl_sign[i] * (below - above)
        return fresh, lumped_panel

    def _filament_sources(self, fil_pos, strength, include_first=True):
        """Free and far-wake filament segments (far wake coarsened) with strengths and cores."""
        L, Lf = self.n_ages, self.n_free
        m = self.settings.far_wake_coarsening
        first = 0 if include_first else 1
        idx_free = np.arange(first, Lf)
        starts = [fil_pos[:, first:Lf].reshape(-1, 3)]
        ends = [fil_pos[:, first + 1 : Lf + 1].reshape(-1, 3)]
        gam = [strength[:, first:Lf].ravel()]
        ages = [np.broadcast_to((idx_free + 0.5) * self.step_angle, (self.n_fl, idx_free.size)).ravel()]
        floor = [np.repeat(self.fl_min_core, idx_free.size)]
        if L > Lf:
            nodes = np.unique(np.append(np.arange(Lf, L + 1, m), L))
            starts.append(fil_pos[:, nodes[:-1]].reshape(-1, 3))
            ends.append(fil_pos[:, nodes[1:]].reshape(-1, 3))
            gam.append(strength[:, nodes[:-1]].ravel())
            ages.append(np.broadcast_to(0.5 * (nodes[:-1] + nodes[1:]) * self.step_angle, (self.n_fl, nodes.size - 1)).ravel())
            floor.append(np.repeat(self.fl_min_core, nodes.size - 1))
        starts = np.concatenate(starts)
        ends = np.concatenate(ends)
        gam = np.concatenate(gam)
        ages = np.concatenate(ages)
        cores = self._filament_core(ages, gam, np.concatenate(floor))
        return starts, ends, gam, cores

    def _filament_core(self, ages, circulation, floor):
        """Viscous core radius (cores.core_radius), at least ``floor`` [m] (inboard filaments)."""
        s = self.settings
        rc = core_radius(
            ages, circulation, self.kinematic_viscosity, self.rotor_speed,
            squire_coefficient=s.squire_coefficient, age_offset=s.core_age_offset,
            initial_radius=s.initial_core_radius,
        )  # fmt: skip
        return np.maximum(rc, floor)

    def _sum(self, points, starts, ends, gam, cores):
        t0 = time.perf_counter()
        out = self.backend.induced_velocity_soa(
            np.ascontiguousarray(points.T), np.ascontiguousarray(starts.T), np.ascontiguousarray(ends.T),
            np.ascontiguousarray(gam), np.ascontiguousarray(cores), self.settings.core_model,
        ).T  # fmt: skip
        self.timings["biot_savart"] += time.perf_counter() - t0
        return out

    # ------------------------------------------------------------------ blade solution
    def _blade_velocity_frames(self, poses):
        cp = np.concatenate([p.control_points for p in poses])
        qc = np.concatenate([p.quarter_chord_mid for p in poses])
        normals = np.concatenate([p.normals for p in poses])
        e_t = np.concatenate([np.broadcast_to(p.tangential, p.control_points.shape) for p in poses])
        pitch = np.concatenate([p.mid_pitch for p in poses])
        return cp, qc, normals, e_t, pitch

    def _blade_motion(self, points):
        """Velocity [m/s] of blade points (rigid rotation about the z axis of each rotor)."""
        out = np.empty_like(points)
        start = 0
        for gb, (ei, _) in enumerate(self.blades):
            e = self.entries[ei]
            n = e.disc.n_panels
            p = points[start : start + n]
            out[start : start + n, 0] = -e.sign * self.rotor_speed * p[:, 1]
            out[start : start + n, 1] = e.sign * self.rotor_speed * p[:, 0]
            out[start : start + n, 2] = 0.0
            start += n
        return out

    def solve_blades(self, k, positions, strength, dtheta=None, collectives=None):
        """Bound circulation at level k for the given wake geometry and filament strengths.

        Returns a dict with gamma, the newest filament strengths, the lumped distribution, the
        section quantities and the source sets needed for the marker velocities. ``collectives``
        (optional) overrides the rotors' collectives (for the frozen-wake trim Jacobian)."""
        t0 = time.perf_counter()
        s = self.settings
        if collectives is not None:
            saved = [e.collective for e in self.entries]
            self.set_collectives(collectives)
        poses = self.poses(k)
        fil_pos, nw_pos = positions
        cp, qc, normals, e_t, pitch = self._blade_velocity_frames(poses)
        n_cp = cp.shape[0]
        targets = np.concatenate([cp, qc])
        att_s, att_e, att_c, m_full, m_nw, n_att, att_owner = self._attached_elements(poses, positions)
        infl = self.backend.influence(targets, att_s, att_e, att_c, s.core_model)  # (2n, n_seg, 3)
        infl_cp_n = np.einsum("isk,ik->is", infl[:n_cp], normals)
        a_mat = np.asarray((m_full.T @ infl_cp_n.T).T)
        b_qc = _contract(infl[n_cp:], m_full)  # (n_qc, n_unknowns, 3)
        b_nw = _contract(infl, m_nw)  # velocity per unit lumped circulation
        b_nw_cp_n = np.einsum("iuk,ik->iu", b_nw[:n_cp], normals)
        # first filament segments (age 0 -> 1): strength = newest trailer strength
        f0s, f0e = fil_pos[:, 0], fil_pos[:, 1]
        f0c = self._filament_core(np.full(self.n_fl, 0.5 * self.step_angle), strength[:, 0], self.fl_min_core)
        infl_f0 = self.backend.influence(targets, f0s, f0e, f0c, s.core_model)  # (2n, n_fl, 3)
        infl_f0_cp_n = np.einsum("isk,ik->is", infl_f0[:n_cp], normals)
        w_n_fixed = None
        # everything else is fixed during the iteration
        fs, fe, fg, fc = self._filament_sources(fil_pos, strength, include_first=False)
        v_fixed = self._sum(targets, fs, fe, fg, fc) + self.free_stream
        motion = self._blade_motion(cp)
        w_fixed_cp = v_fixed[:n_cp] - motion
        w_fixed_qc = v_fixed[n_cp:] - self._blade_motion(qc)
        ut_cp = -np.einsum("ik,ik->i", w_fixed_cp, e_t)
        w_n_fixed = np.einsum("ik,ik->i", w_fixed_cp, normals)
        if not np.all(np.isfinite(a_mat)):
            raise WakeDiverged("non-finite blade influence matrix")
        lu = lu_factor(a_mat, check_finite=False)
        mid_chord = self.mid_chord
        dth = self.dtheta.copy() if dtheta is None else dtheta.copy()
        gamma = self.gamma.copy()
        fresh, lumped = self._trailer_strengths(gamma)
        cl_sec = cd = alpha = ut = up = np.zeros(n_cp)
        residual = np.inf
        e_z = np.array([0.0, 0.0, 1.0])
        for it in range(s.circulation_iterations):
            rhs = -(w_n_fixed + infl_f0_cp_n @ fresh - b_nw_cp_n @ lumped) - dth * ut_cp
            gamma = lu_solve(lu, rhs, check_finite=False)
            w_qc = (w_fixed_qc + _apply(b_qc, gamma) + _apply(infl_f0[n_cp:], fresh)
                    - _apply(b_nw[n_cp:], lumped))  # fmt: skip
            ut = -np.einsum("ik,ik->i", w_qc, e_t)
            up = -(w_qc @ e_z)
            speed = np.hypot(ut, up)
            phi = np.arctan2(up, ut)
            alpha = pitch - phi
            reynolds = self.density * speed * mid_chord / self.viscosity
            mach = speed / self.speed_of_sound
            cl_sec = np.empty(n_cp)
            cd = np.empty(n_cp)
            section_eval_many(self.section_kinds, self.section_params, self.section_blob, alpha, reynolds, mach, cl_sec, cd)
            cl_circ = 2.0 * gamma / (np.maximum(speed, 1e-9) * mid_chord)
            diff = cl_sec - cl_circ
            residual = float(np.max(np.abs(diff)))
            new_fresh, lumped = self._trailer_strengths(gamma)
            fresh = new_fresh
            if residual < s.circulation_tolerance:
                break
            dth = dth + s.circulation_relaxation * diff / (2.0 * math.pi)
        speed = np.hypot(ut, up)
        cl_circ = 2.0 * gamma / (np.maximum(speed, 1e-9) * mid_chord)
        if collectives is not None:
            self.set_collectives(saved)
        if not (np.all(np.isfinite(gamma)) and np.all(np.isfinite(dth))):
            raise WakeDiverged("non-finite bound circulation")
        self.timings["blade_solve"] += time.perf_counter() - t0
        return dict(
            gamma=gamma, fresh=fresh, lumped=lumped, dtheta=dth, residual=residual, n_iter=it + 1,
            ut=ut, up=up, alpha=alpha, cl=cl_circ, cd=cd, poses=poses,
            att=(att_s, att_e, att_c, m_full, m_nw, n_att, att_owner),
        )  # fmt: skip

    # ------------------------------------------------------------------ marker velocities
    def velocity(self, k, positions, final):
        self.evaluations += 1
        strength = self._filament_strength_for_level(k)
        sol = self.solve_blades(k, positions, strength)
        strength[:, 0] = sol["fresh"]
        fil_pos, nw_pos = positions
        att_s, att_e, att_c, m_full, m_nw, n_att, att_owner = sol["att"]
        att_g = m_full @ sol["gamma"] - m_nw @ sol["lumped"]
        fs, fe, fg, fc = self._filament_sources(fil_pos, strength, include_first=True)
        src_s = np.concatenate([att_s, fs])
        src_e = np.concatenate([att_e, fe])
        src_g = np.concatenate([att_g, fg])
        src_c = np.concatenate([att_c, fc])
        Lf = self.n_free
        free_nw = self.settings.near_wake == "free"
        tgt = fil_pos[:, : Lf + 1].reshape(-1, 3)
        if free_nw:
            tgt = np.concatenate([tgt, nw_pos.reshape(-1, 3)])
        v = self._sum(tgt, src_s, src_e, src_g, src_c) + self.free_stream
        n_f = self.n_fl * (Lf + 1)
        v_fil_free = v[:n_f].reshape(self.n_fl, Lf + 1, 3)
        if free_nw:
            v_nw = v[n_f:].reshape(self.n_nwl, self.n_nw + 1, 3)
        else:
            v_nw, v_release = self._prescribed_near_wake_velocity(sol)
            # the filaments leave the near-wake region with it: they become free after n_nw steps
            v_fil_free[:, : self.n_nw + 1] = v_release[:, None, :]
        if self.settings.self_induction_correction:
            v_fil_free[:, 1:Lf] += self._self_induction(fil_pos[:, : Lf + 1], strength[:, :Lf])
        # trailing-edge markers: remove their own blade's bound vortex and legs
        te_pts = np.concatenate([fil_pos[:, 0], nw_pos[:, 0]])
        te_owner = np.concatenate([self.fl_blade, self.nw_blade])
        own = self.backend.influence(te_pts, att_s[:n_att], att_e[:n_att], att_c[:n_att], self.settings.core_model)
        mask = te_owner[:, None] == att_owner[None, :n_att]
        corr = np.einsum("isk,s->ik", own * mask[:, :, None], att_g[:n_att])
        v_fil_free[:, 0] -= corr[: self.n_fl]
        if free_nw:
            v_nw[:, 0] -= corr[self.n_fl :]
        v_fil = np.empty_like(fil_pos)
        v_fil[:, : Lf + 1] = v_fil_free
        if self.n_ages > Lf:
            v_fil[:, Lf + 1 :, 0:2] = 0.0
            v_fil[:, Lf + 1 :, 2] = -self.far_wake_speed
        if not (np.all(np.isfinite(v_fil)) and np.all(np.isfinite(v_nw))):
            raise WakeDiverged(f"non-finite marker velocities at step {k}")
        # a marker moving at many tip speeds (a singular core, an unstable step) is a diverged
        # wake even while its numbers are still finite
        v_peak = max(float(np.max(np.abs(v_fil))), float(np.max(np.abs(v_nw))) if v_nw.size else 0.0)
        if v_peak > DIVERGED_SPEED_RATIO * max(self.tip_speed, abs(self.climb_speed)):
            raise WakeDiverged(f"marker speed {v_peak:.3g} m/s at step {k} exceeds "
                               f"{DIVERGED_SPEED_RATIO:g} tip speeds")
        if final:
            self.committed_level = k
            self.committed_strength = strength
            self.gamma = sol["gamma"]
            self.dtheta = sol["dtheta"]
            self._record(k, sol)
        else:
            # warm start for the final solve of this level
            self.gamma = sol["gamma"]
            self.dtheta = sol["dtheta"]
        return [v_fil, v_nw]

    def _prescribed_near_wake_velocity(self, sol):
        """Near-wake trailers descend rigidly at the blade's local inflow U_P (interpolated from the
        panel mid-spans to the nodes, held constant beyond the end panels), without radial or
        tangential motion (the "prescribed" near wake); the filaments' markers of the same ages
        (1..n_nw) move the same way, so the tip vortex becomes free where the near wake ends.
        Returns (near-wake velocities, release-node velocities per filament)."""
        out = np.zeros((self.n_nwl, self.n_nw + 1, 3))
        release = np.zeros((self.n_fl, 3))
        up = sol["up"]
        for gb, (ei, _) in enumerate(self.blades):
            disc = self.entries[ei].disc
            off = self.panel_offset[gb]
            node_up = np.interp(disc.node_r, disc.mid_r, up[off : off + disc.n_panels])
            sel = self.nw_blade == gb
            out[sel, :, 2] = -node_up[self.nw_node[sel]][:, None]
            sel = self.fl_blade == gb
            release[sel, 2] = -node_up[self.fl_node[sel]]
        return out, release

    def _self_induction(self, pos, strength):
        """Curvature self-induction at interior markers 1..Lf-1 (``filaments``)."""
        g = 0.5 * (strength[:, :-1] + strength[:, 1:])
        ages = np.arange(1, pos.shape[1] - 1) * self.step_angle
        rc = self._filament_core(np.broadcast_to(ages, g.shape), g, self.fl_min_core[:, None])
        return curvature_self_induction(pos, strength, rc, self.settings.core_model)

    # ------------------------------------------------------------------ loads
    def _record(self, k, sol):
        rho, omega_r = self.density, self.tip_speed
        area = math.pi * self.radius**2
        gamma, ut, up, cd = sol["gamma"], sol["ut"], sol["up"], sol["cd"]
        speed = np.hypot(ut, up)
        phi = np.arctan2(up, ut)
        drag = 0.5 * rho * speed**2 * self.mid_chord * cd
        d_thrust = rho * gamma * ut - drag * np.sin(phi)  # N/m
        d_inplane = rho * gamma * up + drag * np.cos(phi)
        rec = {"level": k, "rotors": []}
        for ei, e in enumerate(self.entries):
            disc = e.disc
            n = disc.n_panels
            idx = [gb for gb, (ej, _) in enumerate(self.blades) if ej == ei]
            sl = [slice(self.panel_offset[gb], self.panel_offset[gb] + n) for gb in idx]
            y = disc.mid_r * self.radius
            dT = np.mean([d_thrust[s] for s in sl], axis=0)  # per blade, N/m
            dQ = np.mean([d_inplane[s] for s in sl], axis=0) * y
            nb = disc.n_blades
            q_ref = rho * area * omega_r**2
            rec["rotors"].append(
                dict(
                    CT=float(nb * np.sum(dT * disc.width) / q_ref),
                    CQ=float(nb * np.sum(dQ * disc.width) / (q_ref * self.radius)),
                    dCT_dr=nb * dT * self.radius / q_ref,
                    dCQ_dr=nb * dQ / q_ref,
                    inflow=np.mean([up[s] for s in sl], axis=0) / omega_r,
                    cl=np.mean([sol["cl"][s] for s in sl], axis=0),
                    cd=np.mean([cd[s] for s in sl], axis=0),
                    alpha=np.mean([sol["alpha"][s] for s in sl], axis=0),
                    circulation=np.mean([gamma[s] for s in sl], axis=0),
                )
            )
        self.records.append(rec)

    def instantaneous_totals(self, k, positions, collectives):
        """(CT, CQ) per rotor at level k with the wake frozen (frozen-wake trim Jacobian)."""
        strength = self._filament_strength_for_level(k)
        sol = self.solve_blades(k, positions, strength, collectives=collectives)
        saved = self.records
        self.records = []
        self._record(k, sol)
        out = [(r["CT"], r["CQ"]) for r in self.records[0]["rotors"]]
        self.records = saved
        return out

    # ------------------------------------------------------------------ outputs
    def wake_geometry(self, positions, k) -> WakeGeometry:
        fil, nw = positions
        strength = self.committed_strength
        L = self.n_ages
        ages = (np.arange(L) + 0.5) * self.step_angle
        cores = self._filament_core(np.broadcast_to(ages, strength.shape), strength, self.fl_min_core[:, None])
        poses = self.poses(k)
        fl_radius = np.array([self.entries[self.fl_rotor[i]].disc.node_r[self.fl_node[i]] for i in range(self.n_fl)])
        return WakeGeometry(
            filaments=fil.copy(),
            filament_rotor=self.fl_rotor.copy(),
            filament_blade=np.array([self.blades[gb][1] for gb in self.fl_blade]),
            filament_radius=fl_radius,
            filament_circulation=strength.copy(),
            filament_core_radius=cores,
            free_ages=self.n_free,
            near_wake=nw.copy(),
            near_wake_rotor=np.array([self.blades[gb][0] for gb in self.nw_blade]),
            blades=np.array([p.quarter_chord_nodes for p in poses]) if len({p.quarter_chord_nodes.shape for p in poses}) == 1 else np.zeros((0, 0, 3)),
            blade_rotor=np.array([ei for ei, _ in self.blades]),
            step_angle=self.step_angle,
            time_index=k,
            radius=self.radius,
            rotor_planes=tuple(e.hub_height for e in self.entries),
        )

    def tip_vortex_radius_at(self, positions, plane_z, rotor_index=0):
        """Mean radius / R where the rotor's tip filaments first cross the plane z = plane_z."""
        fil = positions[0]
        radii = []
        for i in range(self.n_fl):
            if self.fl_rotor[i] != rotor_index or self.fl_node[i] != self.entries[rotor_index].disc.n_panels:
                continue
            z = fil[i, : self.n_free + 1, 2]
            below = np.nonzero(z <= plane_z)[0]
            if below.size == 0 or below[0] == 0:
                continue
            j = below[0]
            t = (z[j - 1] - plane_z) / (z[j - 1] - z[j])
            p = fil[i, j - 1] + t * (fil[i, j] - fil[i, j - 1])
            radii.append(math.hypot(p[0], p[1]))
        return float(np.mean(radii)) / self.radius if radii else float("nan")

    def tip_vortex_developed_radius(self, positions, rotor_index=0):
        """Median radius / R of the rotor's tip filaments over wake ages of one to two revolutions
        (or the last free revolution if the free wake is shorter): the developed contraction."""
        fil = positions[0]
        n = self.steps_per_rev
        lo, hi = min(n, max(self.n_free - n, 1)), min(2 * n, self.n_free)
        radii = []
        for i in range(self.n_fl):
            if self.fl_rotor[i] != rotor_index or self.fl_node[i] != self.entries[rotor_index].disc.n_panels:
                continue
            p = fil[i, lo : hi + 1]
            radii.append(np.hypot(p[:, 0], p[:, 1]))
        return float(np.median(np.concatenate(radii))) / self.radius if radii else float("nan")


# ---------------------------------------------------------------------------- public API
#: a marker speed above this many tip speeds (or a revolution-averaged |CT| above
#: DIVERGED_CT) marks a diverged wake
DIVERGED_SPEED_RATIO = 20.0
DIVERGED_CT = 1.0


def _entries(system, collectives) -> list[_RotorEntry]:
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
    out = []
    for rot, z, ph, c in zip(rotors, heights, phases, collectives):
        out.append(_RotorEntry(rot, None, rot.rotation_sign, z, ph, finite_float("collective", c)))
    return out


def _build(system, operating, collectives, settings):
    if not isinstance(operating, OperatingPoint):
        raise InputError("operating", operating, "a coaxrotor.OperatingPoint")
    settings = FVMSettings() if settings is None else settings
    if not isinstance(settings, FVMSettings):
        raise InputError("settings", settings, "a coaxrotor.fvm.FVMSettings")
    entries = _entries(system, collectives)
    for e in entries:
        e.disc = discretize_blade(e.rotor, settings.n_panels, settings.panel_spacing, settings.trailed_filaments)
    problem = RotorWakeProblem(entries, operating, settings)
    return problem, settings


class _March:
    """Time march shared by the solve and the trim."""

    def __init__(self, problem: RotorWakeProblem, settings: FVMSettings):
        self.problem = problem
        self.settings = settings
        self.integrator = make_integrator(settings.integrator, settings.pc2b_constant, settings.marching_frame)
        self.k = 0
        self.revolution_totals: list[list[tuple[float, float]]] = []

    def start(self):
        p = self.problem
        pos = p.initial_positions()
        if self.settings.root_vortex == "centroid" and self.settings.trailed_filaments == 1:
            sol = p.solve_blades(0, pos, np.zeros((p.n_fl, p.n_ages)))
            p.place_root_vortex(sol["gamma"])
            pos = p.initial_positions()
        # level 0: a few passes so the initial filament strengths match the blade loading
        strength = np.zeros((p.n_fl, p.n_ages))
        for _ in range(3):
            sol = p.solve_blades(0, pos, strength)
            p.gamma, p.dtheta = sol["gamma"], sol["dtheta"]
            strength = np.repeat(sol["fresh"][:, None], p.n_ages, axis=1)
        p.committed_strength = strength
        p.committed_level = -1
        self.integrator.initialize(pos)

    def revolution(self):
        """March one revolution; returns the per-rotor (CT, CQ) averaged over it."""
        p = self.problem
        n = p.steps_per_rev
        start = len(p.records)
        for _ in range(n):
            self.k += 1
            self.integrator.step(p, self.k)
        recs = p.records[start:]
        tot = [
            (float(np.mean([r["rotors"][i]["CT"] for r in recs])), float(np.mean([r["rotors"][i]["CQ"] for r in recs])))
            for i in range(len(p.entries))
        ]
        if not all(math.isfinite(ct) and math.isfinite(cq) and abs(ct) < DIVERGED_CT for ct, cq in tot):
            raise WakeDiverged(f"revolution-averaged loads {tot} (|CT| >= {DIVERGED_CT:g} or not finite)")
        self.revolution_totals.append(tot)
        p.set_far_wake_speed(sum(t[0] for t in tot))
        return tot

    def finish(self):
        """Record the last level (its corrected geometry has not been evaluated yet)."""
        self.problem.velocity(self.k, self.integrator.positions, True)


def _solution(march: _March, converged, message, residual, target_CT=None, n_updates=0, t_start=None,
              history_from=0):  # fmt: skip
    p = march.problem
    s = march.settings
    n_avg = p.steps_per_rev * s.averaging_revolutions
    recs = p.records[-n_avg:]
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
                collective=e.collective, CT=ct, CQ=cq, CP=cq,
                CT_history=np.array([t[i][0] for t in march.revolution_totals[history_from:]]),
                CQ_history=np.array([t[i][1] for t in march.revolution_totals[history_from:]]),
                rotation=e.rotor.rotation, n_blades=e.disc.n_blades, solidity=e.rotor.solidity,
            )  # fmt: skip
        )
    pos = march.integrator.positions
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
        wake=p.wake_geometry(pos, march.k) if s.keep_wake else None, settings=s, target_CT=target_CT,
        n_trim_updates=n_updates, climb_ratio=p.climb_speed / p.tip_speed, timings=timings,
    )  # fmt: skip


def _failed(problem, settings, message, target_CT=None, march=None):
    """A non-converged solution without loads (NaN totals), for failures before any revolution."""
    rotors = tuple(
        FVMRotorResult(
            r=e.disc.mid_r.copy(), inflow=np.full(e.disc.n_panels, np.nan), dCT_dr=np.full(e.disc.n_panels, np.nan),
            dCQ_dr=np.full(e.disc.n_panels, np.nan), cl=np.full(e.disc.n_panels, np.nan),
            cd=np.full(e.disc.n_panels, np.nan), alpha=np.full(e.disc.n_panels, np.nan),
            circulation=np.full(e.disc.n_panels, np.nan), collective=e.collective, CT=float("nan"),
            CQ=float("nan"), CP=float("nan"), CT_history=np.zeros(0), CQ_history=np.zeros(0),
            rotation=e.rotor.rotation, n_blades=e.disc.n_blades, solidity=e.rotor.solidity,
        )  # fmt: skip
        for e in problem.entries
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

    rotor : ``Rotor`` or ``CoaxialRotor``; operating : rotor speed, climb speed and air;
    collectives : collective pitch [rad] at r = 0 (the blade twist is added): a number for a single
    rotor, (upper, lower) for a coaxial; settings : ``FVMSettings`` (defaults if None);
    progress : optional callable(fraction, text), called after every revolution.

    The wake is marched from a prescribed helix until every rotor's revolution-averaged CT changes
    by less than ``settings.convergence_tolerance`` (relative) between consecutive revolutions,
    after at least ``min_revolutions`` and at most ``max_revolutions``. A wake that diverges gives
    ``converged=False`` with the reason, never an exception."""
    problem, settings = _build(rotor, operating, collectives, settings)
    t_start = time.perf_counter()
    march = _March(problem, settings)
    try:
        march.start()
        n_max = int(math.ceil(settings.max_revolutions))
        n_min = int(math.ceil(settings.effective_min_revolutions))
        change = float("inf")
        converged = False
        for rev in range(1, n_max + 1):
            tot = march.revolution()
            if rev >= 2:
                prev = march.revolution_totals[-2]
                change = max(abs(t[0] - q[0]) / max(abs(t[0]), 1e-6) for t, q in zip(tot, prev))
            if progress is not None:
                progress(rev / n_max, f"revolution {rev}: CT = {sum(t[0] for t in tot):.5f}, change {change:.2e}")
            if rev >= n_min and change < settings.convergence_tolerance:
                converged = True
                break
        march.finish()
    except WakeDiverged as exc:
        return _failed(problem, settings, f"wake diverged: {exc}", march=march)
    message = (
        f"periodic to {change:.1e} after {len(march.revolution_totals)} revolutions"
        if converged
        else f"not periodic after {len(march.revolution_totals)} revolutions (last CT change {change:.2e})"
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

    After ``trim_start_revolution`` revolutions, and then every ``trim_settle_revolutions``, the
    revolution-averaged residuals F = (CT - target, CQ_u - CQ_l) update the collectives by a Newton
    step theta <- theta - J^-1 F, limited to ``max_collective_step``. J is the frozen-wake Jacobian
    (blade circulation re-solved with perturbed collectives, wake and filament strengths fixed),
    which over-estimates the slope (the inflow does not respond), so the steps are under-relaxed.
    Converged when both residuals are within ``trim_tolerance`` (relative to the target CT and to the
    mean rotor CQ) on a revolution that does not follow an update directly. A target outside
    ``collective_limits``, a wake that diverges or ``max_revolutions`` give converged=False with
    the reason (and the loads of the last revolution, never NaN unless the wake diverged before the
    first revolution)."""
    return trim_sweep_fvm(rotor, operating, [target_CT], settings, progress, initial_collectives)[0]


def trim_sweep_fvm(rotor, operating: OperatingPoint, targets: Sequence[float], settings: FVMSettings | None = None,
                   progress: Progress | None = None, initial_collectives=None) -> list[FVMSolution]:  # fmt: skip
    """Trim to several thrust targets in turn, continuing one wake (a thrust sweep).

    Each target is trimmed as in :func:`trim_fvm` with at most ``max_revolutions`` revolutions; the
    wake of the previous target is the starting point of the next (only the first target pays for
    the start from a prescribed wake), and the collectives are extrapolated with the last Jacobian.
    Targets are taken in the order given (sorting them keeps the steps small)."""
    targets = [finite_float("target_CT", t) for t in targets]
    if not targets or any(t <= 0.0 for t in targets):
        raise InputError("target_CT", targets, "positive thrust coefficients")
    coax = isinstance(rotor, CoaxialRotor)
    if initial_collectives is None:
        initial_collectives = _collective_guess(rotor, operating, targets[0])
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
        if n_target > 0 and jac is not None:
            theta = np.array([e.collective for e in problem.entries])
            f = _trim_residual(march.revolution_totals[-1], target, coax)
            step = newton_step(f, jac, 3 * settings.max_collective_step)
            if step is not None:
                lo, hi = settings.collective_limits
                problem.set_collectives(np.clip(theta + step, lo, hi))

        def report(fraction, text, n_target=n_target):
            if progress is not None:
                progress((n_target + fraction) / len(targets), text)

        try:
            converged, message, residual, n_updates, jac = _trim_loop(
                problem, march, target, settings, coax, report, first=(n_target == 0), jac=jac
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
                      t_start=t_start if n_target == 0 else t0, history_from=rev0)
        )  # fmt: skip
    return out


def _trim_loop(problem, march, target, settings, coax, report, first=True, jac=None):
    """March and update the collectives until the target is met; see :func:`trim_fvm`."""
    lo, hi = settings.collective_limits
    n_updates = 0
    last_update_rev = -10**9
    residual = float("inf")
    n_max = int(math.ceil(settings.max_revolutions))
    settle = max(1, int(round(settings.trim_settle_revolutions)))
    start_rev = int(math.ceil(settings.trim_start_revolution)) if first else 1
    # a trimmed result must be periodic too: the first target converges only once the starting
    # wake has been flushed (settings.effective_min_revolutions)
    n_min = int(math.ceil(settings.effective_min_revolutions)) if first else 1
    for rev in range(1, n_max + 1):
        tot = march.revolution()
        ct = sum(t[0] for t in tot)
        f = _trim_residual(tot, target, coax)
        cq_ref = max(np.mean([abs(t[1]) for t in tot]), 1e-8)
        # relative residuals, with absolute floors at the level the revolution averages of a free
        # wake wander by (a residual below its floor counts as met)
        tol = settings.trim_tolerance
        ct_scale = max(target, settings.trim_thrust_floor / tol)
        cq_scale = max(cq_ref, settings.trim_torque_floor / tol)
        scaled = np.array([f[0] / ct_scale] + ([f[1] / cq_scale] if coax else []))
        residual = float(np.max(np.abs(scaled)))
        report(rev / n_max, f"revolution {rev}: CT = {ct:.5f} (target {target:.5f}), residual {residual:.2e}")
        # the revolution right after an update carries its transient; converge on later ones
        clean = rev > last_update_rev + settle
        if residual < settings.trim_tolerance and rev >= start_rev:
            if clean and rev >= n_min:
                return True, f"trimmed to {residual:.1e} after {rev} revolutions and {n_updates} control updates", residual, n_updates, jac
            continue
        if rev < start_rev or rev - last_update_rev < settle:
            continue
        theta = np.array([e.collective for e in problem.entries])
        if jac is None or n_updates % 4 == 0:
            jac = _frozen_jacobian(problem, march, theta, settings.jacobian_step, coax)
        step = newton_step(f, jac, settings.max_collective_step)
        if step is None:
            return False, "singular trim Jacobian (no thrust or torque control authority)", residual, n_updates, jac
        new = theta + step
        if np.any(new < lo) or np.any(new > hi):
            return (
                False,
                f"trim target CT = {target:.5f} not reachable within collective limits "
                f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg (reached CT = {ct:.5f})",
                residual, n_updates, jac,
            )  # fmt: skip
        problem.set_collectives(new)
        n_updates += 1
        last_update_rev = rev
    return False, f"trim not converged after {n_max} revolutions (residual {residual:.2e})", residual, n_updates, jac


def _trim_residual(tot, target, coax):
    if coax:
        return np.array([tot[0][0] + tot[1][0] - target, tot[0][1] - tot[1][1]])
    return np.array([tot[0][0] - target])


def _frozen_jacobian(problem: RotorWakeProblem, march: _March, theta, step, coax):
    k = march.k  # the accepted geometry of level k (its strengths follow from the committed level)
    pos = march.integrator.positions
    base = problem.instantaneous_totals(k, pos, theta)
    cols = []
    for j in range(theta.size):
        th = theta.copy()
        th[j] += step
        pert = problem.instantaneous_totals(k, pos, th)
        cols.append((_trim_residual(pert, 0.0, coax) - _trim_residual(base, 0.0, coax)) / step)
    return np.array(cols).T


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
