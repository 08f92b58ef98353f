"""Canonical problems with known solutions, for verifying the kernels and the integrators alone.

* :func:`straight_segment_velocity`: the closed-form velocity of a straight potential-vortex segment
  (Biot-Savart; e.g. Katz & Plotkin, Low-Speed Aerodynamics): |V| = Gamma / (4 pi h) (cos beta1 - cos beta2).
* :func:`vortex_ring_polygon`: a vortex ring discretised into straight segments, to compare its
  self-induced speed with Saffman's thin-core result (:func:`coaxrotor.fvm.cores.ring_speed`).
* :func:`helical_wake`: a prescribed, non-contracting helical tip-vortex wake of N_b blades, whose
  azimuthally averaged axial velocity at the rotor disk tends to the semi-infinite vortex cylinder
  value gamma_t / 2 = N_b Gamma / (2 p) (p: helix pitch per revolution), i.e. the actuator-disk
  (momentum) induced velocity of the rotor that carries that circulation.
* :class:`PrescribedFieldProblem`: markers released from rotating points and convected by an
  analytic, nonlinear, steady velocity field, in the (psi, zeta) form of Eq. 20; the exact answer
  is the ODE solution along each characteristic (:meth:`PrescribedFieldProblem.exact`). Used for
  the order-of-accuracy test of the PC2B scheme.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp


def straight_segment_velocity(point, start, end, circulation):
    """Velocity [m/s] of a singular straight vortex segment (start -> end) at one point."""
    p, a, b = (np.asarray(x, dtype=float) for x in (point, start, end))
    t = (b - a) / np.linalg.norm(b - a)
    foot = a + np.dot(p - a, t) * t
    h_vec = p - foot
    h = np.linalg.norm(h_vec)
    cos1 = np.dot(t, p - a) / np.linalg.norm(p - a)
    cos2 = np.dot(t, p - b) / np.linalg.norm(p - b)
    direction = np.cross(t, h_vec / h)
    return circulation / (4.0 * math.pi * h) * (cos1 - cos2) * direction


def vortex_ring_polygon(radius: float, n_segments: int, center=(0.0, 0.0, 0.0)):
    """Nodes (n_segments + 1, 3) of a ring in the plane z = center_z, counterclockwise seen from
    +z (so positive circulation induces +z velocity inside and the ring moves towards +z)."""
    theta = np.linspace(0.0, 2.0 * math.pi, n_segments + 1)
    c = np.asarray(center, dtype=float)
    nodes = np.stack([radius * np.cos(theta), radius * np.sin(theta), np.zeros_like(theta)], axis=1) + c
    nodes[-1] = nodes[0]
    return nodes


def helical_wake(radius, pitch, n_blades, n_turns, steps_per_turn, clockwise=False):
    """Nodes (n_blades, n_nodes, 3) of N_b helical tip vortices leaving the rotor plane z = 0 at
    radius R and descending by ``pitch`` per revolution (counterclockwise rotation by default)."""
    n_nodes = int(round(n_turns * steps_per_turn)) + 1
    zeta = np.arange(n_nodes) * (2.0 * math.pi / steps_per_turn)
    sense = -1.0 if clockwise else 1.0
    out = np.empty((n_blades, n_nodes, 3))
    for b in range(n_blades):
        psi = 2.0 * math.pi * b / n_blades - sense * zeta  # trailed when the blade was behind
        out[b, :, 0] = radius * np.cos(psi)
        out[b, :, 1] = radius * np.sin(psi)
        out[b, :, 2] = -pitch * zeta / (2.0 * math.pi)
    return out


def vortex_cylinder_disk_velocity(circulation, pitch, n_blades):
    """Axial velocity magnitude at the end plane of a semi-infinite vortex cylinder inside its
    radius: gamma_t / 2 with gamma_t = N_b Gamma / p the tangential vorticity per unit length."""
    return n_blades * circulation / (2.0 * pitch)


class PrescribedFieldProblem:
    """Markers from points rotating at radius ``radius`` (``n_lines`` of them, equally spaced) in
    a steady analytic field resembling a contracting, accelerating, swirling slipstream:

        v_z = -w0 (2 - exp(z / ell)),   v_rho = -beta rho exp(z / ell) (z <= 0 below the plane),
        v_theta = omega_s rho.

    All lengths in metres, speeds in m/s; ``step_angle`` d [rad], ``n_ages`` ages 0..n_ages-1."""

    def __init__(self, step_angle, n_ages, rotor_speed=10.0, radius=1.0, n_lines=2,
                 w0=0.5, ell=0.6, beta=0.4, omega_s=0.8):  # fmt: skip
        self.step_angle = float(step_angle)
        self.rotor_speed = float(rotor_speed)
        self.radius = float(radius)
        self.n_lines = int(n_lines)
        #: the release points turn counterclockwise (+1 about z): for the rotating-frame schemes
        self.rotation_senses = [np.ones(self.n_lines)]
        self.n_ages = int(n_ages)
        self.w0, self.ell, self.beta, self.omega_s = w0, ell, beta, omega_s
        self.n_evaluations = 0

    def field(self, x):
        x = np.asarray(x, dtype=float)
        e = np.exp(np.minimum(x[..., 2], 0.0) / self.ell)
        v = np.empty_like(x)
        v[..., 0] = -self.beta * e * x[..., 0] - self.omega_s * x[..., 1]
        v[..., 1] = -self.beta * e * x[..., 1] + self.omega_s * x[..., 0]
        v[..., 2] = -self.w0 * (2.0 - e)
        return v

    def release_point(self, psi):
        psi = np.asarray(psi, dtype=float)[..., None] + 2.0 * math.pi * np.arange(self.n_lines) / self.n_lines
        return np.stack([self.radius * np.cos(psi), self.radius * np.sin(psi), np.zeros_like(psi)], axis=-1)

    def boundary(self, k):
        return [self.release_point(k * self.step_angle)]

    def velocity(self, k, positions, final):
        self.n_evaluations += 1
        return [self.field(p) for p in positions]

    def exact(self, k):
        """Exact r(k, l) for l = 0..n_ages-1, shape (n_lines, n_ages, 3).

        The field is axisymmetric, so every marker's path is a rotation of the path of a marker
        released at angle 0; that path is integrated once (DOP853, rtol 1e-12) with dense output."""
        t = np.arange(self.n_ages) * self.step_angle / self.rotor_speed
        sol = solve_ivp(
            lambda _, y: self.field(y), (0.0, max(t[-1], 1e-12)), np.array([self.radius, 0.0, 0.0]),
            rtol=1e-12, atol=1e-13, method="DOP853", dense_output=True,
        )  # fmt: skip
        path = sol.sol(t).T  # (n_ages, 3)
        release = (k - np.arange(self.n_ages)) * self.step_angle
        out = np.empty((self.n_lines, self.n_ages, 3))
        for i in range(self.n_lines):
            ang = release + 2.0 * math.pi * i / self.n_lines
            ca, sa = np.cos(ang), np.sin(ang)
            out[i, :, 0] = ca * path[:, 0] - sa * path[:, 1]
            out[i, :, 1] = sa * path[:, 0] + ca * path[:, 1]
            out[i, :, 2] = path[:, 2]
        return out
