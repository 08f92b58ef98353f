"""Biot-Savart kernels, core models and the filament self-induction against analytic results."""

import math

import numpy as np
import pytest

from coaxrotor._validation import InputError
from coaxrotor.fvm import kernels
from coaxrotor.fvm.backend import CPUBackend, get_backend
from coaxrotor.fvm.canonical import (
    helical_wake,
    straight_segment_velocity,
    vortex_cylinder_disk_velocity,
    vortex_ring_polygon,
)
from coaxrotor.fvm.cores import RING_SPEED_CONSTANT, core_radius, ring_speed, swirl_ratio
from coaxrotor.fvm.filaments import curvature_self_induction

BACKEND = CPUBackend()


def _elementwise(fn):
    """A compiled loop applying the compiled scalar function ``fn`` to every element of an array."""
    from numba import njit

    @njit
    def many(v):
        out = np.empty_like(v)
        for i in range(v.size):
            out[i] = fn(v[i])
        return out

    return many


def test_rsqrt_matches_numpy_over_the_double_range():
    x = np.logspace(-300, 300, 20001)
    rel = np.abs(_elementwise(kernels.rsqrt)(x) * np.sqrt(x) - 1.0)
    assert rel.max() < 1e-15


def test_straight_segment_matches_closed_form():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a, b = rng.normal(size=3), rng.normal(size=3)
        p = rng.normal(size=3) * 2.0
        gamma = rng.uniform(-3, 3)
        exact = straight_segment_velocity(p, a, b, gamma)
        # a core far smaller than the distance: the regularised kernel is the potential one
        got = BACKEND.induced_velocity(p[None], a[None], b[None], gamma, 1e-9)[0]
        assert np.allclose(got, exact, rtol=1e-11, atol=1e-14)


@pytest.mark.parametrize("model", kernels.CORE_MODELS)
def test_reduced_kernel_equals_textbook_formula(model):
    rng = np.random.default_rng(7)
    n, m = 300, 400
    pts = rng.normal(size=(n, 3))
    a = rng.normal(size=(m, 3))
    b = a + 0.3 * rng.normal(size=(m, 3))
    g = rng.uniform(-2, 2, m)
    rc = rng.uniform(0.01, 0.3, m)
    got = BACKEND.induced_velocity(pts, a, b, g, rc, model)
    ref = kernels.reference_velocity(*pts.T.copy(), *a.T.copy(), *b.T.copy(), g, rc, kernels.CORE_MODELS.index(model))
    assert np.max(np.abs(got - ref)) < 1e-11 * np.max(np.abs(ref))


def test_serial_and_parallel_kernels_agree():
    rng = np.random.default_rng(1)
    n, m = 1500, 1500  # above PARALLEL_THRESHOLD
    assert n * m >= kernels.PARALLEL_THRESHOLD
    pts = np.ascontiguousarray(rng.normal(size=(3, n)))
    a = np.ascontiguousarray(rng.normal(size=(3, m)))
    b = np.ascontiguousarray(a + 0.2)
    g = rng.normal(size=m)
    par = kernels.core_parameter("vatistas", np.sum((b - a) ** 2, axis=0), np.full(m, 0.05))
    out_p = [np.empty(n) for _ in range(3)]
    out_s = [np.empty(n) for _ in range(3)]
    kernels.SUM_KERNELS["vatistas"](*pts, *a, *b, g, par, *out_p)
    kernels.SERIAL_SUM_KERNELS["vatistas"](*pts, *a, *b, g, par, *out_s)
    assert np.allclose(np.array(out_p), np.array(out_s), rtol=1e-12, atol=1e-14)


def test_single_precision_rsqrt_is_at_float32_round_off():
    x = np.logspace(-36, 36, 20001).astype(np.float32)
    got = _elementwise(kernels.rsqrt_single)(x)
    assert got.dtype == np.float32
    rel = np.abs(got.astype(np.float64) * np.sqrt(x.astype(np.float64)) - 1.0)
    assert rel.max() < 3e-7


def test_reciprocal_estimates_are_accurate_where_used():
    """The float32 sums use the CPU's reciprocal(-square-root) estimate and one Newton step where the
    import-time probe found it in use and accurate (kernels.RECIPROCAL_ESTIMATES); the marked loop
    gives 1/sqrt(x) and 1/x within 2e-6 over 72 decades whatever the target did with the attribute."""
    x = np.logspace(-36, 36, 20001).astype(np.float32)
    r, q = np.empty_like(x), np.empty_like(x)
    kernels._reciprocal_estimates_probe(x, r, q)
    xd = x.astype(np.float64)
    print(f"\nreciprocal estimates in use: {kernels.RECIPROCAL_ESTIMATES}; "
          f"1/sqrt error {np.max(np.abs(r * np.sqrt(xd) - 1)):.2e}, 1/x error {np.max(np.abs(q * xd - 1)):.2e}")
    assert np.max(np.abs(r * np.sqrt(xd) - 1.0)) < 2e-6
    assert np.max(np.abs(q * xd - 1.0)) < 2e-6
    assert kernels._rsqrt32 is (kernels.rsqrt_estimated if kernels.RECIPROCAL_ESTIMATES else kernels.rsqrt_single)


@pytest.mark.parametrize("length_scale", [1e-3, 1.0, 1e3])
def test_single_precision_sum_agrees_with_double_at_every_length_scale(length_scale):
    """precision="single" (float32 Vatistas sums on lengths scaled to order one) against the double
    sum: a helical filament with points scattered about it, at three length scales (a millimetre
    wake's core parameter, a length^8, would underflow float32 unscaled)."""
    rng = np.random.default_rng(5)
    m = 2000
    t = np.linspace(0.0, 12.0 * np.pi, m + 1)
    nodes = np.stack([np.cos(t), np.sin(t), -0.04 * t]) * length_scale
    a, b = np.ascontiguousarray(nodes[:, :-1]), np.ascontiguousarray(nodes[:, 1:])
    pts = np.ascontiguousarray(0.5 * (a + b) + rng.normal(0.0, 0.03, a.shape) * length_scale)
    g = np.full(m, 5.0) * length_scale
    rc = np.full(m, 0.02 * length_scale)
    ref = BACKEND.induced_velocity_soa(pts, a, b, g, rc, "vatistas")
    for n_points in (pts.shape[1], 15):  # the parallel and the serial kernel
        p = np.ascontiguousarray(pts[:, :n_points])
        got = BACKEND.induced_velocity_soa(p, a, b, g, rc, "vatistas", precision="single")
        assert got.dtype == np.float64 and np.all(np.isfinite(got))
        err = np.max(np.abs(got - ref[:, :n_points])) / np.max(np.abs(ref))
        assert err < 2e-5, err  # measured 4e-6
    # the other cores ignore the setting (double precision)
    same = BACKEND.induced_velocity_soa(pts, a, b, g, rc, "scully", precision="single")
    assert np.array_equal(same, BACKEND.induced_velocity_soa(pts, a, b, g, rc, "scully"))


def test_points_on_the_segment_line_and_nodes_are_finite_and_zero():
    a = np.array([[0.0, 0.0, 0.0]])
    b = np.array([[1.0, 0.0, 0.0]])
    pts = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.5, 0, 0], [2.0, 0, 0], [-3.0, 0, 0]])
    for model in kernels.CORE_MODELS:
        for rc in (0.0, 0.05):
            v = BACKEND.induced_velocity(pts, a, b, 1.0, rc, model)
            assert np.all(np.isfinite(v))
            assert np.max(np.abs(v)) < 1e-12


@pytest.mark.parametrize("model", kernels.CORE_MODELS)
def test_long_segment_reproduces_the_core_swirl_profile(model):
    # a segment 2e5 core radii long acts as an infinite line vortex at its middle
    rc = 0.01
    a = np.array([[0.0, 0.0, -1000.0]])
    b = np.array([[0.0, 0.0, 1000.0]])
    h = np.array([0.2, 0.5, 1.0, 1.5, 3.0, 10.0]) * rc
    pts = np.stack([h, np.zeros_like(h), np.zeros_like(h)], axis=1)
    v = BACKEND.induced_velocity(pts, a, b, 2.0 * math.pi, rc, model)
    expected = swirl_ratio(model, h, rc) / h  # Gamma / (2 pi h) with Gamma = 2 pi
    assert np.allclose(v[:, 1], expected, rtol=1e-6)
    assert np.allclose(v[:, [0, 2]], 0.0, atol=1e-12)


def test_vortex_ring_self_induced_speed_matches_saffman_with_its_core():
    """A ring of straight segments, with the curvature self-induction, moves at Saffman's
    thin-ring speed Gamma/(4 pi R) [ln(8R/rc) - C] of its core model (segments >> core)."""
    radius, gamma = 1.0, 1.0
    for model in kernels.CORE_MODELS:
        for n_seg, rc in ((36, 0.005), (36, 0.02), (72, 0.005)):
            nodes = vortex_ring_polygon(radius, n_seg)
            v = BACKEND.induced_velocity(nodes[:-1], nodes[:-1], nodes[1:], gamma, rc, model)
            wrapped = np.vstack([nodes[-2:-1], nodes])  # node n-1, 0, 1, ..., n
            v = v + curvature_self_induction(wrapped, np.full(n_seg + 1, gamma), np.full(n_seg, rc), model)
            speed = v[:, 2].mean()  # counterclockwise ring, positive circulation: moves towards +z
            exact = ring_speed(gamma, radius, rc, model)
            # Scully's regularisation decays slowly (1/h^2), so it still acts on the neighbours
            # of the adjacent segments when they are only ~9 cores long
            tol = 0.04 if model == "scully" else 0.02
            assert abs(speed / exact - 1.0) < tol, (model, n_seg, rc, speed, exact)
            assert np.ptp(v[:, 2]) < 1e-9 and np.max(np.abs(v[:, :2])) < 1e-9  # uniform, axial
    # straight segments alone miss the local self-induction (about half the speed here)
    nodes = vortex_ring_polygon(radius, 36)
    bare = BACKEND.induced_velocity(nodes[:-1], nodes[:-1], nodes[1:], gamma, 0.005)[:, 2].mean()
    assert bare < 0.7 * ring_speed(gamma, radius, 0.005, "vatistas")


def test_curvature_self_induction_is_the_formula_on_batched_polylines():
    """The compiled loop against the module's formula written out with numpy, over a batch of
    random polylines (leading shape (2, 3)), including segments shorter than the core."""
    from coaxrotor.fvm.cores import local_cutoff_length

    rng = np.random.default_rng(3)
    nodes = np.cumsum(rng.normal(size=(2, 3, 9, 3)), axis=-2)
    gam = rng.normal(size=(2, 3, 8))
    rc = rng.uniform(0.01, 2.0, size=(2, 3, 7))
    e1, e2 = nodes[..., 1:-1, :] - nodes[..., :-2, :], nodes[..., 2:, :] - nodes[..., 1:-1, :]
    l1, l2 = np.linalg.norm(e1, axis=-1), np.linalg.norm(e2, axis=-1)
    kb = 2.0 * np.cross(e1, e2) / (l1 * l2 * np.linalg.norm(e1 + e2, axis=-1))[..., None]
    log_term = np.maximum(np.log(np.sqrt(l1 * l2) / local_cutoff_length(rc, "vatistas")), 0.0)
    expected = (0.5 * (gam[..., :-1] + gam[..., 1:]) * log_term / (4.0 * math.pi))[..., None] * kb
    got = curvature_self_induction(nodes, gam, rc, "vatistas")
    assert got.shape == (2, 3, 7, 3)
    assert np.allclose(got, expected, rtol=1e-12, atol=1e-15)
    assert (log_term == 0.0).any()  # some segments shorter than the core: no correction there


def test_ring_speed_constants():
    assert RING_SPEED_CONSTANT["rankine"] == 0.25  # Kelvin
    assert RING_SPEED_CONSTANT["vatistas"] == 0.5
    assert RING_SPEED_CONSTANT["lamb-oseen"] == pytest.approx(0.4438, abs=1e-4)


def test_prescribed_helical_wake_gives_the_vortex_cylinder_inflow():
    """N_b helical tip vortices of pitch p: the azimuthally averaged axial velocity inside the
    disk tends to gamma_t / 2 = N_b Gamma / (2 p), the actuator-disk (momentum) value."""
    radius, pitch, nb, gamma = 1.0, 0.3, 2, 1.0
    wake = helical_wake(radius, pitch, nb, n_turns=200, steps_per_turn=72)
    starts = wake[:, :-1].reshape(-1, 3)
    ends = wake[:, 1:].reshape(-1, 3)
    psi = np.linspace(0.0, 2.0 * math.pi, 48, endpoint=False)
    expected = vortex_cylinder_disk_velocity(gamma, pitch, nb)
    for r in (0.0, 0.3, 0.6):
        pts = np.stack([r * np.cos(psi), r * np.sin(psi), np.zeros_like(psi)], axis=1)
        w = -BACKEND.induced_velocity(pts, starts, ends, gamma, 1e-3)[:, 2].mean()
        assert w == pytest.approx(expected, rel=0.015)
    # far downstream inside the wake the value doubles (fully developed slipstream)
    z = -30.0
    pts = np.stack([0.3 * np.cos(psi), 0.3 * np.sin(psi), np.full_like(psi, z)], axis=1)
    w = -BACKEND.induced_velocity(pts, starts, ends, gamma, 1e-3)[:, 2].mean()
    assert w == pytest.approx(2.0 * expected, rel=0.02)


def test_core_growth_law():
    nu, omega, gamma = 1.5e-5, 40.0, 4.0
    rc0 = core_radius(0.0, gamma, nu, omega, age_offset=math.radians(30))
    rc1 = core_radius(2 * math.pi, gamma, nu, omega, age_offset=math.radians(30))
    delta = 1 + 6.5e-5 * gamma / nu
    assert rc1**2 - rc0**2 == pytest.approx(4 * 1.25643 * delta * nu * 2 * math.pi / omega)
    assert core_radius(0.0, gamma, nu, omega, initial_radius=0.01) == pytest.approx(0.01)


def test_backend_interface_and_errors():
    be = get_backend("cpu")
    assert be.name == "cpu"
    with pytest.raises(InputError):
        get_backend("gpu-that-does-not-exist")
    with pytest.raises(InputError):
        be.induced_velocity(np.zeros((3, 2)), np.zeros((1, 3)), np.ones((1, 3)), 1.0, 0.1)
    with pytest.raises(InputError):
        be.induced_velocity(np.zeros((2, 3)), np.zeros((1, 3)), np.ones((1, 3)), 1.0, 0.1, "bogus")
    infl = be.influence(np.array([[0.0, 1.0, 0.0]]), np.array([[-1.0, 0, 0]]), np.array([[1.0, 0, 0]]), 0.01)
    summed = be.induced_velocity(np.array([[0.0, 1.0, 0.0]]), np.array([[-1.0, 0, 0]]), np.array([[1.0, 0, 0]]), 3.0, 0.01)
    assert np.allclose(3.0 * infl[0, 0], summed[0])


@pytest.mark.parametrize("model", kernels.CORE_MODELS)
def test_influence_along_directions_is_the_projected_influence(model):
    """``influence(..., directions=d)`` (the blade solve's rows) equals the full (n, m, 3) influence
    dotted with d, degenerate segments included (zero)."""
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(9, 3))
    a = rng.normal(size=(13, 3))
    b = a + rng.normal(size=(13, 3))
    b[4] = a[4]  # a zero-length segment induces nothing
    rc = rng.uniform(0.01, 0.3, size=13)
    d = rng.normal(size=(9, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    full = BACKEND.influence(pts, a, b, rc, model)
    along = BACKEND.influence(pts, a, b, rc, model, directions=d)
    assert along.shape == (9, 13)
    assert np.allclose(along, np.einsum("isk,ik->is", full, d), rtol=1e-12, atol=1e-14)
    assert np.all(along[:, 4] == 0.0)
    with pytest.raises(InputError, match="directions"):
        BACKEND.influence(pts, a, b, rc, model, directions=d[:3])
