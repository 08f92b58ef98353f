"""Compiled Biot-Savart kernels for straight vortex segments (know nothing of rotors).

Layout: structure of arrays, float64. Points are given as three contiguous arrays ``px, py, pz``
(length n), segments as ``ax, ay, az`` (start), ``bx, by, bz`` (end), a premultiplied strength
``g = Gamma / (4 pi)`` [m^2/s] and one core parameter per segment whose meaning depends on the
core model (see :func:`core_parameter`). The velocity induced at point P by the segment A -> B of
circulation Gamma is (the straight vortex segment, e.g. Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed.)

    V = Gamma/(4 pi) (r1 x r2) / |r1 x r2|^2  r0 . (r1/|r1| - r2/|r2|),
    r1 = P - A,  r2 = P - B,  r0 = B - A = r1 - r2.

Algebraic reduction (used by every kernel here): with L1 = |r1|, L2 = |r2|, d = r1 . r2,

    r0 . (r1/L1 - r2/L2) = (L1 + L2)(L1 L2 - d) / (L1 L2),   |r1 x r2|^2 = (L1 L2 - d)(L1 L2 + d),

so the singular kernel is V = Gamma/(4 pi) (r1 x r2) (1/L1 + 1/L2) (L1 L2 - d) K with
K = 1/|r1 x r2|^2. A desingularised core multiplies the singular velocity by the ratio of the
core's swirl profile to the potential vortex's, taken at the distance h = |r1 x r2| / |r0| from
the segment's line (the usual practice in free-vortex rotor wakes; Leishman, Principles of
Helicopter Aerodynamics, 2nd ed., ch. 10, and Bhagwat & Leishman, AHS 58th Forum, 2002):

* Vatistas n = 2 (default; Vatistas, Kozel & Mih, Exp. Fluids 11, 1991; Bagai & Leishman,
  J. Aircraft 30(3), 1993): v/v_pot = h^2 / sqrt(h^4 + rc^4)  ->  K = 1/sqrt(|r1xr2|^4 + |r0|^4 rc^4)
* Scully (Vatistas n = 1):  K = 1 / (|r1xr2|^2 + |r0|^2 rc^2)
* Rankine:                  K = 1 / max(|r1xr2|^2, |r0|^2 rc^2)
* Lamb-Oseen:               K = (1 - exp(-alpha_L |r1xr2|^2 / (|r0|^2 rc^2))) / |r1xr2|^2,
  alpha_L = 1.25643 (so that rc is the radius of peak swirl).

The reduced form needs only reciprocal square roots and no division. The reciprocal square
roots are computed without the hardware divider (the bottleneck of this kernel): an exponent
bit-shift first guess ("fast inverse square root" with the double-precision magic constant
0x5FE6EB50C7B537A9, Lomont 2003) followed by one fourth-order and one third-order Householder
step, which leaves a relative error of a few ulp (tested against ``1/np.sqrt``). Every
quantity that could be 0 is offset by 1e-300, so points on a segment's end nodes or on its
line get a finite (zero) contribution; a zero core radius is floored at 1e-8 of the segment
length (see :func:`core_parameter`), which makes the singular kernel zero on the segment line
instead of 0/0. The single-precision sums (the default ``FVMSettings.precision``) go further: their
loops carry LLVM's "reciprocal-estimates" attribute, so each float32 ``1/sqrt(x)`` and division is
the CPU's estimate instruction (x86 ``rsqrtps``/``rcpps``) and one Newton step, about a third of
the instructions of the bit-shift route; an import-time probe checks that the estimate is in use
and accurate to 2e-6 (:data:`RECIPROCAL_ESTIMATES`; otherwise :func:`rsqrt_single`). On the 2-core
AVX2 development machine this took the float32 sum from 9.2e8 to 1.33e9 interactions/s.

The loops are compiled with numba (``parallel=True`` over the points, ``fastmath`` on the inner
sum: all inputs are finite, and re-association only changes round-off). On CPUs with AVX-512
LLVM is asked to prefer 512-bit vectors in the kernel body (an LLVM function attribute; a no-op
elsewhere).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numba.core import types
from numba.extending import intrinsic

try:  # llvmlite is a numba dependency
    from llvmlite import ir as _llvm_ir
except ImportError:  # pragma: no cover
    _llvm_ir = None

CORE_MODELS = ("vatistas", "scully", "rankine", "lamb-oseen")
LAMB_OSEEN_ALPHA = 1.25643  # alpha_L: exp(-alpha) (1 + 2 alpha) = 1 puts the peak swirl at rc
MIN_CORE_FRACTION = 1e-8  # floor of rc / segment length (numerical regularisation only)
_TINY = 1e-300


# --- bit casts (LLVM bitcast, vectorisable) -------------------------------------------------
def _bitcast(source, target, llvm_type, doc):
    """An intrinsic that reinterprets a ``source`` scalar as the ``target`` type of the same width
    (an LLVM bitcast to ``llvm_type()``); helper of :func:`rsqrt` and :func:`rsqrt_single`, whose
    bit casts it makes."""

    @intrinsic
    def cast(typingctx, x):
        sig = target(source)

        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], llvm_type())

        return sig, codegen

    cast.__doc__ = doc
    return cast


_f64_bits = _bitcast(types.float64, types.int64, lambda: _llvm_ir.IntType(64),
                     "Reinterpret a float64 as its int64 bit pattern; helper of :func:`rsqrt`.")
_bits_f64 = _bitcast(types.int64, types.float64, lambda: _llvm_ir.DoubleType(),
                     "Reinterpret an int64 bit pattern as a float64; helper of :func:`rsqrt`.")
_f32_bits = _bitcast(types.float32, types.int32, lambda: _llvm_ir.IntType(32),
                     "Reinterpret a float32 as its int32 bit pattern; helper of :func:`rsqrt_single`.")
_bits_f32 = _bitcast(types.int32, types.float32, lambda: _llvm_ir.FloatType(),
                     "Reinterpret an int32 bit pattern as a float32; helper of :func:`rsqrt_single`.")


def _function_attribute(attribute, doc):
    """An intrinsic that adds the LLVM function attribute ``attribute`` (a ``"key"="value"`` string)
    to the compiled function it is called in; helper of :data:`_prefer_wide_vectors_intrinsic` and
    :data:`_reciprocal_estimates_intrinsic`, which it makes."""

    @intrinsic
    def mark(typingctx):
        sig = types.none()

        def codegen(context, builder, signature, args):
            # llvmlite only whitelists enum attributes; a string attribute is valid LLVM IR.
            set.add(builder.function.attributes, attribute)
            return context.get_dummy_value()

        return sig, codegen

    mark.__doc__ = doc
    return mark


_prefer_wide_vectors_intrinsic = _function_attribute(
    '"prefer-vector-width"="512"',
    "Mark the enclosing compiled function with LLVM's \"prefer-vector-width\"=\"512\"; serves the "
    "``_sum_*`` kernels (as ``_prefer_wide_vectors`` where :data:`WIDE_VECTORS`).")
_reciprocal_estimates_intrinsic = _function_attribute(
    '"reciprocal-estimates"="vec-sqrtf:1,sqrtf:1,vec-divf:1,divf:1"',
    "Mark the enclosing compiled function with LLVM's \"reciprocal-estimates\" for float32: a "
    "fast-math ``1 / sqrt(x)`` and ``a / b`` become the CPU's estimate instruction (x86 rsqrtps and "
    "rcpps, 12 bits; AVX-512 14 bits; Arm frsqrte) and one Newton step; serves the single-precision "
    "Vatistas sums (as ``_reciprocal_estimates`` where :data:`RECIPROCAL_ESTIMATES`).")


@njit
def _noop():
    """Do nothing: stands in for ``_prefer_wide_vectors`` or ``_reciprocal_estimates`` where the
    LLVM attribute is not available; serves the ``_sum_*`` kernels.
    """
    return None


@njit(cache=True)
def _wide_vectors_probe(x):
    """x + 1 in a function marked with ``_prefer_wide_vectors_intrinsic``; helper of
    :func:`_probe_wide_vectors` (compiled once, then loaded from numba's cache)."""
    _prefer_wide_vectors_intrinsic()
    return x + 1.0


@njit(fastmath=True, cache=True)
def _reciprocal_estimates_probe(x, out_rsqrt, out_recip):
    """1/sqrt(x) and 1/x of a float32 array in a loop marked with
    ``_reciprocal_estimates_intrinsic``; helper of :func:`_probe_reciprocal_estimates` (compiled
    once, then loaded from numba's cache)."""
    for i in range(x.size):
        _reciprocal_estimates_intrinsic()
        out_rsqrt[i] = np.float32(1.0) / math.sqrt(x[i])
        out_recip[i] = np.float32(1.0) / x[i]


def _probe_wide_vectors():
    """True if a compiled function using ``_prefer_wide_vectors_intrinsic`` compiles and runs.

    Helper of the ``_sum_*`` kernels: sets :data:`WIDE_VECTORS` at import (False with an llvmlite
    that rejects the attribute).
    """
    try:
        return _wide_vectors_probe(1.0) == 2.0
    except Exception:  # pragma: no cover - depends on the llvmlite version
        return False


def _probe_reciprocal_estimates():
    """True if a compiled float32 loop marked with ``_reciprocal_estimates_intrinsic`` compiles,
    runs and gives 1/sqrt(x) and 1/x within 2e-6 (relative) over 1e-30..1e30; helper of the
    single-precision sums: sets :data:`RECIPROCAL_ESTIMATES` at import (False where the attribute
    is rejected or an estimate would be less accurate than float32 round-off allows; the sums then
    use :func:`rsqrt_single` and a true division), or where the target ignores it (every result
    correctly rounded: true square roots and divisions, slower than :func:`rsqrt_single`)."""
    x = np.geomspace(1e-30, 1e30, 4099).astype(np.float32)
    r, q = np.empty_like(x), np.empty_like(x)
    try:
        _reciprocal_estimates_probe(x, r, q)
    except Exception:  # pragma: no cover - depends on the llvmlite version
        return False
    xd = x.astype(np.float64)
    err_r = np.max(np.abs(r * np.sqrt(xd) - 1.0))
    err_q = np.max(np.abs(q * xd - 1.0))
    # an estimate and a Newton step are not correctly rounded everywhere; where every result is,
    # the target ignored the attribute (true square roots and divisions, slower than rsqrt_single)
    estimated = bool(np.any(r != (1.0 / np.sqrt(xd)).astype(np.float32)))
    return bool(err_r < 2e-6 and err_q < 2e-6 and estimated)


WIDE_VECTORS = _probe_wide_vectors()
_prefer_wide_vectors = _prefer_wide_vectors_intrinsic if WIDE_VECTORS else _noop
RECIPROCAL_ESTIMATES = _probe_reciprocal_estimates()
_reciprocal_estimates = _reciprocal_estimates_intrinsic if RECIPROCAL_ESTIMATES else _noop

_RSQRT_MAGIC = np.int64(0x5FE6EB50C7B537A9)


@njit(inline="always", fastmath=True)
def rsqrt(x):
    """1/sqrt(x) for x > 0 in double precision without a hardware square root or division.

    Serves every Biot-Savart kernel here (see the module docstring): bit-shift first guess with the
    magic constant 0x5FE6EB50C7B537A9 (Lomont 2003), then one 4th-order and one 3rd-order Householder
    step, a relative error of a few ulp.

    Parameters
    ----------
    x : float
        Positive, finite argument.

    Returns
    -------
    float
        1/sqrt(x).
    """
    y = _bits_f64(_RSQRT_MAGIC - (_f64_bits(x) >> 1))  # relative error < 3.5e-2
    e = 1.0 - x * y * y
    y = y + y * (e * (0.5 + e * (0.375 + e * 0.3125)))  # 4th order: error ~ 0.27 e^4 < 4e-7
    e = 1.0 - x * y * y
    y = y + y * (e * (0.5 + e * 0.375))  # 3rd order: round-off level
    return y


_RSQRT_MAGIC32 = np.int32(0x5F375A86)
_F32_ONE = np.float32(1.0)
_F32_HALF = np.float32(0.5)
_F32_3_8 = np.float32(0.375)
_F32_ZERO = np.float32(0.0)
_TINY32 = np.float32(1e-37)


@njit(inline="always", fastmath=True)
def rsqrt_single(x):
    """1/sqrt(x) for a float32 x > 0 without a hardware square root or division: the single-precision
    magic constant 0x5F375A86 (Lomont 2003), one 3rd-order Householder step and one Newton step
    (relative error below 1e-7, float32 round-off). Serves the single-precision Vatistas sums.

    Parameters
    ----------
    x : numpy.float32
        Positive, finite argument.

    Returns
    -------
    numpy.float32
        1/sqrt(x).
    """
    y = _bits_f32(_RSQRT_MAGIC32 - (_f32_bits(x) >> np.int32(1)))  # relative error < 3.5e-2
    e = _F32_ONE - x * y * y
    y = y + y * (e * (_F32_HALF + e * _F32_3_8))  # 3rd order: error ~ (5/16) e^3 < 1.4e-5
    e = _F32_ONE - x * y * y
    return y + y * (e * _F32_HALF)  # Newton: round-off level


@njit(inline="always", fastmath=True)
def rsqrt_estimated(x):
    """The float32 1/sqrt(x) of a positive, finite float32 ``x``, written as a fast-math division:
    inside a function marked with :data:`_reciprocal_estimates_intrinsic` LLVM makes it the CPU's
    reciprocal-square-root estimate and one Newton step (relative error below 2e-6, checked at
    import by :func:`_probe_reciprocal_estimates`). Serves the single-precision Vatistas sums where
    :data:`RECIPROCAL_ESTIMATES` (in place of :func:`rsqrt_single`).

    Returns
    -------
    numpy.float32
        The estimated reciprocal square root of ``x``.
    """
    return _F32_ONE / math.sqrt(x)


_rsqrt32 = rsqrt_estimated if RECIPROCAL_ESTIMATES else rsqrt_single


@njit(inline="always", fastmath=True)
def _vatistas_single_term(x, y, z, ax, ay, az, bx, by, bz, g, p):
    """One segment's velocity at (x, y, z) in float32: :func:`_segment_geometry` and
    :func:`_core_vatistas` with float32 constants (helper of the single-precision Vatistas sums).
    Returns (u, v, w)."""
    r1x = x - ax
    r1y = y - ay
    r1z = z - az
    r2x = x - bx
    r2y = y - by
    r2z = z - bz
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    s1 = r1x * r1x + r1y * r1y + r1z * r1z + _TINY32
    s2 = r2x * r2x + r2y * r2y + r2z * r2z + _TINY32
    i1 = _rsqrt32(s1)
    i2 = _rsqrt32(s2)
    d = r1x * r2x + r1y * r2y + r1z * r2z
    l1l2 = s1 * i1 * s2 * i2
    omc = c2 / (l1l2 + d) if d > _F32_ZERO else l1l2 - d
    f = g * (i1 + i2) * omc * _rsqrt32(c2 * c2 + p + _TINY32)
    return f * cx, f * cy, f * cz


@njit(inline="always", fastmath=True)
def _vatistas_single_point(x, y, z, ax, ay, az, bx, by, bz, g, p):
    """The float32 velocity sum at one point over every segment (:func:`_vatistas_single_term`);
    helper of :func:`_sum_vatistas_single` and :func:`_sum_vatistas_single_serial`. Returns
    (u, v, w)."""
    su = _F32_ZERO
    sv = _F32_ZERO
    sw = _F32_ZERO
    for j in range(ax.size):
        u, v, w = _vatistas_single_term(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j], g[j], p[j])
        su += u
        sv += v
        sw += w
    return su, sv, sw


@njit(parallel=True, fastmath=True, error_model="numpy", cache=True)
def _sum_vatistas_single(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """:func:`_sum_vatistas` in single precision (float32 inputs and sums, lengths scaled to order
    one by the caller, ``CPUBackend.induced_velocity_soa``), parallel over the points; serves
    ``FVMSettings(precision="single")``: twice the SIMD lanes of the float64 kernel and a shorter
    reciprocal square root. Writes into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray of float32, shape (n,)
        Target points (scaled).
    ax, ay, az, bx, by, bz : numpy.ndarray of float32, shape (m,)
        Segment start and end points (scaled).
    g : numpy.ndarray of float32, shape (m,)
        Gamma / (4 pi) (scaled).
    p : numpy.ndarray of float32, shape (m,)
        Core parameter of :func:`core_parameter` (scaled).
    ux, uy, uz : numpy.ndarray of float32, shape (n,)
        Output: induced velocity (scaled).
    """
    for i in prange(px.size):
        _prefer_wide_vectors()
        _reciprocal_estimates()
        ux[i], uy[i], uz[i] = _vatistas_single_point(px[i], py[i], pz[i], ax, ay, az, bx, by, bz, g, p)


@njit(fastmath=True, error_model="numpy", cache=True)
def _sum_vatistas_single_serial(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """:func:`_sum_vatistas_single` on one thread (small sums, ``PARALLEL_THRESHOLD``); serves
    ``CPUBackend.induced_velocity_soa``.

    Parameters
    ----------
    px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz : numpy.ndarray of float32
        As :func:`_sum_vatistas_single`.
    """
    for i in range(px.size):
        _reciprocal_estimates()
        ux[i], uy[i], uz[i] = _vatistas_single_point(px[i], py[i], pz[i], ax, ay, az, bx, by, bz, g, p)


@njit(inline="always", fastmath=True)
def _one_minus_cos(l1l2, d, c2):
    """L1 L2 - r1.r2 without cancellation (helper of the Biot-Savart sum kernels): where the angle
    between r1 and r2 is small (d > 0; a point near a segment's extension line, or far from a short
    segment) the difference loses its digits, and the identity (L1 L2 - d)(L1 L2 + d) = |r1 x r2|^2
    gives it as c2 / (L1 L2 + d) instead."""
    if d > 0.0:
        return c2 / (l1l2 + d)
    return l1l2 - d


@njit(inline="always", fastmath=True)
def _segment_geometry(x, y, z, ax, ay, az, bx, by, bz):
    """The straight-segment law's geometry at point (x, y, z) for the segment A -> B (helper of every
    Biot-Savart kernel here; module docstring): r1 x r2 = (cx, cy, cz), c2 = |r1 x r2|^2,
    w = 1/L1 + 1/L2 and omc = L1 L2 - r1.r2 (by :func:`_one_minus_cos`), where r1 = P - A,
    r2 = P - B, L1 = |r1|, L2 = |r2|. The kernels form w * omc * K(c2, p) (Gamma/4pi times it for a
    sum)."""
    r1x = x - ax
    r1y = y - ay
    r1z = z - az
    r2x = x - bx
    r2y = y - by
    r2z = z - bz
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    s1 = r1x * r1x + r1y * r1y + r1z * r1z + _TINY
    s2 = r2x * r2x + r2y * r2y + r2z * r2z + _TINY
    i1 = rsqrt(s1)
    i2 = rsqrt(s2)
    d = r1x * r2x + r1y * r2y + r1z * r2z
    return cx, cy, cz, c2, i1 + i2, _one_minus_cos(s1 * i1 * s2 * i2, d, c2)


# --- core factors: K as a function of c2 = |r1 x r2|^2 and the per-segment parameter p ------
@njit(inline="always", fastmath=True)
def _core_vatistas(c2, p):
    """Core factor K of the Vatistas n = 2 core from c2 = |r1 x r2|^2 and the per-segment parameter p
    of :func:`core_parameter` (formula in the module docstring); helper of ``_sum_vatistas``,
    ``_sum_vatistas_serial`` and :func:`pair_influence`.
    """
    return rsqrt(c2 * c2 + p + _TINY)


@njit(inline="always", fastmath=True)
def _core_scully(c2, p):
    """Core factor K of the Scully (Vatistas n = 1) core from c2 = |r1 x r2|^2 and the per-segment parameter p
    of :func:`core_parameter` (formula in the module docstring); helper of ``_sum_scully``,
    ``_sum_scully_serial`` and :func:`pair_influence`.
    """
    q = rsqrt(c2 + p + _TINY)
    return q * q


@njit(inline="always", fastmath=True)
def _core_rankine(c2, p):
    """Core factor K of the Rankine core from c2 = |r1 x r2|^2 and the per-segment parameter p
    of :func:`core_parameter` (formula in the module docstring); helper of ``_sum_rankine``,
    ``_sum_rankine_serial`` and :func:`pair_influence`.
    """
    q = rsqrt(max(c2, p) + _TINY)
    return q * q


@njit(inline="always", fastmath=True)
def _core_lamb_oseen(c2, p):
    # p = alpha_L / (|r0|^2 rc^2)
    """Core factor K of the Lamb-Oseen core from c2 = |r1 x r2|^2 and the per-segment parameter p
    of :func:`core_parameter` (formula in the module docstring); helper of ``_sum_lamb_oseen``,
    ``_sum_lamb_oseen_serial`` and :func:`pair_influence`.
    """
    q = rsqrt(c2 + _TINY)
    return -math.expm1(-p * c2) * q * q


def core_parameter(model: str, seg_length_sq: np.ndarray, core_radius: np.ndarray) -> np.ndarray:
    """Per-segment parameter p of the core factor K (see the module docstring).

    Plain Python (not compiled); serves the ``_sum_*`` kernels and :func:`pair_influence`, which take p.

    Parameters
    ----------
    model : str
        Core model, one of :data:`CORE_MODELS`.
    seg_length_sq : numpy.ndarray
        Squared segment length |B - A|^2 [m^2].
    core_radius : numpy.ndarray
        Core radius rc [m] (broadcast against ``seg_length_sq``); floored at ``MIN_CORE_FRACTION``
        of the segment length.

    Returns
    -------
    numpy.ndarray
        p: (|r0|^2 rc^2)^2 [m^8] for Vatistas, |r0|^2 rc^2 [m^4] for Scully and Rankine,
        alpha_L / (|r0|^2 rc^2) [1/m^4] for Lamb-Oseen.

    Raises
    ------
    ValueError
        For a model not in :data:`CORE_MODELS`.
    """
    l2 = np.asarray(seg_length_sq, dtype=np.float64)
    rc = np.maximum(np.asarray(core_radius, dtype=np.float64), MIN_CORE_FRACTION * np.sqrt(l2))
    rc2 = rc * rc
    if model == "vatistas":
        return (l2 * rc2) ** 2
    if model in ("scully", "rankine"):
        return l2 * rc2
    if model == "lamb-oseen":
        return LAMB_OSEEN_ALPHA / (l2 * rc2 + _TINY)
    raise ValueError(f"core model {model!r}: expected one of {CORE_MODELS}")


@njit(parallel=True, fastmath=True, error_model="numpy", cache=True)
def _sum_vatistas(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Vatistas n = 2 core, parallel over the points (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_vatistas``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in prange(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_vatistas(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(fastmath=True, error_model="numpy", cache=True)
def _sum_vatistas_serial(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Vatistas n = 2 core, one thread (small sums) (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SERIAL_SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_vatistas``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in range(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_vatistas(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(parallel=True, fastmath=True, error_model="numpy", cache=True)
def _sum_scully(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Scully core, parallel over the points (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_scully``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in prange(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_scully(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(fastmath=True, error_model="numpy", cache=True)
def _sum_scully_serial(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Scully core, one thread (small sums) (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SERIAL_SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_scully``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in range(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_scully(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(parallel=True, fastmath=True, error_model="numpy", cache=True)
def _sum_rankine(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Rankine core, parallel over the points (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_rankine``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in prange(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_rankine(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(fastmath=True, error_model="numpy", cache=True)
def _sum_rankine_serial(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Rankine core, one thread (small sums) (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SERIAL_SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_rankine``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in range(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_rankine(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(parallel=True, fastmath=True, error_model="numpy", cache=True)
def _sum_lamb_oseen(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Lamb-Oseen core, parallel over the points (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_lamb_oseen``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in prange(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_lamb_oseen(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(fastmath=True, error_model="numpy", cache=True)
def _sum_lamb_oseen_serial(px, py, pz, ax, ay, az, bx, by, bz, g, p, ux, uy, uz):
    """Velocity sum at n points from m segments, Lamb-Oseen core, one thread (small sums) (see the module docstring).

    Serves ``CPUBackend.velocity`` of :mod:`coaxrotor.fvm.backend` (through ``SERIAL_SUM_KERNELS``): the
    reduced straight-segment law (Katz & Plotkin) with the core factor of ``_core_lamb_oseen``. Writes
    into ``ux, uy, uz``.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    g : numpy.ndarray, shape (m,)
        Gamma / (4 pi) [m^2/s].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    ux, uy, uz : numpy.ndarray, shape (n,)
        Output: induced velocity [m/s].
    """
    n = px.size
    m = ax.size
    for i in range(n):
        _prefer_wide_vectors()
        x = px[i]
        y = py[i]
        z = pz[i]
        su = 0.0
        sv = 0.0
        sw = 0.0
        for j in range(m):
            cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j])
            f = g[j] * w * omc * _core_lamb_oseen(c2, p[j])
            su += f * cx
            sv += f * cy
            sw += f * cz
        ux[i] = su
        uy[i] = sv
        uz[i] = sw


@njit(inline="always", fastmath=True)
def _core_by_code(code, c2, p):
    """Core factor K of the model with index ``code`` in :data:`CORE_MODELS`; helper of
    :func:`pair_influence`.
    """
    if code == 0:
        return _core_vatistas(c2, p)
    if code == 1:
        return _core_scully(c2, p)
    if code == 2:
        return _core_rankine(c2, p)
    return _core_lamb_oseen(c2, p)


@njit(inline="always", fastmath=True)
def _unit_segment_velocity(code, x, y, z, ax, ay, az, bx, by, bz, p):
    """Velocity at (x, y, z) of the segment A -> B with Gamma/(4 pi) = 1 and core parameter ``p``
    of the model ``code``; helper of :func:`pair_influence` and :func:`pair_influence_along`."""
    cx, cy, cz, c2, w, omc = _segment_geometry(x, y, z, ax, ay, az, bx, by, bz)
    f = w * omc * _core_by_code(code, c2, p)
    return f * cx, f * cy, f * cz


@njit(fastmath=True, error_model="numpy", cache=True)
def pair_influence(code, px, py, pz, ax, ay, az, bx, by, bz, p, out):
    """Velocity at each point of each segment with Gamma/(4 pi) = 1 (no summation).

    Serves ``CPUBackend.influence`` of :mod:`coaxrotor.fvm.backend` (the blade influence matrices):
    the reduced straight-segment law of the module docstring (Katz & Plotkin). For small matrices
    (hundreds of points and segments), so the branch on the model is acceptable; serial, because a
    parallel region's start-up costs more than such a small loop.

    Parameters
    ----------
    code : int
        Index of the core model in :data:`CORE_MODELS`.
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    p : numpy.ndarray, shape (m,)
        Core parameter of :func:`core_parameter`.
    out : numpy.ndarray, shape (n, m, 3)
        Output: ``out[i, j, :]`` is the velocity at point i of segment j [1/m] (times
        Gamma/(4 pi) [m^2/s] gives m/s).
    """
    for i in range(px.size):
        for j in range(ax.size):
            out[i, j, 0], out[i, j, 1], out[i, j, 2] = _unit_segment_velocity(
                code, px[i], py[i], pz[i], ax[j], ay[j], az[j], bx[j], by[j], bz[j], p[j])


@njit(parallel=True, fastmath=True, error_model="numpy", cache=True)
def pair_influence_along(code, px, py, pz, dx, dy, dz, ax, ay, az, bx, by, bz, p, out):
    """:func:`pair_influence` projected on one unit direction per point: ``out[i, j]`` is the
    velocity component along (dx[i], dy[i], dz[i]) at point i of segment j with Gamma/(4 pi) = 1
    [1/m]. Serves ``CPUBackend.influence`` with ``directions`` (the blade solve's normal,
    tangential and axial influence rows, without the (n, m, 3) array). Parallel over the points:
    a coaxial blade solve's rows hold about 1e5 pairs (a quick two-point trim sweep of Harrington
    rotor 1 coaxial took 2.39-2.44 s against 2.68-2.71 s serial; one thread where numba is set
    to one).

    Parameters
    ----------
    code, px, py, pz, ax, ay, az, bx, by, bz, p
        As in :func:`pair_influence`.
    dx, dy, dz : numpy.ndarray, shape (n,)
        The unit direction of each point's component.
    out : numpy.ndarray, shape (n, m)
        Output [1/m].
    """
    for i in prange(px.size):
        for j in range(ax.size):
            vx, vy, vz = _unit_segment_velocity(code, px[i], py[i], pz[i], ax[j], ay[j], az[j], bx[j], by[j], bz[j], p[j])
            out[i, j] = vx * dx[i] + vy * dy[i] + vz * dz[i]


SUM_KERNELS = {
    "vatistas": _sum_vatistas,
    "scully": _sum_scully,
    "rankine": _sum_rankine,
    "lamb-oseen": _sum_lamb_oseen,
}
#: single-precision sums (``FVMSettings(precision="single")``): the Vatistas core only, the
#: default; the other cores run in double precision whatever the setting
SINGLE_SUM_KERNELS = {"vatistas": (_sum_vatistas_single, _sum_vatistas_single_serial)}
SERIAL_SUM_KERNELS = {
    "vatistas": _sum_vatistas_serial,
    "scully": _sum_scully_serial,
    "rankine": _sum_rankine_serial,
    "lamb-oseen": _sum_lamb_oseen_serial,
}
#: below this many segment-point interactions one thread is used: starting a parallel region (and
#: waiting for its slowest thread on a shared machine) costs more than such a sum. Measured on the
#: 2-core development machine (benchmarks/bench_fvm.py's biot_savart_rate, median of 21 sums,
#: serial against parallel): 1.75x faster in parallel at 200 x 200 = 40,000 interactions, 1.96-1.99x
#: from 300 x 300 up; the quick coaxial hover trim took 3.75 s instead of 5.87 s with the former
#: threshold of 2,000,000, with bit-identical CT and CP (each point's sum runs on one thread)
PARALLEL_THRESHOLD = 40_000


@njit(fastmath=False, cache=True)
def reference_velocity(px, py, pz, ax, ay, az, bx, by, bz, gamma, rc, model_code):
    """Textbook (unreduced) straight-segment formula with the same core models, serial, IEEE arithmetic.

    Used by the tests to check the reduced kernels (the law and the core models of the module
    docstring: Katz & Plotkin; Leishman ch. 10). Pairs with a zero length, end-node distance or
    distance from the line contribute nothing.

    Parameters
    ----------
    px, py, pz : numpy.ndarray, shape (n,)
        Target points [m].
    ax, ay, az : numpy.ndarray, shape (m,)
        Segment start points A [m].
    bx, by, bz : numpy.ndarray, shape (m,)
        Segment end points B [m].
    gamma : numpy.ndarray, shape (m,)
        Circulation Gamma [m^2/s] (not Gamma/(4 pi)).
    rc : numpy.ndarray, shape (m,)
        Core radius [m] (floored at ``MIN_CORE_FRACTION`` of the segment length).
    model_code : int
        Index of the core model in :data:`CORE_MODELS`.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Induced velocity [m/s] (in the units of gamma / length).
    """
    n = px.size
    out = np.zeros((n, 3))
    for i in range(n):
        for j in range(ax.size):
            r1 = np.array([px[i] - ax[j], py[i] - ay[j], pz[i] - az[j]])
            r2 = np.array([px[i] - bx[j], py[i] - by[j], pz[i] - bz[j]])
            r0 = r1 - r2
            c = np.cross(r1, r2)
            c2 = np.dot(c, c)
            l1 = np.sqrt(np.dot(r1, r1))
            l2 = np.sqrt(np.dot(r2, r2))
            l0 = np.sqrt(np.dot(r0, r0))
            if l1 == 0.0 or l2 == 0.0 or l0 == 0.0:
                continue
            h = np.sqrt(c2) / l0
            if h == 0.0:
                continue
            r = max(rc[j], MIN_CORE_FRACTION * l0)
            if model_code == 0:
                ratio = h * h / np.sqrt(h**4 + r**4)
            elif model_code == 1:
                ratio = h * h / (h * h + r * r)
            elif model_code == 2:
                ratio = min(h * h / (r * r), 1.0)
            else:
                ratio = 1.0 - np.exp(-LAMB_OSEEN_ALPHA * h * h / (r * r))
            proj = np.dot(r0, r1 / l1 - r2 / l2)
            out[i] += gamma[j] / (4.0 * np.pi) * c / c2 * proj * ratio
    return out


@njit(cache=True)
def lumped_trailer_strengths(gamma, width, band_lo, band_hi, band_tip, panel_band, fl_below, fl_above, fl_sign,
                             fresh, lumped):
    """The lumped trailed filaments' newest strengths and the lumped circulation per panel, from
    the bound circulation; serves ``lifting_line._decambering`` (every circulation iteration of
    the blade solve) on the arrays of ``topology.WakeTopology.band_maps``.

    Parameters
    ----------
    gamma, width : numpy.ndarray
        Bound circulation [m^2/s] and span width [m] of every panel (global panel order).
    band_lo, band_hi, band_tip : numpy.ndarray
        Per band (all blades' bands in turn): first and one-past-last panel, and whether it is a
        blade's outermost band. A band's circulation is the width-weighted mean over its panels,
        the tip band's the peak (the value of largest magnitude, the first of equals).
    panel_band : numpy.ndarray
        The band of every panel (-1: inboard of the first band edge, no lumped circulation).
    fl_below, fl_above, fl_sign : numpy.ndarray
        Per filament: the bands inboard and outboard of its edge (-1: none) and the rotation sense.
    fresh, lumped : numpy.ndarray
        Written: per filament sign * (band below - band above) [m^2/s]; per panel its band's
        circulation [m^2/s].
    """
    bands = np.empty(band_lo.size)
    for b in range(band_lo.size):
        lo = band_lo[b]
        hi = band_hi[b]
        if band_tip[b]:
            best = gamma[lo]
            for i in range(lo + 1, hi):
                if abs(gamma[i]) > abs(best):
                    best = gamma[i]
            bands[b] = best
        else:
            num = 0.0
            den = 0.0
            for i in range(lo, hi):
                num += gamma[i] * width[i]
                den += width[i]
            bands[b] = num / den
    for p in range(panel_band.size):
        lumped[p] = bands[panel_band[p]] if panel_band[p] >= 0 else 0.0
    for i in range(fl_sign.size):
        below = bands[fl_below[i]] if fl_below[i] >= 0 else 0.0
        above = bands[fl_above[i]] if fl_above[i] >= 0 else 0.0
        fresh[i] = fl_sign[i] * (below - above)

