"""Invariants of the Biot-Savart kernels and the settings (hypothesis)."""

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from coaxrotor.fvm.backend import CPUBackend
from coaxrotor.fvm.kernels import CORE_MODELS

BACKEND = CPUBackend()
coord = st.floats(-5.0, 5.0, allow_nan=False, allow_infinity=False)
vec = st.tuples(coord, coord, coord).map(np.array)


@settings(max_examples=60, deadline=None)
@given(p=vec, a=vec, b=vec, g=st.floats(-10, 10), rc=st.floats(0.0, 1.0), model=st.sampled_from(CORE_MODELS))
def test_kernel_is_finite_linear_and_reverses_with_the_segment(p, a, b, g, rc, model):
    v = BACKEND.induced_velocity(p[None], a[None], b[None], g, rc, model)[0]
    assert np.all(np.isfinite(v))
    v2 = BACKEND.induced_velocity(p[None], a[None], b[None], 2.0 * g, rc, model)[0]
    assert np.allclose(v2, 2.0 * v, rtol=1e-12, atol=1e-300)
    vr = BACKEND.induced_velocity(p[None], b[None], a[None], g, rc, model)[0]
    assert np.allclose(vr, -v, rtol=1e-9, atol=1e-12 * (1 + np.abs(v).max()))
    # the velocity is normal to the plane through the segment and the point
    n = np.cross(p - a, p - b)
    if np.linalg.norm(n) > 1e-6 and np.linalg.norm(v) > 1e-9:
        assert abs(np.dot(v, n)) >= 0.999 * np.linalg.norm(v) * np.linalg.norm(n)


@settings(max_examples=40, deadline=None)
@given(p=vec, a=vec, b=vec, shift=vec, rc=st.floats(0.0, 0.5), angle=st.floats(0, 2 * math.pi))
def test_kernel_is_invariant_under_rigid_motion(p, a, b, shift, rc, angle):
    # a point on the line of an uncored (or nearly uncored) filament is a singularity of the law (its value is
    # round-off of 0 / 0 and depends on the frame; hypothesis found p at the midpoint of A B, rc = 0)
    h = np.linalg.norm(np.cross(p - a, b - a)) / max(np.linalg.norm(b - a), 1e-12)
    assume(rc > 1e-6 or h > 1e-6)
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    v = BACKEND.induced_velocity(p[None], a[None], b[None], 1.0, rc)[0]
    w = BACKEND.induced_velocity((rot @ p + shift)[None], (rot @ a + shift)[None], (rot @ b + shift)[None], 1.0, rc)[0]
    assert np.allclose(w, rot @ v, rtol=1e-8, atol=1e-10 * (1 + np.abs(v).max()))


@settings(max_examples=30, deadline=None)
@given(p=vec, a=vec, b=vec, f=st.floats(0.05, 0.95), rc=st.floats(0.0, 0.5))
def test_splitting_a_segment_changes_nothing_away_from_the_core(p, a, b, f, rc):
    m = a + f * (b - a)
    whole = BACKEND.induced_velocity(p[None], a[None], b[None], 1.0, 0.0)[0]
    parts = BACKEND.induced_velocity(p[None], np.stack([a, m]), np.stack([m, b]), 1.0, 0.0).sum(axis=0)
    h = np.linalg.norm(np.cross(p - a, b - a)) / max(np.linalg.norm(b - a), 1e-12)
    if h > 1e-3 and np.linalg.norm(b - a) > 1e-3:
        assert np.allclose(parts, whole, rtol=1e-8, atol=1e-10 * (1 + np.abs(whole).max()))
