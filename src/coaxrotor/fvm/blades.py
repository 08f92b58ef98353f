"""Weissinger-L blade discretisation and kinematics (rigid blades).

Each blade is divided into N spanwise panels between the root cutout r_0 and the tip (cosine
spacing by default, which clusters panels at the root and tip where the load changes fastest).
Weissinger's "L method" (Weissinger 1947, NACA TM 1120; Katz & Plotkin, Low-Speed Aerodynamics,
for the horseshoe-lattice form) puts a bound vortex segment on the quarter-chord line of every panel and
enforces flow tangency at the three-quarter-chord point of the panel's mid-span; in two
dimensions this reproduces thin-airfoil theory (cl = 2 pi alpha) exactly. Here every panel's
horseshoe is: the bound segment (quarter chord, root -> tip), chordwise legs from the quarter
chord to the trailing edge at its two edge nodes, and the near wake behind the trailing edge
(``coaxrotor.fvm.solver``).

Frames (inertial, z up along the shaft, thrust +z, wake towards -z): a blade at azimuth psi has
e_r = (cos psi, sin psi, 0), e_psi = (-sin psi, cos psi, 0); it moves along e_t = s e_psi with
s = +1 for counterclockwise rotation seen from above and -1 for clockwise. At pitch theta the
chord direction (leading edge -> trailing edge) is e_c = -cos(theta) e_t - sin(theta) e_z and the
upper-surface normal is e_n = -sin(theta) e_t + cos(theta) e_z. The pitch axis is the quarter
chord line. Circulation is stored signed, s Gamma, on segments oriented root -> tip, so a positive
Gamma means positive thrust for either rotation sense (a clockwise rotor is the mirror image of a
counterclockwise one, and circulation is a pseudo-scalar).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import InputError, choice, positive_int
from ..airfoils import pack_sections
from ..geometry import Rotor

PANEL_SPACINGS = ("cosine", "uniform")


@dataclass(frozen=True)
class BladeDiscretization:
    """Spanwise discretisation of one rotor's blade (identical for all its blades).

    Parameters
    ----------
    radius : float
        Tip radius R [m].
    n_blades : int
        Number of blades Nb.
    node_r : numpy.ndarray, shape (N+1,)
        Panel edges r = y/R [-].
    mid_r : numpy.ndarray, shape (N,)
        Panel mid-spans r = y/R [-].
    node_chord : numpy.ndarray, shape (N+1,)
        Chord at the edges [m].
    mid_chord : numpy.ndarray, shape (N,)
        Chord at the mid-spans [m].
    node_twist : numpy.ndarray, shape (N+1,)
        Twist at the edges [rad].
    mid_twist : numpy.ndarray, shape (N,)
        Twist at the mid-spans [rad].
    width : numpy.ndarray, shape (N,)
        Span of every panel [m].
    section_kinds : numpy.ndarray
        Section model kinds at the mid-spans (``coaxrotor.airfoils.pack_sections``).
    section_params : numpy.ndarray
        Section parameters at the mid-spans (``pack_sections``).
    section_blob : numpy.ndarray
        Shared table data of the sections (``pack_sections``).
    band_edges : numpy.ndarray, shape (K+1,)
        Node indices where the K lumped trailed filaments leave the blade (0 = root, N = tip).
    panel_band : numpy.ndarray, shape (N,)
        The band of every panel (-1: inboard of the root release, near wake only).
    """

    radius: float
    n_blades: int
    node_r: np.ndarray
    mid_r: np.ndarray
    node_chord: np.ndarray
    mid_chord: np.ndarray
    node_twist: np.ndarray
    mid_twist: np.ndarray
    width: np.ndarray
    section_kinds: np.ndarray
    section_params: np.ndarray
    section_blob: np.ndarray
    band_edges: np.ndarray
    panel_band: np.ndarray

    @property
    def n_panels(self) -> int:
        """Number of spanwise panels N."""
        return self.mid_r.size


def discretize_blade(rotor: Rotor, n_panels: int, spacing: str = "cosine", n_filaments: int = 1) -> BladeDiscretization:
    """Panels of ``rotor``'s blade and the bands whose trailed vorticity is lumped into free filaments.

    Band edges are at the nodes nearest to equal divisions of the span.

    Parameters
    ----------
    rotor : Rotor
        The rotor (its blade's radius, root cutout, chord, twist and sections).
    n_panels : int
        Number of spanwise panels N (at least 4).
    spacing : str, optional
        ``"cosine"`` (default; clusters panels at the root and tip) or ``"uniform"``.
    n_filaments : int, optional
        Number K of lumped trailed filaments per blade, 1 <= K <= N (default 1).

    Returns
    -------
    BladeDiscretization
    """
    n = positive_int("n_panels", n_panels)
    if n < 4:
        raise InputError("n_panels", n_panels, "at least 4 panels per blade")
    choice("panel_spacing", spacing, PANEL_SPACINGS)
    k = positive_int("trailed_filaments", n_filaments)
    if k > n:
        raise InputError("trailed_filaments", n_filaments, f"at most n_panels = {n}")
    blade = rotor.blade
    r0 = blade.root_cutout
    s = np.arange(n + 1) / n
    frac = 0.5 * (1.0 - np.cos(math.pi * s)) if spacing == "cosine" else s
    node_r = r0 + (1.0 - r0) * frac
    mid_r = 0.5 * (node_r[1:] + node_r[:-1])
    R = blade.radius
    sections = [blade.section_at(float(r)).compile() for r in mid_r]
    kinds, params, blob = pack_sections(sections)
    targets = r0 + (1.0 - r0) * np.arange(k + 1) / k
    edges = [0]
    for t in targets[1:-1]:
        i = int(np.argmin(np.abs(node_r - t)))
        i = min(max(i, edges[-1] + 1), n - (k - len(edges)))
        edges.append(i)
    edges.append(n)
    edges = np.array(edges, dtype=np.int64)
    panel_band = np.searchsorted(edges, np.arange(n), side="right") - 1
    return BladeDiscretization(
        radius=R,
        n_blades=blade.n_blades,
        node_r=node_r,
        mid_r=mid_r,
        node_chord=blade.chord_at(node_r),
        mid_chord=blade.chord_at(mid_r),
        node_twist=blade.twist_at(node_r),
        mid_twist=blade.twist_at(mid_r),
        width=np.diff(node_r) * R,
        section_kinds=kinds,
        section_params=params,
        section_blob=blob,
        band_edges=edges,
        panel_band=panel_band,
    )


def with_root_release(disc: BladeDiscretization, node: int) -> BladeDiscretization:
    """Return the same discretisation with the innermost lumped filament released at ``node``.

    Panels inboard of it keep their circulation in the near wake only (no lumped part).

    Parameters
    ----------
    disc : BladeDiscretization
        The discretisation.
    node : int
        Node index of the release, 0 <= node < ``disc.band_edges[1]``.

    Returns
    -------
    BladeDiscretization
    """
    from dataclasses import replace

    edges = disc.band_edges.copy()
    if not 0 <= node < edges[1]:
        raise InputError("root release node", node, f"an index in [0, {edges[1]})")
    edges[0] = node
    band = np.searchsorted(edges, np.arange(disc.n_panels), side="right") - 1
    band[np.arange(disc.n_panels) < node] = -1
    return replace(disc, band_edges=edges, panel_band=band)


@dataclass
class BladePose:
    """Geometry of one blade at one instant (positions in metres, unit vectors dimensionless).

    Parameters
    ----------
    quarter_chord_nodes : numpy.ndarray, shape (N+1, 3)
        Quarter-chord line at the panel edges [m] (the bound vortex).
    trailing_edge_nodes : numpy.ndarray, shape (N+1, 3)
        Trailing edge at the panel edges [m].
    control_points : numpy.ndarray, shape (N, 3)
        Three-quarter-chord points at the mid-spans [m] (flow tangency).
    normals : numpy.ndarray, shape (N, 3)
        Upper-surface unit normals e_n at the control points.
    quarter_chord_mid : numpy.ndarray, shape (N, 3)
        Quarter-chord points at the mid-spans [m].
    tangential : numpy.ndarray, shape (3,)
        e_t, the direction of blade motion.
    radial : numpy.ndarray, shape (3,)
        e_r, the span direction.
    mid_pitch : numpy.ndarray, shape (N,)
        Pitch theta at the mid-spans [rad] (collective plus twist).
    """

    quarter_chord_nodes: np.ndarray  # (N+1, 3)
    trailing_edge_nodes: np.ndarray  # (N+1, 3)
    control_points: np.ndarray  # (N, 3), three-quarter chord at mid-span
    normals: np.ndarray  # (N, 3)
    quarter_chord_mid: np.ndarray  # (N, 3)
    tangential: np.ndarray  # (3,) e_t, direction of blade motion
    radial: np.ndarray  # (3,) e_r
    mid_pitch: np.ndarray  # (N,) rad


def blade_pose(disc: BladeDiscretization, azimuth: float, rotation_sign: int, hub_height: float, collective: float) -> BladePose:
    """Positions of the quarter-chord line, trailing edge and control points of one blade (module docstring: frames).

    Parameters
    ----------
    disc : BladeDiscretization
        The blade's discretisation.
    azimuth : float
        Blade azimuth psi [rad].
    rotation_sign : int
        s = +1 for counterclockwise rotation seen from above, -1 for clockwise.
    hub_height : float
        Axial position z of the rotor's hub plane [m].
    collective : float
        Collective pitch at r = 0 [rad] (the twist is added).

    Returns
    -------
    BladePose
    """
    cp, sp = math.cos(azimuth), math.sin(azimuth)
    e_r = np.array([cp, sp, 0.0])
    e_t = rotation_sign * np.array([-sp, cp, 0.0])
    e_z = np.array([0.0, 0.0, 1.0])
    hub = np.array([0.0, 0.0, hub_height])
    y_nodes = disc.node_r * disc.radius
    y_mid = disc.mid_r * disc.radius
    th_n = collective + disc.node_twist
    th_m = collective + disc.mid_twist
    chord_dir_n = -np.cos(th_n)[:, None] * e_t - np.sin(th_n)[:, None] * e_z
    chord_dir_m = -np.cos(th_m)[:, None] * e_t - np.sin(th_m)[:, None] * e_z
    qc_nodes = hub + y_nodes[:, None] * e_r
    qc_mid = hub + y_mid[:, None] * e_r
    te = qc_nodes + 0.75 * disc.node_chord[:, None] * chord_dir_n
    control = qc_mid + 0.5 * disc.mid_chord[:, None] * chord_dir_m
    normals = -np.sin(th_m)[:, None] * e_t + np.cos(th_m)[:, None] * e_z
    return BladePose(qc_nodes, te, control, normals, qc_mid, e_t, e_r, th_m)
