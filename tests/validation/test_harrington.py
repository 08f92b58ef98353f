"""BEMT against Harrington's measured coaxial rotors (NACA TN 2318) and the paper's statements.

Run with ``pytest -s tests/validation`` to see the printed errors."""

import math

import numpy as np
import pytest

from coaxrotor.analysis import compare_with_measurements, interference_factors
from coaxrotor.cases import harrington as H
from coaxrotor.metrics import induced_power_factor
from coaxrotor.trim import trim_coaxial, trim_rotor

# tolerance of the best-physics comparison (issue floor): RMS relative CP error per data set
RMS_TOLERANCE = 0.06


def test_paper_settings_reproduce_the_papers_induced_power_factors():
    co = H.harrington_rotor(1, "paper")
    op = H.operating_point(500)
    sigma = co.upper.solidity
    loadings = np.linspace(0.04, 0.12, 5)
    kappas, kints, knets, shares = [], [], [], []
    for cts in loadings:
        single = trim_rotor(co.upper, op, cts * sigma)
        assert single.converged
        kappas.append(induced_power_factor(single))
        coax = trim_coaxial(co, op, 2 * cts * sigma, "torque-balance")
        assert coax.converged
        f = interference_factors(co, op, coax)
        kints.append(f.kappa_int)
        knets.append(f.kappa_net)
        shares.append(coax.thrust_sharing)
    kappas, kints, knets = map(np.array, (kappas, kints, knets))
    print(f"\nrotor 1, paper settings, CT/sigma 0.04-0.12: kappa {np.round(kappas, 3)} (mean {kappas.mean():.3f}); "
          f"kappa_int {np.round(kints, 3)} (mean {kints.mean():.3f}); net {np.round(knets, 3)} (mean {knets.mean():.3f}); "
          f"CTu/CTl {np.round(shares, 3)}")
    assert np.all((kappas >= 1.05) & (kappas <= 1.20))
    assert abs(kappas.mean() - 1.10) < 0.06
    assert abs(kints.mean() - 1.28) <= 0.08
    assert abs(knets.mean() - 1.38) <= 0.08
    assert all(s > 1.0 for s in shares)  # the upper rotor carries more thrust at torque balance


def _comparison(rotor, fidelity, points=None, **kw):
    points = H.usable_measurements(rotor) if points is None else points
    return compare_with_measurements(H.harrington_rotor(rotor, fidelity, **kw), points, H.bemt_settings(fidelity))


def test_profile_drag_level_is_one_number_per_rotor():
    levels = [H.profile_drag_level(n) for n in (1, 2)]
    print(f"\nprofile-drag level (fitted to CT/sigma <= 0.03, all data sets of a rotor pooled): {levels}")
    assert all(0.8 < x < 1.2 for x in levels)


@pytest.mark.parametrize("rotor", [1, 2])
def test_best_physics_power_within_tolerance(rotor):
    """Every data set below stall within 6% RMS (points whose marker identity the digitizer flagged
    uncertain, 'overlap', left out; the all-points figure is printed beside it)."""
    cmp = _comparison(rotor, "best")
    every = _comparison(rotor, "best", H.load_measurements(rotor))
    paper = _comparison(rotor, "paper")
    unfitted = _comparison(rotor, "best", fit_drag_level=False)
    print()
    failures = []
    for s in cmp.summary:
        p = paper.summary_for(s.rotors_running, s.tip_speed_ft_s)
        a = every.summary_for(s.rotors_running, s.tip_speed_ft_s)
        u = unfitted.summary_for(s.rotors_running, s.tip_speed_ft_s)
        print(f"rotor {rotor} {s.rotors_running:>12s} at {s.tip_speed_ft_s:g} ft/s: RMS CP error best physics "
              f"{100 * s.rms_error:5.2f}% over {s.n} points ({100 * a.rms_error:5.2f}% over all {a.n}; "
              f"unfitted drag level {100 * u.rms_error:5.2f}%; paper settings {100 * p.rms_error:5.2f}%)")
        assert s.n >= 5
        assert all(pt.converged for pt in cmp.points)
        if s.rms_error > RMS_TOLERANCE:
            failures.append(f"{s.rotors_running} {s.tip_speed_ft_s:g} ft/s: {100 * s.rms_error:.2f}%")
    assert not failures, "RMS CP error above 6%: " + "; ".join(failures)


def test_comparison_reports_per_point_errors():
    cmp = _comparison(2, "paper", H.load_measurements(2))
    pts = [p for p in cmp.points if p.configuration == "coaxial"]
    assert len(pts) == 12
    for p in pts:
        assert p.relative_error == pytest.approx(p.CP_model / p.CP_measured - 1.0)
        assert math.isfinite(p.collective_upper) and math.isfinite(p.collective_lower)


# RMS CP errors with realistic sections (NeuralFoil NACA 00xx, tripped, at each station's own
# thickness and Reynolds/Mach number; nothing fitted), rounded up: a regression bound per data set.
REALISTIC_BOUND = {(1, "upper+lower"): 0.06, (1, "lower only"): 0.05, (1, "upper only"): 0.06,
                   (2, "upper+lower"): 0.065, (2, "lower only"): 0.055}


@pytest.mark.parametrize("rotor", [1, 2])
def test_realistic_sections(rotor):
    """Issue 3's re-run of Harrington with realistic sections: one section description per rotor
    (the tripped NeuralFoil NACA 00xx family at the blade's real thickness), no drag level fitted.
    The errors are printed beside the fitted analytic model's; tripped beats free transition by a
    wide margin (free-transition drag is laminar, far below Harrington's wooden blades)."""
    from coaxrotor.airfoils import naca4_family

    tripped = _comparison(rotor, "best", section=naca4_family("tripped"))
    free = _comparison(rotor, "best", section=naca4_family("free"))
    fitted = _comparison(rotor, "best")
    print()
    for s in tripped.summary:
        f = free.summary_for(s.rotors_running, s.tip_speed_ft_s)
        a = fitted.summary_for(s.rotors_running, s.tip_speed_ft_s)
        print(f"rotor {rotor} {s.rotors_running:>12s} at {s.tip_speed_ft_s:g} ft/s: RMS CP error, NeuralFoil tripped "
              f"{100 * s.rms_error:5.2f}% (free transition {100 * f.rms_error:5.2f}%; fitted analytic "
              f"{100 * a.rms_error:5.2f}%) over {s.n} points")
        assert s.rms_error <= REALISTIC_BOUND[(rotor, s.rotors_running)]
        assert s.rms_error < 0.5 * f.rms_error
        assert all(p.converged for p in tripped.points)
