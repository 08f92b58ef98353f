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
    """Axial velocity induced by a vortex ring of unit circulation.

    Positive in the direction of the flow the ring drives through itself:
    u = [K(m) + (a^2 - r^2 - zeta^2) / ((a - r)^2 + zeta^2) E(m)] / (2 pi sqrt((a + r)^2 + zeta^2)),
    m = 4 a r / ((a + r)^2 + zeta^2) (on the axis: a^2 / (2 (a^2 + zeta^2)^1.5)). Lengths in any one
    unit (here: fractions of the rotor radius).

    Parameters
    ----------
    r : array_like
        Radius of the field point.
    zeta : array_like
        Axial distance of the field point from the ring's plane.
    a : float
        Ring radius.

    Returns
    -------
    numpy.ndarray
        Axial velocity per unit circulation [1 / length].
    """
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
    """Axial velocity upstream of a semi-infinite vortex cylinder of unit sheet strength.

    Far inside the cylinder the velocity is 1, on the axis at its start 1/2. The rings along the
    cylinder are integrated by Gauss-Legendre quadrature with s = a t / (1 - t) clustering.

    Parameters
    ----------
    r : array_like
        Radii of the field points (same unit as ``a``, here fractions of R).
    z : float
        Distance of the field points UPSTREAM of the cylinder's start plane.
    a : float
        Cylinder radius.
    n_quad : int, optional
        Quadrature points along the cylinder (default 200).

    Returns
    -------
    numpy.ndarray, shape (len(r),)
        Axial velocity per unit sheet strength [-].
    """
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
    """Influence matrix G of the lower rotor's induced inflow on the upper rotor's incoming inflow.

    lambda_in,u = lambda_inf + G @ lambda_il (module docstring: nested, uncontracted vortex cylinders
    at the lower annulus edges; an extension beyond the paper, which keeps the upper rotor isolated).

    Parameters
    ----------
    r_upper : numpy.ndarray
        Upper-rotor station radii r = y / R [-].
    edges_lower : numpy.ndarray
        Lower-rotor annulus edges r = y / R [-], increasing (one more than the lower stations).
    separation_over_radius : float
        Rotor spacing z / R [-] (a value <= 0 is taken as 1e-6).

    Returns
    -------
    numpy.ndarray, shape (upper stations, lower annuli)
        G [-], read-only (cached).
    """
    if separation_over_radius <= 0.0:
        separation_over_radius = 1e-6
    return _influence_cached(tuple(np.round(r_upper, 15)), tuple(np.round(edges_lower, 15)),
                             round(float(separation_over_radius), 12))
