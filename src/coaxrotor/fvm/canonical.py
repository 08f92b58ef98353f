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
    """Velocity of a singular straight vortex segment (start -> end) at one point (Biot-Savart closed form).

    Parameters
    ----------
    point : array_like, shape (3,)
        Field point [m] (not on the segment's line).
    start : array_like, shape (3,)
        Segment start [m].
    end : array_like, shape (3,)
        Segment end [m].
    circulation : float
        Gamma [m^2/s], oriented start -> end.

    Returns
    -------
    numpy.ndarray, shape (3,)
        Velocity [m/s].
    """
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
    """Nodes of a vortex ring discretised into straight segments.

    The ring lies in the plane z = center_z, counterclockwise seen from +z (so positive circulation
    induces +z velocity inside and the ring moves towards +z).

    Parameters
    ----------
    radius : float
        Ring radius [m].
    n_segments : int
        Number of straight segments.
    center : array_like, shape (3,), optional
        Ring centre [m] (default the origin).

    Returns
    -------
    numpy.ndarray, shape (n_segments + 1, 3)
        Node positions [m], the last equal to the first.
    """
    theta = np.linspace(0.0, 2.0 * math.pi, n_segments + 1)
    c = np.asarray(center, dtype=float)
    nodes = np.stack([radius * np.cos(theta), radius * np.sin(theta), np.zeros_like(theta)], axis=1) + c
    nodes[-1] = nodes[0]
    return nodes


def helical_wake(radius, pitch, n_blades, n_turns, steps_per_turn, clockwise=False):
    """Nodes of N_b prescribed, non-contracting helical tip vortices.

    They leave the rotor plane z = 0 at radius R and descend by ``pitch`` per revolution.

    Parameters
    ----------
    radius : float
        Helix radius R [m].
    pitch : float
        Axial descent per revolution p [m].
    n_blades : int
        Number of blades N_b (one helix each, equally spaced in azimuth).
    n_turns : float
        Length of each helix [revolutions].
    steps_per_turn : int
        Nodes per revolution.
    clockwise : bool, optional
        Clockwise rotation seen from above (default False: counterclockwise).

    Returns
    -------
    numpy.ndarray, shape (n_blades, n_nodes, 3)
        Node positions [m], n_nodes = round(n_turns steps_per_turn) + 1.
    """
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
    """Axial velocity at the end plane of a semi-infinite vortex cylinder, inside its radius: gamma_t / 2.

    gamma_t = N_b Gamma / p is the tangential vorticity per unit length of the helical wake it averages.

    Parameters
    ----------
    circulation : float
        Tip-vortex circulation Gamma [m^2/s].
    pitch : float
        Helix pitch per revolution p [m].
    n_blades : int
        Number of blades N_b.

    Returns
    -------
    float
        Velocity magnitude [m/s].
    """
    return n_blades * circulation / (2.0 * pitch)


class PrescribedFieldProblem:
    """Markers released from rotating points and convected by a steady analytic field (a :class:`MarkerProblem`).

    The field resembles a contracting, accelerating, swirling slipstream:

        v_z = -w0 (2 - exp(z / ell)),   v_rho = -beta rho exp(z / ell) (z <= 0 below the plane),
        v_theta = omega_s rho.

    Parameters
    ----------
    step_angle : float
        Delta psi = Delta zeta [rad].
    n_ages : int
        Marker ages 0 .. n_ages-1 per line.
    rotor_speed : float, optional
        Omega of the release points [rad/s] (default 10).
    radius : float, optional
        Release radius [m] (default 1).
    n_lines : int, optional
        Number of release points, equally spaced in azimuth (default 2).
    w0 : float, optional
        Axial speed scale [m/s] (default 0.5).
    ell : float, optional
        Axial length scale [m] (default 0.6).
    beta : float, optional
        Contraction rate [1/s] (default 0.4).
    omega_s : float, optional
        Swirl rate [rad/s] (default 0.8).
    """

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
        """The analytic velocity field.

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Positions [m].

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            Velocity [m/s].
        """
        x = np.asarray(x, dtype=float)
        e = np.exp(np.minimum(x[..., 2], 0.0) / self.ell)
        v = np.empty_like(x)
        v[..., 0] = -self.beta * e * x[..., 0] - self.omega_s * x[..., 1]
        v[..., 1] = -self.beta * e * x[..., 1] + self.omega_s * x[..., 0]
        v[..., 2] = -self.w0 * (2.0 - e)
        return v

    def release_point(self, psi):
        """Return the release points of the lines at rotor azimuth ``psi``.

        Parameters
        ----------
        psi : array_like
            Azimuth [rad] of line 0.

        Returns
        -------
        numpy.ndarray, shape (..., n_lines, 3)
            Positions [m].
        """
        psi = np.asarray(psi, dtype=float)[..., None] + 2.0 * math.pi * np.arange(self.n_lines) / self.n_lines
        return np.stack([self.radius * np.cos(psi), self.radius * np.sin(psi), np.zeros_like(psi)], axis=-1)

    def boundary(self, k):
        """Return the age-0 positions at time level ``k``: one (n_lines, 3) array [m] in a list (one family).

        Parameters
        ----------
        k : int
            Time level.
        """
        return [self.release_point(k * self.step_angle)]

    def velocity(self, k, positions, final):
        """Return the field's velocity [m/s] at every marker of ``positions`` (counts the evaluations).

        Parameters
        ----------
        k : int
            Time level (unused: the field is steady).
        positions : list of numpy.ndarray
            Marker positions [m], one array per family.
        final : bool
            Whether ``positions`` is the accepted geometry of level k (unused here).
        """
        self.n_evaluations += 1
        return [self.field(p) for p in positions]

    def exact(self, k):
        """Exact r(k, l) for l = 0..n_ages-1, shape (n_lines, n_ages, 3).

        The field is axisymmetric, so every marker's path is a rotation of the path of a marker
        released at angle 0; that path is integrated once (DOP853, rtol 1e-12) with dense output.

        Parameters
        ----------
        k : int
            Time level.

        Returns
        -------
        numpy.ndarray, shape (n_lines, n_ages, 3)
            Exact marker positions [m].
        """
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
