"""Free-vortex wake benchmarks: Biot-Savart throughput and a trimmed coaxial hover.

    python benchmarks/bench_fvm.py            # human-readable figures
    python benchmarks/bench_fvm.py --json     # one JSON object (keys below)
    python benchmarks/bench_fvm.py --quick    # smaller problems (a smoke test)

Keys: ``biot_savart_interactions_per_s`` (segment-point interactions per second of the compiled
CPU kernel, Vatistas core, in the default ``FVMSettings.precision``, median of repeated sums of N
points x N segments; ``biot_savart_double_per_s`` and ``biot_savart_float32_per_s`` give both
precisions), ``biot_savart_single_thread_per_s`` (one thread, the default precision), ``coaxial_hover_trim_s`` (wall time of ``trim_fvm`` for
Harrington coaxial rotor 1 at system CT = 0.004 with torque balance at the default settings: 2 x 2
blades, 4 trailed filaments each, 8 free + 2 far-wake revolutions, 10 deg steps; also under its
earlier name ``coaxial_hover_trim_default_s``), ``coaxial_hover_trim_free10_s`` (the same with 10
revolutions of free wake; before this release ``coaxial_hover_trim_s`` held this one), their
convergence flags and revolution counts, ``cost_growth_exponent`` (k of a fit time ~ N^k of one wake sum with N points and N
segments, the direct sum's 2 expected) with ``cost_growth_segments`` (the N it was measured over,
up to 1e5) and ``cost_growth_times_s``, the machine's CPU count and the numba thread count. No GPU backend exists in this
package; the figures are for the CPU kernel. On a shared machine the timings vary with the load of
the other processes; the median of the repeats is reported.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numba
import numpy as np

from coaxrotor.fvm import FVMSettings, kernels, trim_fvm


def _random_wake(n: int, precision: str, seed: int = 0):
    """Arguments of the Vatistas sum kernel of ``precision`` for n random points and n short segments."""
    rng = np.random.default_rng(seed)
    pts = np.ascontiguousarray(rng.uniform(-1, 1, (3, n)))
    a = np.ascontiguousarray(rng.uniform(-1, 1, (3, n)))
    b = np.ascontiguousarray(a + 0.05 * rng.normal(size=(3, n)))
    g = rng.normal(size=n) / (4 * math.pi)
    p = kernels.core_parameter("vatistas", np.sum((b - a) ** 2, axis=0), np.full(n, 0.01))
    if precision == "single":
        pts, a, b = (np.ascontiguousarray(v, dtype=np.float32) for v in (pts, a, b))
        return (*pts, *a, *b, g.astype(np.float32), p.astype(np.float32)), [np.empty(n, np.float32) for _ in range(3)]
    return (*pts, *a, *b, g, p), [np.empty(n) for _ in range(3)]


def biot_savart_rate(n: int, repeats: int, serial: bool = False, precision: str = "double") -> float:
    """Segment-point interactions per second of the Vatistas sum of ``precision`` (median of ``repeats``
    sums of n points x n segments; ``serial``: the one-thread kernel)."""
    args, out = _random_wake(n, precision)
    if precision == "single":  # the kernels of FVMSettings(precision="single")
        fn = kernels.SINGLE_SUM_KERNELS["vatistas"][1 if serial else 0]
    else:
        fn = (kernels.SERIAL_SUM_KERNELS if serial else kernels.SUM_KERNELS)["vatistas"]
    fn(*args, *out)  # compile / load
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args, *out)
        times.append(time.perf_counter() - t0)
    return n * n / float(np.median(times))


def cost_growth(counts, precision: str):
    """Wall time of one wake sum with as many points as segments (a wake's own velocity) for each
    segment count in ``counts``, and the exponent of a least-squares fit time ~ N^k over them
    (the direct sum is N^2; a tree or multipole sum would approach N log N). Returns
    (exponent, times [s])."""
    fn = kernels.SINGLE_SUM_KERNELS["vatistas"][0] if precision == "single" else kernels.SUM_KERNELS["vatistas"]
    times = []
    for n in counts:
        args, out = _random_wake(n, precision)
        fn(*args, *out)  # compile / load, warm the caches
        reps = max(1, min(7, int(2e9 // (n * n))))
        best = float("inf")
        for _ in range(reps):
            t0 = time.perf_counter()
            fn(*args, *out)
            best = min(best, time.perf_counter() - t0)
        times.append(best)
    exponent = float(np.polyfit(np.log(np.asarray(counts, float)), np.log(times), 1)[0])
    return exponent, times


def coaxial_trim(settings: FVMSettings):
    from coaxrotor.cases.harrington import harrington_rotor, operating_point

    co = harrington_rotor(1, "best")
    op = operating_point(500)
    t0 = time.perf_counter()
    sol = trim_fvm(co, op, 0.004, settings)
    return time.perf_counter() - t0, sol


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--quick", action="store_true", help="smaller problems")
    args = ap.parse_args(argv)
    n = 3000 if args.quick else 8000
    default_precision = FVMSettings().precision
    rates = {prec: biot_savart_rate(n, 3 if args.quick else 7, precision=prec) for prec in ("double", "single")}
    rate = rates[default_precision]
    rate1 = biot_savart_rate(n // 2, 3, serial=True, precision=default_precision)
    out = dict(biot_savart_interactions_per_s=rate, biot_savart_single_thread_per_s=rate1,
               biot_savart_precision=default_precision, biot_savart_double_per_s=rates["double"],
               biot_savart_float32_per_s=rates["single"],
               biot_savart_points=n, wide_vectors=bool(kernels.WIDE_VECTORS),
               cpu_count=os.cpu_count(), numba_threads=numba.get_num_threads())
    counts = (1000, 3000, 10000) if args.quick else (1000, 3000, 10000, 30000, 100000)
    exponent, times = cost_growth(counts, default_precision)
    out.update(cost_growth_exponent=exponent, cost_growth_segments=list(counts), cost_growth_times_s=times,
               cost_growth_method="direct")
    if not args.quick:
        # the issue-11 benchmark: the converged defaults (coaxial_hover_trim_default_s is the same
        # run under its earlier name), then the same trim with 10 revolutions of free wake
        t, sol = coaxial_trim(FVMSettings())
        out.update(coaxial_hover_trim_s=t, coaxial_hover_trim_converged=sol.converged,
                   coaxial_hover_trim_revolutions=sol.n_iterations, coaxial_hover_trim_CP=sol.CP,
                   coaxial_hover_trim_contraction=sol.wake_contraction, coaxial_hover_trim_default_s=t,
                   coaxial_hover_trim_default_converged=sol.converged,
                   coaxial_hover_trim_default_revolutions=sol.n_iterations)
        t2, sol2 = coaxial_trim(FVMSettings(wake_revolutions=10.0, free_wake_revolutions=10.0))
        out.update(coaxial_hover_trim_free10_s=t2, coaxial_hover_trim_free10_converged=sol2.converged,
                   coaxial_hover_trim_free10_revolutions=sol2.n_iterations, coaxial_hover_trim_free10_CP=sol2.CP)
    else:
        t, sol = coaxial_trim(FVMSettings.quick())
        out.update(coaxial_hover_trim_s=t, coaxial_hover_trim_converged=sol.converged,
                   coaxial_hover_trim_revolutions=sol.n_iterations, note="quick settings, not the benchmark case")
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"Biot-Savart (Vatistas core, the default precision: {default_precision}), {n} points x {n} segments, "
          f"{out['numba_threads']} threads: {rate:.3g} interactions/s (one thread: {rate1:.3g}/s; 512-bit vectors "
          f"requested: {out['wide_vectors']}); float64 {rates['double']:.3g}/s, float32 {rates['single']:.3g}/s")
    print(f"Cost growth of the direct sum (as many points as segments, {default_precision} precision): time ~ N^"
          f"{exponent:.2f} over N = {', '.join(f'{n:,}' for n in counts)} "
          f"({', '.join(f'{t:.3g} s' for t in times)}); no tree or multipole sum is built")
    print(f"Trimmed coaxial hover, Harrington rotor 1, CT = 0.004, torque balance "
          f"({'quick settings' if args.quick else 'default settings: 8 free + 2 far-wake revolutions, 10 deg steps'}): "
          f"{t:.1f} s, {sol.n_iterations} revolutions, converged {sol.converged}, CP = {sol.CP:.4e}, "
          f"contraction {sol.wake_contraction:.3f}")
    if not args.quick:
        print(f"Same with 10 revolutions of free wake: {out['coaxial_hover_trim_free10_s']:.1f} s, "
              f"{out['coaxial_hover_trim_free10_revolutions']} revolutions, converged "
              f"{out['coaxial_hover_trim_free10_converged']}, CP = {out['coaxial_hover_trim_free10_CP']:.4e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
