"""BEMT speed: single-rotor solve, coaxial torque-balance trim, batched coaxial solves.

    python benchmarks/bench_bemt.py [--json] [--repeat N]

Figures (Harrington rotor 1, 100 stations per rotor, Prandtl tip loss, small-angle form):
  single_solve_us      one fixed-collective solve of a prepared rotor, result object included
  single_solve_swirl_us  the same in the general form with swirl (phi residual, Ning 2014)
  coaxial_trim_us      one torque-balanced coaxial trim to CT = 0.005 (Newton, exact Jacobian)
  batch_coaxial_per_s  fixed-collective coaxial solves per second in a batch of 20,000 points
  *_table              the same with a tabulated section (when coaxrotor.airfoils provides one)
  station_kernel_us    the compiled station loop alone (kernels.solve_rotor_stations, 100 stations),
                       no guess; station_kernel_warm_us from the solution times 1.001 (a trim's
                       case); the MIN over repeats, the steadier figure on a shared machine
  *_compiled_us        of single_solve_us and coaxial_trim_us, the time inside their compiled calls
                       (kernels._isolated_small_angle, kernels.coaxial_small_angle; dispatch
                       included): the rest is Python
Compilation is done (and excluded) before timing. Timings are the median of repeats.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time

import numpy as np

from coaxrotor.bemt import BEMTSettings, prepare_coaxial, prepare_rotor, solve_rotor
from coaxrotor.cases import harrington as H
from coaxrotor.sweeps import batch_coaxial
from coaxrotor.trim import trim_coaxial


def _time_per_call(fn, n_calls, repeat):
    fn()
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n_calls):
            fn()
        samples.append((time.perf_counter() - t0) / n_calls)
    return statistics.median(samples)


def _table_section():
    """A tabulated NACA 0012 section if the airfoil module ships one, else None."""
    try:
        from coaxrotor.airfoils import naca0012
    except ImportError:
        return None
    try:
        return naca0012()
    except Exception:  # noqa: BLE001 - the benchmark reports what it can measure
        return None


def _kernel_figures(rotor, settings, op, repeat):
    """Min time per call [us] of the station loop alone, cold and warm-started."""
    from coaxrotor.bemt import kernels as K

    prep = prepare_rotor(rotor, settings)
    n = prep.r.size
    theta = np.full(n, math.radians(8.0))
    out = np.empty((K.N_OUT, n))
    zeros = np.zeros(n)
    form, tip, root, swirl, _, high_thrust, _ = settings._codes

    def call(guess):
        K.solve_rotor_stations(prep.r, prep.dr, prep.sigma, theta, zeros, zeros, prep.chord, float(prep.n_blades),
                               prep.root_cutout, tip, root, form, swirl, high_thrust, prep.kinds, prep.params,
                               prep.blob, op.tip_speed, op.atmosphere.density, op.atmosphere.viscosity,
                               op.atmosphere.speed_of_sound, guess, settings.tolerance, settings.max_iterations, out)

    cold = np.full(n, K.NO_GUESS)
    call(cold)
    warm = out[K.O_LAM].copy() * 1.001
    figures = {}
    for key, guess in (("station_kernel_us", cold), ("station_kernel_warm_us", warm)):
        best = math.inf
        for _ in range(3 * repeat):
            t0 = time.perf_counter()
            for _ in range(1000):
                call(guess)
            best = min(best, (time.perf_counter() - t0) / 1000)
        figures[key] = 1e6 * best
    return figures


def _compiled_share(rotor, coaxial, settings, op, repeat):
    """Time per call [us] spent inside the compiled calls of a single solve and of a trim (the
    compiled functions wrapped by a timer for the measurement, restored after)."""
    from coaxrotor.bemt import kernels as K

    spent = {}

    def timed(name):
        fn = getattr(K, name)

        def wrapper(*args):
            t0 = time.perf_counter()
            out = fn(*args)
            spent[name] = spent.get(name, 0.0) + time.perf_counter() - t0
            return out
        return fn, wrapper

    figures = {}
    for key, name, call, n in (
            ("single_solve_compiled_us", "_isolated_small_angle",
             lambda: solve_rotor(rotor, op, math.radians(8.0), settings), 2000),
            ("coaxial_trim_compiled_us", "coaxial_small_angle",
             lambda: trim_coaxial(coaxial, op, 0.005, "torque-balance", settings), 300)):
        fn, wrapper = timed(name)
        setattr(K, name, wrapper)
        try:
            samples = []
            for _ in range(repeat):
                spent.clear()
                for _ in range(n):
                    call()
                samples.append(spent[name] / n)
        finally:
            setattr(K, name, fn)
        figures[key] = 1e6 * statistics.median(samples)
    return figures


def run(repeat: int = 5) -> dict:
    settings = BEMTSettings(n_stations=100)
    op = H.operating_point(500)
    figures = _kernel_figures(H.harrington_rotor(1, "paper").upper, settings, op, repeat)
    cases = [("", H.harrington_rotor(1, "paper"))]
    table = _table_section()
    if table is not None:
        cases.append(("_table", H.harrington_rotor(1, "paper", section=table)))
    for suffix, co in cases:
        rot = prepare_rotor(co.upper, settings)
        figures["single_solve_us" + suffix] = 1e6 * _time_per_call(
            lambda: solve_rotor(rot, op, math.radians(8.0), settings), 2000, repeat)
        swirl = BEMTSettings(n_stations=100, form="general", swirl=True)
        rot_s = prepare_rotor(co.upper, swirl)
        figures["single_solve_swirl_us" + suffix] = 1e6 * _time_per_call(
            lambda: solve_rotor(rot_s, op, math.radians(8.0), swirl), 2000, repeat)
        pc = prepare_coaxial(co, settings)
        res = trim_coaxial(pc, op, 0.005, "torque-balance", settings)
        assert res.converged, res.message
        figures["coaxial_trim_us" + suffix] = 1e6 * _time_per_call(
            lambda: trim_coaxial(pc, op, 0.005, "torque-balance", settings), 300, repeat)
        n = 20000
        rng = np.random.default_rng(0)
        cu = rng.uniform(math.radians(2), math.radians(12), n)
        cl = cu + math.radians(0.5)
        cr = rng.uniform(0.0, 0.05, n)
        batch_coaxial(pc, op.tip_speed, cr[:4], cu[:4], cl[:4], settings)
        dt = _time_per_call(lambda: batch_coaxial(pc, op.tip_speed, cr, cu, cl, settings), 1, repeat)
        figures["batch_coaxial_per_s" + suffix] = n / dt
        if suffix == "":
            figures.update(_compiled_share(rot, pc, settings, op, repeat))
    return figures


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args(argv)
    fig = run(args.repeat)
    if args.json:
        print(json.dumps(fig))
        return 0
    import os

    print(f"coaxrotor BEMT benchmark ({os.cpu_count()} CPUs, numba threads: {__import__('numba').get_num_threads()})")
    units = {"us": "us", "per_s": "/s"}
    for k, v in fig.items():
        unit = "solves/s" if "per_s" in k else "us"
        print(f"  {k:28s} {v:12.1f} {unit}")
    print("floors (issue 10): single_solve_us <= 40, single_solve_swirl_us <= 2 x single_solve_us, "
          "coaxial_trim_us <= 400, batch_coaxial_per_s >= 55000; *_table within 2x of these")
    return 0


if __name__ == "__main__":
    sys.exit(main())
