"""First contact: what a new user waits for on a fresh install (issue 14).

    python benchmarks/bench_first_contact.py [--json] [--repeat N] [--skip-reproduce] [--full]

Each command runs in a subprocess of this interpreter (``python -c "coaxrotor.cli.main"``), so it
times exactly what ``coaxrotor ...`` does, start-up and imports included:

  reproduce_cold_s     ``coaxrotor reproduce`` on an empty numba cache (a fresh NUMBA_CACHE_DIR:
                       every kernel the command uses is compiled), writing into a temporary folder
  reproduce_warm_s     the same again on the cache the cold run filled
  run_cold_s           ``coaxrotor init case.toml`` then ``coaxrotor run case.toml`` (the template)
                       on an empty cache; init_s is the init alone
  run_warm_s           the run again on its filled cache
  invalid_s            ``coaxrotor run bad.toml`` of a case with ``radius = "x"`` to its one-line
                       error (exit 2), cold and warm cache

For each, the wall time [s] and the CPU time [s] of the subprocess (user + system, children
included). On a machine shared with other work the CPU time is the steadier figure. The cheap
figures are repeated ``--repeat`` times (each cold one on its own fresh cache) and reported as
min and median; the cold reproduce runs once (``--skip-reproduce`` leaves both reproduce runs
out; ``--full`` times ``reproduce --full`` instead).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = "import sys; from coaxrotor.cli.main import main; sys.exit(main(sys.argv[1:]))"


def _timed(args, cache_dir, cwd):
    """Run ``coaxrotor ARGS`` with NUMBA_CACHE_DIR=cache_dir; returns (wall s, cpu s, exit code, output)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", CLI, *args], cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, proc.returncode, proc.stdout + proc.stderr


def _check(name, rc, output, expected=0):
    if rc != expected:
        raise SystemExit(f"{name}: exit code {rc}, expected {expected}:\n{output[-2000:]}")


def _stats(samples):
    walls = [w for w, _ in samples]
    cpus = [c for _, c in samples]
    return {"wall_min": min(walls), "wall_median": statistics.median(walls),
            "cpu_min": min(cpus), "cpu_median": statistics.median(cpus), "n": len(samples)}


def run(repeat: int = 3, reproduce: bool = True, full: bool = False) -> dict:
    figures = {"cpus": os.cpu_count()}
    with tempfile.TemporaryDirectory(prefix="coaxrotor-first-contact-") as tmp:
        tmp = Path(tmp)
        bad = tmp / "bad.toml"
        run_samples, warm_samples, init_samples, bad_cold, bad_warm = [], [], [], [], []
        for k in range(repeat):
            cache = tmp / f"cache-run-{k}"
            work = tmp / f"run-{k}"
            work.mkdir()
            w0, c0, rc, out = _timed(["init", "case.toml"], cache, work)
            _check("init", rc, out)
            w1, c1, rc, out = _timed(["run", "case.toml", "--out", "results", "--quiet"], cache, work)
            _check("run (cold)", rc, out)
            init_samples.append((w0, c0))
            run_samples.append((w0 + w1, c0 + c1))
            w, c, rc, out = _timed(["run", "case.toml", "--out", "results2", "--quiet"], cache, work)
            _check("run (warm)", rc, out)
            warm_samples.append((w, c))
            if k == 0:
                text = (work / "case.toml").read_text(encoding="utf-8")
                lines = [('radius = "x"' if ln.strip().startswith("radius") and "=" in ln else ln)
                         for ln in text.splitlines()]
                bad.write_text("\n".join(lines) + "\n", encoding="utf-8")
            fresh = tmp / f"cache-bad-{k}"
            for cache_dir, bucket in ((fresh, bad_cold), (cache, bad_warm)):
                w, c, rc, out = _timed(["run", str(bad), "--out", str(tmp / f"bad-out-{k}")], cache_dir, tmp)
                _check("run bad.toml", rc, out, expected=2)
                if len(out.strip().splitlines()) != 1:
                    raise SystemExit(f"run bad.toml: expected a one-line error, got:\n{out}")
                bucket.append((w, c))
                figures["invalid_message"] = out.strip()
        figures["init"] = _stats(init_samples)
        figures["run_cold"] = _stats(run_samples)
        figures["run_warm"] = _stats(warm_samples)
        figures["invalid_cold"] = _stats(bad_cold)
        figures["invalid_warm"] = _stats(bad_warm)
        if reproduce:
            cache = tmp / "cache-reproduce"
            extra = ["--full"] if full else []
            w, c, rc, out = _timed(["reproduce", "--out", str(tmp / "rep-cold"), *extra], cache, tmp)
            _check("reproduce (cold)", rc, out)
            figures["reproduce_cold"] = _stats([(w, c)])
            figures["reproduce_cold_log"] = out.strip().splitlines()[:12]
            w, c, rc, out = _timed(["reproduce", "--out", str(tmp / "rep-warm"), *extra], cache, tmp)
            _check("reproduce (warm)", rc, out)
            figures["reproduce_warm"] = _stats([(w, c)])
            figures["reproduce_command"] = "coaxrotor reproduce" + (" --full" if full else "")
    return figures


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--repeat", type=int, default=3, help="repeats of the cheap figures (default 3)")
    p.add_argument("--skip-reproduce", action="store_true", help="leave out the cold and warm reproduce runs")
    p.add_argument("--full", action="store_true", help="time `reproduce --full` instead of the quick default")
    args = p.parse_args(argv)
    fig = run(max(1, args.repeat), reproduce=not args.skip_reproduce, full=args.full)
    if args.json:
        print(json.dumps(fig))
        return 0
    print(f"coaxrotor first contact ({fig['cpus']} CPUs; wall and CPU = user + system seconds; min / median "
          "of the repeats)")
    labels = [("reproduce_cold", "reproduce, empty numba cache"), ("reproduce_warm", "reproduce, filled cache"),
              ("init", "init case.toml"), ("run_cold", "init + run of the template, empty cache"),
              ("run_warm", "run of the template, filled cache"),
              ("invalid_cold", "run of an invalid case to its error, empty cache"),
              ("invalid_warm", "run of an invalid case to its error, filled cache")]
    for key, label in labels:
        if key in fig:
            s = fig[key]
            print(f"  {label:<52s} wall {s['wall_min']:7.1f} / {s['wall_median']:7.1f} s   "
                  f"cpu {s['cpu_min']:7.1f} / {s['cpu_median']:7.1f} s   (n={s['n']})")
    if "invalid_message" in fig:
        print(f"  the invalid case's error: {fig['invalid_message']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
