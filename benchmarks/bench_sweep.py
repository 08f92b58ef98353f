"""Design-space sweep throughput: torque-balanced coaxial trims through Dask against the
single-process run of the same chunks, plus the large sweeps of the issue.

    python benchmarks/bench_sweep.py [--json] [--points N] [--workers W] [--large]

Figures:
  sweep_points_per_s     torque-balanced coaxial trims per second through a local Dask cluster
                         (W single-threaded worker processes; the cluster started and warmed up
                         before timing; its start is reported as cluster_start_s)
  batch_points_per_s     the same points evaluated in this process, chunk by chunk (no Dask)
  overhead_vs_batch      Dask time over single-process time on the same points (below 1 where the
                         workers use more cores than the single process)
  per_task_overhead_ms   fixed cost of one chunk through Dask: one-point chunks (store writes of every
                         output included) timed through Dask x workers, minus their single-process
                         time, per chunk
  scheduler_task_ms      the scheduler alone: 2,000 no-op tasks through the cluster, per task x workers
  --large: a 10^6-point fixed-collective sweep and a 10^5-point trimmed sweep, wall time and peak
  memory of this process (the driver; workers are separate processes).
Results are bit-identical between the two schedulers (checked here).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

BASE = """
[case]
name = "bench sweep base (Harrington rotor 1 like)"
type = "coaxial"
[blade]
radius = 7.62
n_blades = 2
chord = 0.1667
twist_deg = 0.0
root_cutout = 0.133
[upper]
[lower]
[coaxial]
separation = 0.71
wake_contraction = 0.82
[operating]
tip_speed = 152.4
[solver]
n_stations = 100
[run]
mode = "thrust"
CT = [0.005]
"""


def _write(folder: Path, axes: str, evaluate: str, chunk: int, extra: str = "") -> Path:
    (folder / "base.toml").write_text(BASE)
    p = folder / f"sweep_{evaluate}_{chunk}.toml"
    p.write_text(f'[sweep]\ncase = "base.toml"\nevaluate = "{evaluate}"\nchunk_size = {chunk}\n{extra}\n[axes]\n{axes}\n')
    return p


def _noop(x):
    return x


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _same(a, b) -> bool:
    return all(np.array_equal(a[v].values, b[v].values, equal_nan=a[v].dtype.kind == "f") for v in a.data_vars)


def run(points: int, workers: int, large: bool) -> dict:
    from distributed import Client, LocalCluster

    from coaxrotor.sweep import load_sweep, open_sweep, run_sweep

    tmp = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    n_ct = max(2, points // 20)
    axes = f'CT = {{start = 0.003, stop = 0.008, num = {n_ct}}}\n"coaxial.wake_contraction" = {{start = 0.7, stop = 0.95, num = 20}}\n'
    spec = load_sweep(_write(tmp, axes, "torque-balance", 64))
    n = spec.n_points
    # single process (warm: one chunk first, so compilation is not timed)
    run_sweep(spec, tmp / "warm", scheduler="synchronous", progress=False, max_chunks=1, figure=False)
    t0 = time.perf_counter()
    run_sweep(spec, tmp / "sync", scheduler="synchronous", progress=False, figure=False)
    t_sync = time.perf_counter() - t0
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    client = Client(cluster)
    t_start = time.perf_counter() - t0
    try:
        run_sweep(spec, tmp / "dwarm", client=client, progress=False, max_chunks=2 * workers, figure=False)
        t0 = time.perf_counter()
        run_sweep(spec, tmp / "dask", client=client, progress=False, figure=False)
        t_dask = time.perf_counter() - t0
        identical = _same(open_sweep(tmp / "sync" / "sweep.zarr"), open_sweep(tmp / "dask" / "sweep.zarr"))
        # per-task overhead: one-point chunks, fixed collective (tiny work per task)
        tiny = load_sweep(_write(tmp, 'collective_deg = {start = 4.0, stop = 10.0, num = 200}', "fixed-collective", 1))
        run_sweep(tiny, tmp / "tw", scheduler="synchronous", progress=False, max_chunks=2, figure=False)
        t0 = time.perf_counter()
        run_sweep(tiny, tmp / "ts", scheduler="synchronous", progress=False, figure=False)
        t_tiny_sync = time.perf_counter() - t0
        t0 = time.perf_counter()
        run_sweep(tiny, tmp / "td", client=client, progress=False, figure=False)
        t_tiny_dask = time.perf_counter() - t0
        futs = client.map(_noop, range(200), pure=False)
        client.gather(futs)
        t0 = time.perf_counter()
        futs = client.map(_noop, range(200, 2200), pure=False)
        client.gather(futs)
        t_noop = time.perf_counter() - t0
        figures = {
            "sweep_points": n,
            "workers": workers,
            "cpus": os.cpu_count(),
            "cluster_start_s": round(t_start, 2),
            "sweep_points_per_s": n / t_dask,
            "batch_points_per_s": n / t_sync,
            "overhead_vs_batch": t_dask / t_sync,
            "per_task_overhead_ms": 1e3 * (t_tiny_dask * workers - t_tiny_sync) / tiny.n_chunks,
            "scheduler_task_ms": 1e3 * t_noop * workers / 2000,
            "bit_identical": identical,
        }
        if large:
            big = load_sweep(_write(tmp, 'collective_deg = {start = 2.0, stop = 12.0, num = 1000}\n'
                                         'collective_lower_deg = {start = 2.0, stop = 14.0, num = 1000}',
                                    "fixed-collective", 20000))
            t0 = time.perf_counter()
            run_sweep(big, tmp / "big", client=client, progress=False, figure=False)
            figures["fixed_collective_1e6_wall_s"] = time.perf_counter() - t0
            figures["fixed_collective_1e6_driver_peak_mb"] = _peak_mb()
            trims = load_sweep(_write(tmp, 'CT = {start = 0.003, stop = 0.008, num = 1000}\n'
                                           '"coaxial.wake_contraction" = {start = 0.7, stop = 0.95, num = 100}',
                                      "torque-balance", 500))
            t0 = time.perf_counter()
            run_sweep(trims, tmp / "trims", client=client, progress=False, figure=False)
            figures["trimmed_1e5_wall_s"] = time.perf_counter() - t0
            figures["trimmed_1e5_driver_peak_mb"] = _peak_mb()
    finally:
        client.close()
        cluster.close()
    return figures


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--points", type=int, default=2000, help="points of the timed trimmed sweep (about)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--large", action="store_true", help="also the 10^6 fixed-collective and 10^5 trimmed sweeps")
    args = ap.parse_args(argv)
    figures = run(args.points, args.workers, args.large)
    if args.json:
        print(json.dumps(figures))
    else:
        for k, v in figures.items():
            print(f"{k:38s} {v:.4g}" if isinstance(v, float) else f"{k:38s} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
