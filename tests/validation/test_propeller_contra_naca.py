"""Contra-rotating NACA 658 pair in axial flight against the single propeller at the same total
thrust (issue 6, item 4), and the loose shape check against the second-hand NACA Report 747 curves."""

import numpy as np
import pytest

from coaxrotor.io.propeller_data import NACA747_CURVES, read_naca747_curves, reference_file
from coaxrotor.reproduce import propeller as S

pytestmark = pytest.mark.skipif(not S.data_available(), reason="shared/validation/reference is not present")


@pytest.mark.parametrize("beta,J", [(35.0, (1.0, 1.4)), (55.0, (2.0, 2.8))])
def test_swirl_recovery_appears(beta, J, capsys):
    rows = S.contra_study(beta, J)
    with capsys.disabled():
        for r in rows:
            print(f"\nNACA 658 {beta:g} deg J {r['J']:.2f}: single eta {r['eta_single']:.4f}, contra (swirl at rear) "
                  f"{r['eta_contra_swirl']:.4f}, contra (axial slipstream only) {r['eta_contra_noswirl']:.4f}; swirl loss "
                  f"CP single {r['CP_swirl_single']:.2e}, pair {r['CP_swirl_swirl']:.2e}")
    for r in rows:
        assert r["converged_swirl"] and r["converged_noswirl"]
        gain = r["eta_contra_swirl"] - r["eta_contra_noswirl"]
        assert 0.003 < gain < 0.05
        assert r["CP_swirl_swirl"] < 0.1 * r["CP_swirl_single"]
        # the rear rotor meeting the counter-swirl is trimmed to less pitch than the front one
        assert r["collective_rear_swirl"] < r["collective_front_swirl"]


@pytest.mark.skipif(reference_file(NACA747_CURVES, required=False) is None,
                    reason="the second-hand Report 747 curves are read from shared/ only (not packaged)")
def test_naca747_shape(capsys):
    curves = read_naca747_curves(reference_file(NACA747_CURVES))
    pred, sigma = S.naca747_shape(curves, n=8)
    # every second-hand curve end point is reproduced by one blade angle, and the angles order as the curves
    for kind, n in (("single", 7), ("contra", 8)):
        betas = [b for _, b in sorted({(r[1], r[2]) for r in pred if r[0] == kind})]
        assert len(betas) == n and np.all(np.diff(betas) > 0)
    eff = S.naca747_single_efficiency(curves)
    d = []
    for k, lam, e in eff:
        rr = [r for r in pred if r[0] == "single" and r[1] == k and np.isfinite(r[6]) and r[4] > 0]
        x = [r[3] for r in rr]
        if rr and x[0] <= lam <= x[-1]:
            d.append(np.interp(lam, x, [r[6] for r in rr]) - e)
    d = np.array(d)
    with capsys.disabled():
        print(f"\nNACA 747 single-rotating efficiency (second-hand) vs BEMT at matched end points: "
              f"mean difference {d.mean():+.3f}, RMS {np.sqrt(np.mean(d * d)):.3f} over {d.size} points")
    assert d.size > 30
    assert np.sqrt(np.mean(d * d)) < 0.15


@pytest.mark.slow
def test_reproduce_figures_full(tmp_path):
    items = S.reproduce_figures(tmp_path, quick=False)
    assert {d["figure"] for d in items} >= {"propeller-apc10x7sf", "propeller-naca658", "propeller-validation",
                                            "propeller-switches", "propeller-contra"}
    for d in items:
        assert (tmp_path / d["png"].split("/")[-1]).stat().st_size > 10_000


def test_reproduce_figures_quick(tmp_path):
    items = S.reproduce_figures(tmp_path, quick=True)
    for d in items:
        assert set(d) >= {"figure", "title", "caption", "png", "csv"}
        assert (tmp_path / d["png"].split("/")[-1]).is_file() and (tmp_path / d["csv"].split("/")[-1]).is_file()
