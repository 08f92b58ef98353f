"""Mutual interference beyond the paper: the lower rotor's induced velocity at the upper rotor.

The paper's coaxial BEMT assumes the upper rotor is unaffected by the lower. For closely spaced
rotors (Harrington's H/D = 0.08-0.09) the lower rotor's wake induces a substantial axial velocity
at the upper rotor's plane: on the axis of a semi-infinite uniform vortex cylinder of radius R the
axial velocity a distance z upstream of its start is v (1 - z / sqrt(z^2 + R^2)), 84% of the
lower rotor's own induced velocity v at z = 0.16 R.

Model: the lower rotor's far wake is a set of nested, semi-infinite vortex cylinders starting at the
lower disk, one at each annulus edge e_k, not contracted; the far-wake velocity increment is
2 lambda_il(r) (momentum theory), so the cylinder at the outer edge of annulus j has strength
gamma_j = w_j - w_{j+1} with w = 2 lambda_il. The axial velocity at the upper rotor's stations is
found by integrating the exact field of vortex rings (complete elliptic integrals) along each
cylinder. The resulting influence matrix G maps the lower rotor's induced inflow to the upper
rotor's incoming inflow: lambda_in,u = lambda_inf + G @ lambda_il.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.special import ellipe, ellipk


def ring_axial_velocity(r, zeta, a):
    """Axial velocity at radius r and axial distance zeta of a vortex ring of radius a and unit
    circulation, positive in the direction of the flow the ring drives through itself:
    u = [K(m) + (a^2 - r^2 - zeta^2) / ((a - r)^2 + zeta^2) E(m)] / (2 pi sqrt((a + r)^2 + zeta^2)),
    m = 4 a r / ((a + r)^2 + zeta^2) (on the axis: a^2 / (2 (a^2 + zeta^2)^1.5))."""
    r = np.asarray(r, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    d2 = (a + r) ** 2 + zeta**2
    m = 4.0 * a * r / d2
    m = np.minimum(m, 1.0 - 1e-15)
    denom = (a - r) ** 2 + zeta**2
    return (ellipk(m) + (a * a - r * r - zeta * zeta) / denom * ellipe(m)) / (2.0 * math.pi * np.sqrt(d2))


@lru_cache(maxsize=8)
def _gauss_unit(n_quad: int):
    """Gauss-Legendre nodes and weights on [0, 1] (computed once per order: numpy's leggauss
    solves an eigenproblem, 30 ms at 200 points, and an influence matrix needs one per cylinder)."""
    t, w = np.polynomial.legendre.leggauss(n_quad)
    t = 0.5 * (t + 1.0)
    w = 0.5 * w
    t.setflags(write=False)
    w.setflags(write=False)
    return t, w


def cylinder_axial_velocity(r, z, a, n_quad: int = 200):
    """Axial velocity at radius r, a distance z UPSTREAM of the start plane, of a semi-infinite
    vortex cylinder of radius a and unit sheet strength (far inside velocity 1, 1/2 at its start on
    the axis). Integrates rings along the cylinder with s = z_a t / (1 - t) clustering."""
    t, w = _gauss_unit(int(n_quad))
    scale = max(a, 1e-3)
    s = scale * t / (1.0 - t)
    ds = scale * w / (1.0 - t) ** 2
    r = np.atleast_1d(np.asarray(r, dtype=float))
    vals = ring_axial_velocity(r[:, None], (z + s)[None, :], a)
    return vals @ ds


@lru_cache(maxsize=32)
def _influence_cached(r_upper: tuple, edges_lower: tuple, z: float) -> np.ndarray:
    ru = np.array(r_upper)
    edges = np.array(edges_lower)
    n = edges.size - 1
    # C[i, k]: axial velocity at upper station i from the unit cylinder at edge k+1 (outer edge of annulus k)
    C = np.empty((ru.size, n))
    for k in range(n):
        C[:, k] = cylinder_axial_velocity(ru, z, edges[k + 1])
    # gamma_k = w_k - w_{k+1}, w = 2 lambda_il  ->  u = C @ D @ (2 lambda_il), D the difference operator
    D = np.eye(n) - np.eye(n, k=1)
    G = 2.0 * C @ D
    G.setflags(write=False)
    return G


def lower_to_upper_influence(r_upper: np.ndarray, edges_lower: np.ndarray, separation_over_radius: float) -> np.ndarray:
    """Influence matrix G (upper stations x lower annuli): lambda at the upper = G @ lambda_il(lower)."""
    if separation_over_radius <= 0.0:
        separation_over_radius = 1e-6
    return _influence_cached(tuple(np.round(r_upper, 15)), tuple(np.round(edges_lower, 15)),
                             round(float(separation_over_radius), 12))
