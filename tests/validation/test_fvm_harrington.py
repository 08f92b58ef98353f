"""Free-vortex wake against Harrington's hover measurements (NACA TN 2318), rotors 1 and 2.

The FVM is trimmed to each measured thrust as flown (torque balance for the coaxial, the rotor
alone for the single-rotor sets) and the power compared, as for the BEMT (coaxrotor.analysis).
Run with ``pytest -s`` to see the tables and RMS errors. The default run uses quick settings and a
few points per set; ``-m slow`` runs every usable point with the default settings.
"""

import csv
from collections import defaultdict

import numpy as np
import pytest

from coaxrotor.cases.harrington import harrington_rotor, operating_point, usable_measurements
from coaxrotor.fvm import FVMSettings, trim_sweep_fvm

SETS = {  # (rotor number, configuration, rotors running)
    "rotor 1 coaxial": (1, "coaxial", "upper+lower"),
    "rotor 1 upper": (1, "single", "upper only"),
    "rotor 1 single": (1, "single", "lower only"),
    "rotor 2 coaxial": (2, "coaxial", "upper+lower"),
    "rotor 2 single": (2, "single", "lower only"),
}


def _compare(name, settings, every=None, min_ct=0.0012):
    number, config, running = SETS[name]
    co = harrington_rotor(number, "best")
    system = co if config == "coaxial" else (co.upper if running == "upper only" else co.lower)
    pts = sorted(
        (m for m in usable_measurements(number) if m.configuration == config and m.rotors_running == running
         and m.CT > min_ct), key=lambda m: m.CT)  # fmt: skip
    if every:
        pts = pts[:: max(1, len(pts) // every)]
    sols = trim_sweep_fvm(system, operating_point(pts[0].tip_speed_ft_s), [m.CT for m in pts], settings)
    print(f"\n{name} at {pts[0].tip_speed_ft_s:g} ft/s (FVM trimmed to the measured CT)")
    print("      CT   CP meas   CP FVM   error  trimmed  contraction")
    errs = []
    for m, s in zip(pts, sols):
        err = s.CP / m.CP - 1.0
        errs.append(err)
        print(f" {m.CT:.5f}  {m.CP:.3e}  {s.CP:.3e}  {100 * err:+5.1f}%  {s.converged!s:7}  {s.wake_contraction:.3f}")
    rms = float(np.sqrt(np.mean(np.square(errs))))
    print(f" RMS CP error {100 * rms:.1f}% over {len(errs)} points")
    assert all(np.isfinite(s.CP) for s in sols)
    assert sum(s.converged for s in sols) >= len(sols) - 1
    return rms, sols


@pytest.mark.parametrize("name,limit", [("rotor 1 coaxial", 0.08), ("rotor 1 upper", 0.08), ("rotor 1 single", 0.08),
                                        ("rotor 2 coaxial", 0.15), ("rotor 2 single", 0.08)])  # fmt: skip
def test_ct_cp_quick(name, limit):
    rms, sols = _compare(name, FVMSettings.quick(), every=3)
    assert rms < limit


ROTOR2_UNTRIMMED = pytest.mark.xfail(
    strict=False, reason="rotor 2's coaxial trims wander past the trim tolerance: at this release's defaults 8 of "
    "12 not met in 40 revolutions (RMS CP error 7.7 %, 2026-12-18; docs/fvm.md)")


@pytest.mark.slow
@pytest.mark.parametrize("name,limit", [("rotor 1 coaxial", 0.07), ("rotor 1 upper", 0.05), ("rotor 1 single", 0.07),
                                        pytest.param("rotor 2 coaxial", 0.15, marks=ROTOR2_UNTRIMMED),
                                        ("rotor 2 single", 0.07)])  # fmt: skip
def test_ct_cp_full(name, limit):
    rms, _ = _compare(name, FVMSettings(), min_ct=0.0008)
    assert rms < limit


@pytest.fixture(scope="module")
def coaxial_ct_0004():
    """Harrington rotor 1, torque balanced at system CT = 0.004 (paper Figs. 12-19)."""
    co = harrington_rotor(1, "best")
    return co, trim_sweep_fvm(co, operating_point(500), [0.004], FVMSettings.quick())[0]


def test_upper_wake_contraction_at_the_lower_rotor(coaxial_ct_0004):
    """Paper: the upper wake contracts to about 0.80 R at the lower rotor (0.82 used for the BEMT)."""
    _, sol = coaxial_ct_0004
    print(f"\ncontraction of the upper wake at the lower rotor: {sol.wake_contraction:.3f}; "
          f"developed (1-2 revolutions): {sol.far_wake_contraction:.3f}; CTu/CTl = {sol.upper.CT / sol.lower.CT:.3f}")
    assert sol.converged
    assert 0.76 < sol.wake_contraction < 0.86
    # torque balance makes the upper rotor carry more thrust (paper: CTu/CTl about 1.2)
    assert 1.05 < sol.upper.CT / sol.lower.CT < 1.35
    assert sol.upper.CQ == pytest.approx(sol.lower.CQ, rel=0.01)


def _reference(shared_dir):
    path = shared_dir / "validation" / "reference" / "oort_fvm_rotor1_spanwise_from_leishman_ananthan.csv"
    if not path.is_file():
        pytest.skip("reference spanwise file absent")
    out = defaultdict(list)
    with open(path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            out[(row["quantity"], row["rotor"])].append((float(row["r_over_R"]), float(row["value"])))
    return {k: np.array(v) for k, v in out.items()}


def test_spanwise_shapes_against_the_papers_fvm(coaxial_ct_0004, shared_dir):
    """Loose shape check against the paper's FVM curves (digitized by a third party, second hand).
    The inflow is compared in magnitude; thrust and power gradients by shape (each curve divided by
    its mean over the common span), since the paper's power curves carry a different profile drag
    (Cd0 = 0.011) from this project's Harrington section model."""
    _, sol = coaxial_ct_0004
    ref = _reference(shared_dir)
    print("\nquantity        rotor  RMS difference  correlation")
    for (quantity, rotor), data in sorted(ref.items()):
        res = sol.upper if rotor == "upper" else sol.lower
        ours_all = {"inflow_lambda": res.inflow, "dCT_dr": res.dCT_dr, "dCP_dr": res.dCQ_dr}[quantity]
        keep = (data[:, 0] >= res.r[0]) & (data[:, 0] <= res.r[-1])
        r, theirs = data[keep, 0], data[keep, 1]
        ours = np.interp(r, res.r, ours_all)
        if quantity != "inflow_lambda":
            ours, theirs = ours / ours.mean(), theirs / theirs.mean()
        rms = float(np.sqrt(np.mean((ours - theirs) ** 2)) / np.mean(np.abs(theirs)))
        corr = float(np.corrcoef(ours, theirs)[0, 1])
        print(f"{quantity:15s} {rotor:6s} {100 * rms:8.1f}%      {corr:.3f}")
        assert rms < 0.30
        if quantity != "inflow_lambda":
            # 0.94 for the lower rotor's dCT/dr with the quick preset's 2 filaments per blade (0.95+
            # with one tip vortex per blade, the paper's FVM model, before issue 11)
            assert corr > 0.93


def test_spanwise_against_the_bemt(coaxial_ct_0004):
    """The paper's comparison (Figs. 12-19): BEMT and FVM agree in magnitude and form, less in
    detail: the free wake has more inflow inboard (the BEMT's annuli are independent) and the
    tip vortex of the preceding blade shapes the tip region."""
    from coaxrotor.cases.harrington import bemt_settings
    from coaxrotor.trim import trim_coaxial

    co, sol = coaxial_ct_0004
    # the "best" BEMT includes the lower rotor's induced inflow at the upper rotor, which the FVM has
    bemt = trim_coaxial(co, operating_point(500), 0.004, "torque-balance", bemt_settings("best"))
    assert bemt.converged
    print("\nrotor  CT BEMT  CT FVM   CQ BEMT    CQ FVM    inflow RMS diff  dCT/dr corr")
    for name in ("upper", "lower"):
        b, f = getattr(bemt, name), getattr(sol, name)
        inflow_b = np.interp(f.r, b.r, b.inflow_ratio)
        dct_b = np.interp(f.r, b.r, b.dCT_dr)
        rms = float(np.sqrt(np.mean((f.inflow - inflow_b) ** 2)) / np.mean(inflow_b))
        corr = float(np.corrcoef(f.dCT_dr, dct_b)[0, 1])
        print(f"{name:6s} {b.CT:.5f} {f.CT:.5f}  {b.CQ:.3e} {f.CQ:.3e}     {100 * rms:5.1f}%        {corr:.3f}")
        assert f.CT == pytest.approx(b.CT, rel=0.12)
        assert np.mean(f.inflow) == pytest.approx(np.mean(inflow_b), rel=0.15)
        assert rms < 0.45
        # lower rotor 0.944 with the quick preset's 2 filaments per blade (a band edge at mid-span
        # puts a kink in the lower rotor's loading; above 0.95 with one tip vortex, before issue 11)
        assert corr > 0.93
