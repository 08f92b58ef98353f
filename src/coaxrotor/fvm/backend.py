"""Biot-Savart backends: one small interface, a compiled CPU implementation.

The free-vortex wake spends nearly all of its time in the Biot-Savart sum over straight vortex
segments. Everything else talks to it through :class:`BiotSavartBackend`, so another
implementation (for instance a CuPy or ``numba.cuda`` kernel on a GPU) only needs these two
methods and a registration in :data:`BACKENDS`:

``induced_velocity(points, seg_start, seg_end, gamma, core_radius, core_model)``
    velocity (n, 3) [m/s] induced at points (n, 3) [m] by segments start -> end ((m, 3) each) of
    circulation gamma (m,) [m^2/s] with core radii (m,) [m];
``influence(points, seg_start, seg_end, core_radius, core_model)``
    the velocities (n, m, 3) of each segment with unit circulation (no sum), for the small
    blade influence matrices.

Both also accept structure-of-arrays inputs through :meth:`CPUBackend.induced_velocity_soa`
(points and segment ends as (3, n) arrays), which the solver uses to avoid transposes.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from .._validation import InputError
from . import kernels
from .cores import check_core_model


class BiotSavartBackend(Protocol):
    """The interface of a Biot-Savart backend (module docstring): a ``name`` and the two methods below.

    Attributes
    ----------
    name : str
        The registry key in :data:`BACKENDS`.
    """

    name: str

    def induced_velocity(self, points, seg_start, seg_end, gamma, core_radius, core_model="vatistas"):
        """Velocity induced at ``points`` by straight vortex segments (Biot-Savart with a viscous core).

        Parameters
        ----------
        points : array_like, shape (n, 3)
            Target points [m].
        seg_start : array_like, shape (m, 3)
            Segment start points [m].
        seg_end : array_like, shape (m, 3)
            Segment end points [m]; the circulation is oriented start -> end.
        gamma : array_like, shape (m,) or scalar
            Segment circulation Gamma [m^2/s].
        core_radius : array_like, shape (m,) or scalar
            Viscous core radius rc [m].
        core_model : str, optional
            Core model (default ``"vatistas"``; see :mod:`coaxrotor.fvm.cores`).

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            Induced velocity [m/s] (the sum over the segments).
        """
        ...

    def influence(self, points, seg_start, seg_end, core_radius, core_model="vatistas", directions=None):
        """Velocity of each segment with unit circulation at each point (no sum): the blade influence matrices.

        Parameters
        ----------
        points : array_like, shape (n, 3)
            Target points [m].
        seg_start : array_like, shape (m, 3)
            Segment start points [m].
        seg_end : array_like, shape (m, 3)
            Segment end points [m].
        core_radius : array_like, shape (m,) or scalar
            Viscous core radius rc [m].
        core_model : str, optional
            Core model (default ``"vatistas"``).
        directions : array_like, shape (n, 3), optional
            A unit vector per point: return only the velocity components along them.

        Returns
        -------
        numpy.ndarray, shape (n, m, 3), or (n, m) with ``directions``
            Velocity per unit circulation [1/m] (times Gamma [m^2/s] gives m/s).
        """
        ...


def _as_points(name, value):
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(name, arr.shape, "an (n, 3) array of positions [m]")
    return arr


def _degenerate(seg_start, seg_end, l2, points):
    """Segments shorter than 1e-9 of the coordinates involved (their own ends' and the target
    points', (3, m) and (3, n) arrays), or of zero length, induce nothing: their length is lost in
    the round-off of the cross product and of L1 L2 - r1.r2, and the kernel would return round-off
    amplified by the singular factor (a 1e-58 m segment near the origin seen from 1 m away gave
    70 m/s)."""
    scale = np.maximum(np.max(np.abs(seg_start), axis=0), np.max(np.abs(seg_end), axis=0))
    if points.size:
        scale = np.maximum(scale, np.max(np.abs(points)))
    return l2 <= (1e-9 * scale) ** 2 + 1e-300


def _scaled_single(values: np.ndarray, scale: float) -> np.ndarray:
    """``values / scale`` as a C-contiguous float32 array (rows of a (3, n) array stay rows); helper of
    :meth:`CPUBackend.induced_velocity_soa` in single precision."""
    return np.ascontiguousarray(values * (1.0 / scale), dtype=np.float32)


class CPUBackend:
    """Numba kernels (:mod:`coaxrotor.fvm.kernels`), parallel over target points."""

    name = "cpu"

    def induced_velocity(self, points, seg_start, seg_end, gamma, core_radius, core_model="vatistas"):
        """Velocity induced at ``points`` by straight vortex segments (Biot-Savart with a viscous core).

        Parameters
        ----------
        points : array_like, shape (n, 3)
            Target points [m].
        seg_start : array_like, shape (m, 3)
            Segment start points [m].
        seg_end : array_like, shape (m, 3)
            Segment end points [m]; the circulation is oriented start -> end.
        gamma : array_like, shape (m,) or scalar
            Segment circulation Gamma [m^2/s].
        core_radius : array_like, shape (m,) or scalar
            Viscous core radius rc [m].
        core_model : str, optional
            Core model (default ``"vatistas"``; see :mod:`coaxrotor.fvm.cores`).

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            Induced velocity [m/s] (the sum over the segments).
        """
        p = _as_points("points", points)
        a = _as_points("seg_start", seg_start)
        b = _as_points("seg_end", seg_end)
        if a.shape != b.shape:
            raise InputError("seg_end", b.shape, f"the shape of seg_start {a.shape}")
        g = np.broadcast_to(np.asarray(gamma, dtype=np.float64), (a.shape[0],))
        rc = np.broadcast_to(np.asarray(core_radius, dtype=np.float64), (a.shape[0],))
        u = self.induced_velocity_soa(
            np.ascontiguousarray(p.T), np.ascontiguousarray(a.T), np.ascontiguousarray(b.T), g, rc, core_model
        )
        return np.ascontiguousarray(u.T)

    def induced_velocity_soa(self, points, seg_start, seg_end, gamma, core_radius, core_model="vatistas", out=None,
                             precision="double"):
        """:meth:`induced_velocity` on structure-of-arrays inputs (no transposes), optionally in place.

        With ``precision="single"`` and the Vatistas core the sum runs in float32
        (``kernels.SINGLE_SUM_KERNELS``) on lengths scaled by the largest coordinate, so that the
        core parameter (a length^8) stays far from float32's range limits; the result is returned
        in float64. Other cores run in double precision.

        Parameters
        ----------
        points : numpy.ndarray, shape (3, n)
            Target points [m], C-contiguous.
        seg_start : numpy.ndarray, shape (3, m)
            Segment start points [m].
        seg_end : numpy.ndarray, shape (3, m)
            Segment end points [m].
        gamma : numpy.ndarray, shape (m,)
            Segment circulation [m^2/s].
        core_radius : numpy.ndarray, shape (m,)
            Viscous core radius [m].
        core_model : str, optional
            Core model (default ``"vatistas"``).
        out : numpy.ndarray, shape (3, n), optional
            Array to write the result into (allocated when None).
        precision : {"double", "single"}, optional
            Arithmetic of the sum (default "double"; ``FVMSettings.precision``).

        Returns
        -------
        numpy.ndarray, shape (3, n)
            Induced velocity [m/s] (``out`` where given).
        """
        check_core_model(core_model)
        n = points.shape[1]
        if out is None:
            out = np.empty((3, n))
        if n == 0:
            return out
        if seg_start.shape[1] == 0:
            out[:] = 0.0
            return out
        l2 = np.sum((seg_end - seg_start) ** 2, axis=0)
        p = kernels.core_parameter(core_model, l2, core_radius)
        g = np.asarray(gamma, dtype=np.float64) / (4.0 * math.pi)
        g = np.ascontiguousarray(np.where(_degenerate(seg_start, seg_end, l2, points), 0.0, g))
        parallel = n * seg_start.shape[1] >= kernels.PARALLEL_THRESHOLD
        if precision == "single" and core_model in kernels.SINGLE_SUM_KERNELS:
            # lengths in units of L (the largest coordinate): velocity = Gamma/L x (scaled kernel)
            scale = max(float(np.max(np.abs(points))), float(np.max(np.abs(seg_start))),
                        float(np.max(np.abs(seg_end))), 1e-30)
            u32 = np.empty((3, n), dtype=np.float32)
            kernel = kernels.SINGLE_SUM_KERNELS[core_model][0 if parallel else 1]
            kernel(
                *_scaled_single(points, scale), *_scaled_single(seg_start, scale), *_scaled_single(seg_end, scale),
                _scaled_single(g, scale), _scaled_single(p, scale ** 8), u32[0], u32[1], u32[2],
            )  # fmt: skip
            out[:] = u32
            return out
        table = kernels.SUM_KERNELS if parallel else kernels.SERIAL_SUM_KERNELS
        table[core_model](
            points[0], points[1], points[2],
            seg_start[0], seg_start[1], seg_start[2],
            seg_end[0], seg_end[1], seg_end[2],
            g, p, out[0], out[1], out[2],
        )  # fmt: skip
        return out

    def influence(self, points, seg_start, seg_end, core_radius, core_model="vatistas", directions=None):
        """Velocity of each segment with unit circulation at each point (no sum): the blade influence matrices.

        Parameters
        ----------
        points : array_like, shape (n, 3)
            Target points [m].
        seg_start : array_like, shape (m, 3)
            Segment start points [m].
        seg_end : array_like, shape (m, 3)
            Segment end points [m].
        core_radius : array_like, shape (m,) or scalar
            Viscous core radius rc [m].
        core_model : str, optional
            Core model (default ``"vatistas"``).
        directions : array_like, shape (n, 3), optional
            A unit vector per point: return only the velocity components along them.

        Returns
        -------
        numpy.ndarray, shape (n, m, 3), or (n, m) with ``directions``
            Velocity per unit circulation [1/m] (times Gamma [m^2/s] gives m/s).
        """
        check_core_model(core_model)
        p = np.ascontiguousarray(_as_points("points", points).T)
        a = np.ascontiguousarray(_as_points("seg_start", seg_start).T)
        b = np.ascontiguousarray(_as_points("seg_end", seg_end).T)
        m = a.shape[1]
        along = directions is not None
        if along:
            d = np.ascontiguousarray(_as_points("directions", directions).T)
            if d.shape != p.shape:
                raise InputError("directions", d.T.shape, f"one per point, {p.T.shape}")
        out = np.zeros((p.shape[1], m) if along else (p.shape[1], m, 3))
        if m == 0 or p.shape[1] == 0:
            return out
        rc = np.broadcast_to(np.asarray(core_radius, dtype=np.float64), (m,))
        l2 = np.sum((b - a) ** 2, axis=0)
        par = kernels.core_parameter(core_model, l2, rc)
        code = kernels.CORE_MODELS.index(core_model)
        if along:
            kernels.pair_influence_along(code, p[0], p[1], p[2], d[0], d[1], d[2], a[0], a[1], a[2], b[0], b[1], b[2],
                                         par, out)  # fmt: skip
        else:
            kernels.pair_influence(code, p[0], p[1], p[2], a[0], a[1], a[2], b[0], b[1], b[2], par, out)
        out *= 1.0 / (4.0 * math.pi)
        degenerate = _degenerate(a, b, l2, p)
        if degenerate.any():
            out[:, degenerate] = 0.0
        return out


BACKENDS = {"cpu": CPUBackend}


def get_backend(name: str = "cpu") -> BiotSavartBackend:
    """Return a new backend by name.

    Parameters
    ----------
    name : str, optional
        A key of :data:`BACKENDS` (``"cpu"``, the default; no GPU backend is shipped).

    Returns
    -------
    BiotSavartBackend
    """
    if name not in BACKENDS:
        raise InputError("backend", name, "one of " + ", ".join(repr(k) for k in BACKENDS))
    return BACKENDS[name]()
