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
    e1 = nodes[..., 1:-1, :] - nodes[..., :-2, :]
    e2 = nodes[..., 2:, :] - nodes[..., 1:-1, :]
    l1 = np.linalg.norm(e1, axis=-1)
    l2 = np.linalg.norm(e2, axis=-1)
    l12 = np.linalg.norm(e1 + e2, axis=-1)
    kb = 2.0 * np.cross(e1, e2) / np.maximum(l1 * l2 * l12, 1e-300)[..., None]
    g = 0.5 * (circulation[..., :-1] + circulation[..., 1:])
    delta = local_cutoff_length(core_radius, core_model)
    log_term = np.maximum(np.log(np.maximum(np.sqrt(l1 * l2), 1e-300) / delta), 0.0)
    return (g * log_term / (4.0 * math.pi))[..., None] * kb
