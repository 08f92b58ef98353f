"""Self-induced velocity of curved vortex filaments that straight segments miss.

At a marker where two straight segments meet, both segments' lines pass through the marker, so
neither induces anything there: the local, curvature-driven self-induction of the real curved
filament is lost, and a discretised vortex ring moves far slower than Kelvin's and Saffman's
thin-core rings (the sum of the remote segments only gives Gamma/(4 pi R) ln(8R / l) roughly, with
l the segment length instead of the core radius).

The missing part is the local induction of the two arcs replaced by chords: for a thin filament
of curvature kappa and binormal b, the arc between distances delta and l from the point induces
Gamma kappa b / (8 pi) ln(l / delta) (the local induction approximation; e.g. Saffman, Vortex
Dynamics, ch. 11). With the cut-off delta = rc exp(C) / 2 (``cores.local_cutoff_length``), C the
thin-ring constant of the core model (``cores.RING_SPEED_CONSTANT``), the discretised ring moves at
Saffman's speed Gamma / (4 pi R) [ln(8R / rc) - C] for any number of segments, as long as the
segments are longer than the core (the usual free-wake regime); the logarithm is clipped at zero
otherwise (segments shorter than the core: the correction vanishes).

    v = Gamma / (4 pi) (kappa b) ln(sqrt(l1 l2) / delta),

with kappa b = 2 (e1 x e2) / (|e1| |e2| |e1 + e2|) the discrete curvature binormal of the circle
through the three markers (e1, e2 the adjacent segments) and Gamma the mean circulation of the two.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .cores import local_cutoff_length


def curvature_self_induction(nodes: np.ndarray, circulation: np.ndarray, core_radius: np.ndarray, core_model: str) -> np.ndarray:
    """Local (curvature) self-induced velocity at the interior nodes of polylines [m/s].

    The local induction approximation of the two arcs replaced by chords (module docstring), cut off at
    ``cores.local_cutoff_length`` so that a discretised ring moves at Saffman's thin-core speed.

    Parameters
    ----------
    nodes : numpy.ndarray, shape (..., n, 3)
        Marker positions [m].
    circulation : numpy.ndarray, shape (..., n-1)
        Circulation Gamma of the segments [m^2/s], oriented from node i to i+1.
    core_radius : numpy.ndarray, shape (..., n-2)
        Viscous core radius rc at the interior nodes [m].
    core_model : str
        Core model name (a key of ``cores.RING_SPEED_CONSTANT``), which sets the thin-ring constant C of the cut-off.

    Returns
    -------
    numpy.ndarray, shape (..., n-2, 3)
        Velocity [m/s] at nodes 1 .. n-2 (zero where the segments are shorter than the core).
    """
    nodes = np.asarray(nodes, dtype=np.float64)
    lead = nodes.shape[:-2]
    n = nodes.shape[-2]
    out = np.empty(lead + (max(n - 2, 0), 3))
    if n < 3:
        return out
    cutoff_factor = float(local_cutoff_length(1.0, core_model))  # delta per unit core radius
    _curvature_self_induction(
        np.ascontiguousarray(nodes.reshape(-1, n, 3)),
        np.ascontiguousarray(np.broadcast_to(circulation, lead + (n - 1,)).reshape(-1, n - 1), dtype=np.float64),
        np.ascontiguousarray(np.broadcast_to(core_radius, lead + (n - 2,)).reshape(-1, n - 2), dtype=np.float64),
        cutoff_factor, out.reshape(-1, n - 2, 3),
    )  # fmt: skip
    return out


@njit(error_model="numpy", cache=True)
def _curvature_self_induction(nodes, circulation, core_radius, cutoff_factor, out):
    """Compiled loop of :func:`curvature_self_induction` (serves it alone): ``nodes`` (F, n, 3) [m],
    ``circulation`` (F, n-1) [m^2/s], ``core_radius`` (F, n-2) [m], delta = ``cutoff_factor`` x rc;
    writes the velocity at nodes 1 .. n-2 into ``out`` (F, n-2, 3) [m/s]."""
    inv4pi = 1.0 / (4.0 * math.pi)
    for f in range(nodes.shape[0]):
        for i in range(nodes.shape[1] - 2):
            e1x = nodes[f, i + 1, 0] - nodes[f, i, 0]
            e1y = nodes[f, i + 1, 1] - nodes[f, i, 1]
            e1z = nodes[f, i + 1, 2] - nodes[f, i, 2]
            e2x = nodes[f, i + 2, 0] - nodes[f, i + 1, 0]
            e2y = nodes[f, i + 2, 1] - nodes[f, i + 1, 1]
            e2z = nodes[f, i + 2, 2] - nodes[f, i + 1, 2]
            l1 = math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
            l2 = math.sqrt(e2x * e2x + e2y * e2y + e2z * e2z)
            sx, sy, sz = e1x + e2x, e1y + e2y, e1z + e2z
            l12 = math.sqrt(sx * sx + sy * sy + sz * sz)
            scale = 2.0 / max(l1 * l2 * l12, 1e-300)
            g = 0.5 * (circulation[f, i] + circulation[f, i + 1])
            delta = core_radius[f, i] * cutoff_factor
            log_term = max(math.log(max(math.sqrt(l1 * l2), 1e-300) / delta), 0.0)
            c = g * log_term * inv4pi * scale
            out[f, i, 0] = c * (e1y * e2z - e1z * e2y)
            out[f, i, 1] = c * (e1z * e2x - e1x * e2z)
            out[f, i, 2] = c * (e1x * e2y - e1y * e2x)
