"""Topology of a rotor wake: which vortex lines exist, where they leave the blades, and how their
strengths follow from the bound circulation.

Nothing here depends on time or on the wake's shape; a :class:`WakeTopology` is built once per
discretisation (and once more when the root filament's release node is placed). Lines:

* lumped free filaments: one per band edge of every blade (``BladeDiscretization.band_edges``;
  the root edge is skipped with ``root_vortex="none"``), arrays of n_ages + 1 markers;
* near-wake trailers: one per remaining trailing-edge node of every blade, n_nw + 1 markers; at a
  release node the filament's first n_nw + 1 markers are that node's near-wake trailer;
* attached elements, linear in the bound circulation: bound vortex segments and chordwise legs
  of every blade, then the near-wake trailers and the spanwise closing line at the near wake's
  end, with sparse strength maps (docs/theory.md, "Free-vortex wake").

The model is described in the ``coaxrotor.fvm.solver`` module docstring and docs/fvm.md.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import numpy as np
from scipy import sparse

from ..geometry import Rotor
from .blades import BladeDiscretization, with_root_release
from .settings import FVMSettings


@dataclass(frozen=True)
class RotorEntry:
    """One rotor of the system as the wake sees it.

    rotor : the ``Rotor``; disc : its blade discretisation (``blades.discretize_blade``);
    sign : rotation sense about +z (+1 counterclockwise seen from above, -1 clockwise);
    hub_height : z of the rotor plane [m] (0 upper, -separation lower);
    phase : azimuth [rad] of the reference blade at time level 0 (the coaxial index angle)."""

    rotor: Rotor
    disc: BladeDiscretization
    sign: int
    hub_height: float
    phase: float


class SectorImages(NamedTuple):
    """The lines of one family under the wake's g-fold rotational symmetry
    (:meth:`WakeTopology.sector_images`).

    Attributes
    ----------
    sectors : int
        g (1: no symmetry to use).
    fundamental : numpy.ndarray of int
        The lines of the first sector, in line order.
    source : numpy.ndarray of int
        Per line, its first-sector line as a position in ``fundamental``.
    rotation : numpy.ndarray of int
        Per line, m of the rotation by 2 pi m / g about the shaft that takes its source line to it
        (0 for the first sector's own lines).
    """

    sectors: int
    fundamental: np.ndarray
    source: np.ndarray
    rotation: np.ndarray


class AttachedElements(NamedTuple):
    """Segments whose strength is linear in the bound circulation Gamma (n_seg of them).

    starts, ends : (n_seg, 3) end points [m]; cores : (n_seg,) core radii [m];
    m_full, m_nw : sparse (n_seg, n_panels_total) maps, strength = m_full @ Gamma - m_nw @ Gamma_lumped
    [m^2/s] (the near-wake rows carry the trailed vorticity not yet lumped into the filaments);
    n_att : number of leading rows that are bound segments and chordwise legs; owner : (n_seg,)
    global blade index of every segment; m_full_T, m_nw_T : the maps' transposes (made once with
    the maps: a blade solve contracts with them twice per evaluation)."""

    starts: np.ndarray
    ends: np.ndarray
    cores: np.ndarray
    m_full: sparse.csr_matrix
    m_nw: sparse.csr_matrix
    n_att: int
    owner: np.ndarray
    m_full_T: sparse.csc_matrix
    m_nw_T: sparse.csc_matrix


def sheet_core(disc: BladeDiscretization) -> np.ndarray:
    """Returns the core radius [m] of the chordwise legs and near-wake trailers at the N + 1 nodes
    of ``disc`` (a blade discretisation): half the local trailer spacing, so the discrete trailers represent a continuous sheet. It must not
    depend on the chord: a control point sits half a panel width from its legs, and cores wider
    than that would hide the legs and leave a near-singular Weissinger-L system on narrow panels."""
    w = np.empty(disc.n_panels + 1)
    w[1:-1] = 0.5 * (disc.width[1:] + disc.width[:-1])
    w[0], w[-1] = disc.width[0], disc.width[-1]
    return 0.5 * w


def root_release_from_loading(entries: Sequence[RotorEntry], gamma: np.ndarray, panel_offset,
                              blades) -> tuple[tuple[int, int], ...]:  # fmt: skip
    """Release node of the root filament (K = 1) of each rotor: the node nearest the centroid of the
    inboard trailed vorticity, sum(y_i g_i) / sum(g_i) over the nodes inboard of the peak
    circulation (g_i = Gamma_i - Gamma_{i-1} > 0), of the rotor's blade-averaged circulation.

    entries : the rotors (:class:`RotorEntry`); gamma : (n_panels_total,) bound circulation
    [m^2/s]; panel_offset, blades : as on :class:`WakeTopology`. Returns per rotor (release node,
    node of peak circulation)."""
    out = []
    for ei, e in enumerate(entries):
        idx = [gb for gb, (ej, _) in enumerate(blades) if ej == ei]
        n = e.disc.n_panels
        g = np.mean([gamma[panel_offset[gb] : panel_offset[gb] + n] for gb in idx], axis=0)
        i_max = int(np.argmax(g))
        jumps = np.diff(np.concatenate([[0.0], g[: i_max + 1]]))  # nodes 0..i_max
        jumps = np.maximum(jumps, 0.0)
        if jumps.sum() <= 0.0:
            node = 0
        else:
            y = e.disc.node_r[: i_max + 1]
            yc = float(np.sum(y * jumps) / np.sum(jumps))
            node = int(np.argmin(np.abs(e.disc.node_r[: i_max + 1] - yc)))
        out.append((min(node, n - 1), i_max))
    return tuple(out)


class WakeTopology:
    """Lines, release nodes and strength maps of the wake of one or two rotors.

    Parameters
    ----------
    entries : list of :class:`RotorEntry`
        The rotors, upper (or only) first.
    settings : FVMSettings
        Uses ``wake_revolutions``, ``free_wake_revolutions``, ``near_wake_extent`` [rad],
        ``root_vortex``, ``blade_core_fraction``.
    root_release : tuple of (int, int)
        Per rotor, (release node, peak-circulation node) of the root filament
        (:func:`root_release_from_loading`); empty: the discretisation's own band edges.

    Attributes (arrays over the lumped filaments ``fl_*``, over the near-wake trailers ``nw_*``):
    ``blades`` (rotor index, blade index) per global blade; ``panel_offset`` first panel of every
    blade in the global panel vector (``n_unknowns`` panels); ``n_ages`` L, ``n_free``, ``n_nw``
    segments of the filaments, the free part and the near wake; ``fl_blade``, ``fl_node``,
    ``fl_rotor``, ``fl_edge_index`` (band edge), ``fl_sign`` (rotation sense), ``fl_min_core``
    (core floor [m]); ``nw_blade``, ``nw_node``; ``node_lines`` per blade, the (family, line) of
    every trailing-edge node; ``rotation_senses`` per family, the sense of the rotor trailing each
    line (for the rotating-frame integrators)."""

    def __init__(self, entries: Sequence[RotorEntry], settings: FVMSettings, root_release=()):
        self.settings = settings
        self.root_release = tuple((int(a), int(b)) for a, b in root_release)
        self._base_entries = list(entries)
        if self.root_release:
            entries = [dataclasses.replace(e, disc=with_root_release(e.disc, node))
                       for e, (node, _) in zip(entries, self.root_release)]  # fmt: skip
        self.entries = list(entries)
        R = self.entries[0].rotor.radius
        self.radius = R
        d = settings.azimuth_step
        self.step_angle = d
        self.n_ages = max(2, round(settings.wake_revolutions * 2.0 * math.pi / d))  # L segments
        self.n_free = min(self.n_ages, max(2, round(settings.free_wake_revolutions * 2.0 * math.pi / d)))
        self.n_nw = max(1, round(settings.near_wake_extent / d))
        self.blades = [(ei, b) for ei, e in enumerate(self.entries) for b in range(e.disc.n_blades)]
        self.n_blades_total = len(self.blades)
        self.panel_offset = np.cumsum([0] + [self.entries[ei].disc.n_panels for ei, _ in self.blades])
        self.n_unknowns = int(self.panel_offset[-1])
        self._build_lines()
        self._attached = None

    def with_root_release(self, root_release) -> "WakeTopology":
        """Returns the topology of the same rotors with the root filaments released at
        ``root_release`` (per rotor (release node, peak node), see the class)."""
        return WakeTopology(self._base_entries, self.settings, root_release)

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
        self.band_maps = self._build_band_maps()  # kernels.lumped_trailer_strengths' arrays
        # Inboard filaments stand for a spread trailed sheet, not a rolled-up vortex: their core is
        # at least half the radial extent of the vorticity they lump (between the neighbouring band
        # centres; for the root filament of K = 1, between the root and the peak circulation).
        root_extent = {ei: float(self.entries[ei].disc.node_r[peak] - self.entries[ei].disc.node_r[0])
                       for ei, (_, peak) in enumerate(self.root_release)}  # fmt: skip
        floor = np.zeros(self.n_fl)
        for i in range(self.n_fl):
            disc = self.entries[fl_rotor[i]].disc
            edges = disc.band_edges
            b = fl_band_lo[i]
            if b == edges.size - 1:
                continue  # the tip vortex
            r_mid = 0.5 * (disc.node_r[edges[1:]] + disc.node_r[edges[:-1]])
            if b == 0:
                extent = root_extent.get(fl_rotor[i], disc.node_r[edges[1]] - disc.node_r[edges[0]])
            else:
                extent = r_mid[b] - r_mid[b - 1]
            floor[i] = 0.5 * extent * self.radius
        self.fl_min_core = floor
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
        blade_sign = np.array([self.entries[ei].sign for ei, _ in self.blades], dtype=float)
        self.rotation_senses = [self.fl_sign.copy(), blade_sign[self.nw_blade] if self.n_nwl else np.zeros(0)]

    # ------------------------------------------------------------------ symmetry
    @property
    def sector_count(self) -> int:
        """g, the order of the wake's rotational symmetry in axial flow: the greatest common divisor
        of the rotors' blade counts (rotating the system by 2 pi / g about the shaft maps every rotor's
        blades onto its own blades, whatever the rotation senses and the index angle)."""
        return math.gcd(*(e.disc.n_blades for e in self.entries))

    def sector_images(self, family: int) -> SectorImages:
        """Returns the :class:`SectorImages` of the lines of ``family`` (0 filaments, 1 near-wake
        trailers): the lines of the blades of the first sector (blade index b < N_b / g of every
        rotor) and, for every line, the first-sector line and the rotation (multiple of 2 pi / g)
        whose image it is. Blade b of a rotor of sense s sits at azimuth phase + s (psi + 2 pi b / N_b),
        so a rotation by 2 pi m / g takes blade b0 to b0 + s m N_b / g (mod N_b); the blades of a rotor
        share their line layout, so the k-th line of one blade is the image of the k-th of the other."""
        g = self.sector_count
        line_blade = self.fl_blade if family == 0 else self.nw_blade
        rank = np.zeros(line_blade.size, dtype=np.int64)
        first_of = {}
        for i, gb in enumerate(line_blade):
            first_of.setdefault(int(gb), i)
            rank[i] = i - first_of[int(gb)]
        gb_of = {blade: gb for gb, blade in enumerate(self.blades)}
        source = np.empty(line_blade.size, dtype=np.int64)
        rotation = np.empty(line_blade.size, dtype=np.int64)
        for i, gb in enumerate(line_blade):
            ei, b = self.blades[int(gb)]
            e = self.entries[ei]
            per_sector = e.disc.n_blades // g
            q, b0 = divmod(b, per_sector)
            rotation[i] = (e.sign * q) % g
            source[i] = first_of[gb_of[(ei, b0)]] + rank[i]
        fundamental = np.flatnonzero(source == np.arange(line_blade.size))
        position = np.full(line_blade.size, -1, dtype=np.int64)
        position[fundamental] = np.arange(fundamental.size)
        return SectorImages(g, fundamental, position[source], rotation)

    # ------------------------------------------------------------------ strengths
    def _build_band_maps(self):
        """The flat band arrays of ``kernels.lumped_trailer_strengths`` (``band_maps``): panel
        widths, per band its panel range and tip flag, per panel its band, per filament the bands
        beside its edge and its rotation sense (all blades in global order). From them the kernel
        gives, for a bound circulation, the lumped filaments' newest strengths (the jump in lumped
        band circulation at their edge, times the rotation sense) and the lumped distribution per
        panel: a band's circulation is the width-weighted mean over its panels, the peak for the
        outermost (tip) band; panels inboard of the first band edge carry none."""
        width = np.empty(self.n_unknowns)
        panel_band = np.full(self.n_unknowns, -1, dtype=np.int64)
        band_lo, band_hi, band_tip, first_band = [], [], [], []
        for gb, (ei, _) in enumerate(self.blades):
            disc = self.entries[ei].disc
            off = int(self.panel_offset[gb])
            first_band.append(len(band_lo))
            k = disc.band_edges.size - 1
            for b in range(k):
                band_lo.append(off + int(disc.band_edges[b]))
                band_hi.append(off + int(disc.band_edges[b + 1]))
                band_tip.append(b == k - 1)
            width[off : off + disc.n_panels] = disc.width
            inside = disc.panel_band >= 0
            panel_band[off : off + disc.n_panels][inside] = first_band[-1] + disc.panel_band[inside]
        fl_below = np.full(self.n_fl, -1, dtype=np.int64)
        fl_above = np.full(self.n_fl, -1, dtype=np.int64)
        for i in range(self.n_fl):
            gb = int(self.fl_blade[i])
            b = int(self.fl_edge_index[i])
            k = self.entries[self.blades[gb][0]].disc.band_edges.size - 1
            if b >= 1:
                fl_below[i] = first_band[gb] + b - 1
            if b < k:
                fl_above[i] = first_band[gb] + b
        return (width, np.array(band_lo, dtype=np.int64), np.array(band_hi, dtype=np.int64),
                np.array(band_tip, dtype=np.bool_), panel_band, fl_below, fl_above,
                np.ascontiguousarray(self.fl_sign, dtype=np.float64))

    def strength_for_level(self, strength: np.ndarray, strength_level: int, k: int) -> np.ndarray:
        """Returns the filament segment strengths (n_fl, L) [m^2/s] to use at level ``k`` from the
        ones, ``strength`` [m^2/s], accepted at ``strength_level``: a copy when k is that level, shifted one age older when it is the
        next (age 0 keeps the previous newest strength until the blade solve replaces it)."""
        if k == strength_level:
            return strength.copy()
        if k == strength_level + 1:
            s = np.empty_like(strength)
            s[:, 1:] = strength[:, :-1]
            s[:, 0] = strength[:, 0]
            return s
        raise RuntimeError(f"level {k} requested after level {strength_level} was committed")

    # ------------------------------------------------------------------ element assembly
    def node_lines_of(self, positions: Sequence[np.ndarray], gb: int) -> np.ndarray:
        """Returns the near-wake marker lines (n_nodes, n_nw + 1, 3) [m] of every node of blade
        ``gb``, taken from the marker ``positions`` (families) [m]."""
        fil, nw = positions
        out = np.empty((len(self.node_lines[gb]), self.n_nw + 1, 3))
        for i, (fam, li) in enumerate(self.node_lines[gb]):
            out[i] = fil[li, : self.n_nw + 1] if fam == 0 else nw[li]
        return out

    def attached_elements(self, poses, positions: Sequence[np.ndarray]) -> AttachedElements:
        """Returns the :class:`AttachedElements` for the blade ``poses`` (``blades.BladePose`` per global blade) and
        the marker ``positions`` (families) [m]; the maps, cores and owners are built once."""
        if self._attached is None:
            self._attached = self._attached_maps()
        cores, m_full, m_nw, n_att, owner, m_full_T, m_nw_T = self._attached
        starts, ends = [], []
        for gb in range(self.n_blades_total):
            qc, te = poses[gb].quarter_chord_nodes, poses[gb].trailing_edge_nodes
            starts += [qc[:-1], qc]
            ends += [qc[1:], te]
        for gb in range(self.n_blades_total):
            lines = self.node_lines_of(positions, gb)  # (n+1, n_nw+1, 3)
            last = lines[:, -1]
            starts += [lines[:, :-1].reshape(-1, 3), last[1:]]
            ends += [lines[:, 1:].reshape(-1, 3), last[:-1]]
        return AttachedElements(np.concatenate(starts), np.concatenate(ends), cores, m_full, m_nw, n_att, owner,
                                m_full_T, m_nw_T)

    def _attached_maps(self):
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

        def bound(seg, off, n, s):
            for j in range(n):
                rows.append(seg + j)
                cols.append(off + j)
                vals.append(s)

        for gb, (ei, _) in enumerate(self.blades):  # bound segments, then chordwise legs
            e = self.entries[ei]
            disc, n, off, s = e.disc, e.disc.n_panels, self.panel_offset[gb], e.sign
            cores += [settings.blade_core_fraction * disc.mid_chord, sheet_core(disc)]
            bound(seg, off, n, s)
            seg += n
            for i in range(n + 1):
                trailer(seg + i, off, i, n, s)
            seg += n + 1
            owner.extend([gb] * (2 * n + 1))
        n_att = seg
        for gb, (ei, _) in enumerate(self.blades):  # near-wake trailers, then the closing line
            e = self.entries[ei]
            disc, n, off, s = e.disc, e.disc.n_panels, self.panel_offset[gb], e.sign
            cores += [np.repeat(sheet_core(disc), self.n_nw), settings.blade_core_fraction * disc.mid_chord]
            for i in range(n + 1):
                for l in range(self.n_nw):
                    trailer(seg + i * self.n_nw + l, off, i, n, s)
            seg += (n + 1) * self.n_nw
            bound(seg, off, n, s)
            seg += n
            owner.extend([gb] * ((n + 1) * self.n_nw + n))
        m_full = sparse.csr_matrix(
            (np.array(vals, dtype=float), (np.array(rows), np.array(cols))), shape=(seg, self.n_unknowns)
        )
        keep = sparse.diags((np.arange(seg) >= n_att).astype(float))
        m_nw = (keep @ m_full).tocsr()
        return np.concatenate(cores), m_full, m_nw, n_att, np.array(owner), m_full.T, m_nw.T

    def filament_segments(self, fil_pos: np.ndarray, strength: np.ndarray, include_first: bool = True):
        """Free and far-wake filament segments (the far wake coarsened by ``far_wake_coarsening``).

        fil_pos : (n_fl, L + 1, 3) marker positions [m]; strength : (n_fl, L) [m^2/s];
        include_first : whether the newest segments (age 0 -> 1) are included.
        Returns (starts, ends, circulation, ages [rad], core floors [m]), one entry per segment."""
        L, Lf = self.n_ages, self.n_free
        first = 0 if include_first else 1
        nodes, ages, floor = self._segment_layout(first)
        starts = [fil_pos[:, first:Lf].reshape(-1, 3)]
        ends = [fil_pos[:, first + 1 : Lf + 1].reshape(-1, 3)]
        gam = [strength[:, first:Lf].ravel()]
        if L > Lf:
            starts.append(fil_pos[:, nodes[:-1]].reshape(-1, 3))
            ends.append(fil_pos[:, nodes[1:]].reshape(-1, 3))
            gam.append(strength[:, nodes[:-1]].ravel())
        return np.concatenate(starts), np.concatenate(ends), np.concatenate(gam), ages, floor

    def _segment_layout(self, first: int):
        """(far-wake nodes, ages [rad], core floors [m]) of :meth:`filament_segments` from segment
        ``first``: they depend on the topology alone, so they are made once per ``first`` (every
        derivative evaluation asks for them twice). The ages and floors are read-only."""
        cache = self.__dict__.setdefault("_layouts", {})
        layout = cache.get(first)
        if layout is None:
            L, Lf = self.n_ages, self.n_free
            m = self.settings.far_wake_coarsening
            idx_free = np.arange(first, Lf)
            ages = [np.broadcast_to((idx_free + 0.5) * self.step_angle, (self.n_fl, idx_free.size)).ravel()]
            floor = [np.repeat(self.fl_min_core, idx_free.size)]
            nodes = None
            if L > Lf:
                nodes = np.unique(np.append(np.arange(Lf, L + 1, m), L))
                ages.append(np.broadcast_to(0.5 * (nodes[:-1] + nodes[1:]) * self.step_angle,
                                            (self.n_fl, nodes.size - 1)).ravel())
                floor.append(np.repeat(self.fl_min_core, nodes.size - 1))
            layout = (nodes, np.concatenate(ages), np.concatenate(floor))
            for a in layout[1:]:
                a.setflags(write=False)
            cache[first] = layout
        return layout
