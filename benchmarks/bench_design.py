"""Design speed: ideal (inverse) coaxial designs, design gradients, the two-point optimiser.

    python benchmarks/bench_design.py [--json] [--repeat N]

Figures (100 stations per rotor; compilation done and excluded before timing; medians of repeats):
  ideal_harrington_ms   ideal coaxial design of Harrington rotor 2 (paper settings, small-angle form,
                        torque balance, CT = 0.008)
  ideal_mtr_hover_ms    ideal MTR hover design (general form, compressible section, CT = 0.016)
  ideal_mtr_axial_ms    ideal MTR axial-flight design (lambda_inf = 0.5, CT = 0.008)
  gradient_ms           one coaxial solve with exact gradients w.r.t. 36 design variables
  optimiser_s           the two-point MTR optimisation (hover FM + cruise eta, from the 1:1 hybrid)
  optimiser_gain        its gains over the hybrid (FM, eta)
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from coaxrotor.bemt.solver import RotorAir, prepare_coaxial
from coaxrotor.cases import harrington as H
from coaxrotor.cases import mtr
from coaxrotor.design import ideal_coaxial
from coaxrotor.design.optimize import Parameterisation, optimise
from coaxrotor.design.sensitivity import coaxial_sensitivities


def _median_time(fn, repeat):
    fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def run(repeat=5):
    res = {}
    op = H.operating_point(327.0)
    co = H.harrington_rotor(2, "paper", wake_contraction=0.82)
    res["ideal_harrington_ms"] = 1e3 * _median_time(lambda: ideal_coaxial(co, op, 0.008), repeat)
    st = mtr.mtr_settings()
    base = mtr.mtr_coaxial()
    res["ideal_mtr_hover_ms"] = 1e3 * _median_time(
        lambda: ideal_coaxial(base, mtr.hover_operating(), 0.016, "torque-balance", 0.82, st, design_lift="linear"),
        repeat)
    res["ideal_mtr_axial_ms"] = 1e3 * _median_time(
        lambda: ideal_coaxial(base, mtr.axial_operating(0.5), 0.008, "torque-balance", 0.95, st,
                              design_lift="linear"), repeat)
    d = ideal_coaxial(base, mtr.axial_operating(0.5), 0.008, "torque-balance", 0.95, st, design_lift="linear")
    prep = prepare_coaxial(d.coaxial, st)
    air = RotorAir(mtr.axial_operating(0.5), prep.upper.radius)
    n, P = prep.upper.r.size, 36
    J = np.random.default_rng(0).normal(size=(n, P)) * 1e-2
    thu, thl = d.collective_upper + prep.upper.twist, d.collective_lower + prep.lower.twist
    res["gradient_ms"] = 1e3 * _median_time(
        lambda: coaxial_sensitivities(prep, air, thu, prep.upper.chord, thl, prep.lower.chord, J, J, J, J, st, 0.95),
        repeat)
    hy, _, _ = mtr.hybrid(1.0)
    template = mtr.mtr_coaxial(mtr.HYBRID_ROOT_CUTOUT, 1.0)
    par = Parameterisation(n_twist=8, n_chord=6, solidity_split=True)
    t0 = time.perf_counter()
    o = optimise(template, mtr.two_point_conditions(0.1), hy.coaxial, st, par, cl_margin=0.1, max_iterations=300,
                 require_improvement=True)
    res["optimiser_s"] = time.perf_counter() - t0
    res["optimiser_iterations"] = o.n_iterations
    res["optimiser_gain"] = [p.value - s.value for p, s in zip(o.performance, o.start_performance)]
    res["optimiser_message"] = o.message
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    r = run(a.repeat)
    if a.json:
        print(json.dumps(r, indent=1, default=float))
    else:
        for k, v in r.items():
            print(f"{k:>24s}: {v}")


if __name__ == "__main__":
    main()
