"""Long-run behaviour of the time-marching free wake (the default scheme): no growing numerical mode.

The hover wake of Harrington rotor 1 is marched for many revolutions; the revolution-averaged
thrust must settle and stay within a narrow band, the markers must stay bounded and the wake must
stay smooth (no saw-tooth growth between neighbouring markers)."""

import math

import numpy as np
import pytest

from coaxrotor.cases.harrington import harrington_rotor, operating_point
from coaxrotor.fvm import FVMSettings, solve_fvm


def _run(n_revs, settings):
    co = harrington_rotor(1, "best")
    st = settings.replace(min_revolutions=n_revs, max_revolutions=n_revs, convergence_tolerance=1e-12)
    return solve_fvm(co.upper, operating_point(500), math.radians(8.0), st)


def _check(res, n_revs, band):
    assert not res.converged  # it ran all the revolutions asked for
    assert res.n_iterations == n_revs
    ct = res.rotor.CT_history
    tail = ct[len(ct) // 2 :]
    print(f"\nCT per revolution: {np.array2string(ct, precision=5)}")
    print(f"last half: mean {tail.mean():.5f}, spread {100 * np.ptp(tail) / tail.mean():.2f}%")
    assert np.ptp(tail) / tail.mean() < band
    fil = res.wake.filaments[:, : res.wake.free_ages + 1] / res.wake.radius
    assert np.all(np.isfinite(fil))
    assert np.max(np.hypot(fil[..., 0], fil[..., 1])) < 1.3
    assert np.max(fil[..., 2]) < 0.05  # nothing climbs above the rotor
    # saw-tooth measure: third difference along the age relative to the segment length (a smooth
    # helix gives about (step angle)^2, 0.07 at 15 deg; a marker-to-marker zigzag of amplitude a
    # gives 8 a / length)
    seg = np.linalg.norm(np.diff(fil, axis=1), axis=-1)
    third = np.linalg.norm(fil[:, 3:] - 3 * fil[:, 2:-1] + 3 * fil[:, 1:-2] - fil[:, :-3], axis=-1)
    tip = res.wake.filament_radius == 1.0
    n_rev = round(2 * math.pi / res.wake.step_angle)
    ratio = np.median(third[tip, : 2 * n_rev] / seg[tip, : 2 * n_rev])
    print(f"median third difference / segment length over the first two turns: {ratio:.3f}")
    assert ratio < 0.15


def test_stability_short():
    _check(_run(10, FVMSettings.quick()), 10, band=0.04)


@pytest.mark.slow
def test_stability_25_revolutions_default_settings():
    _check(_run(25, FVMSettings()), 25, band=0.03)
