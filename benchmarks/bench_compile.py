"""Where first contact's compile time goes: numba compile time per function for one command.

    python benchmarks/bench_compile.py [--top N] [--json] [-- coaxrotor arguments]

Runs ``coaxrotor init case.toml`` and then ``coaxrotor run case.toml`` (or the coaxrotor arguments
given after ``--``) in this process on an empty numba cache (a fresh NUMBA_CACHE_DIR in a temporary
folder), listening to numba's ``numba:compile`` events. Each function's time is EXCLUSIVE of the
functions it compiled on the way (a callee's compile is charged to the callee), so the column sums
to the compile time of the command. Prints the command's wall time, the total compile time and the
``--top`` largest functions (default 30).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time


def profile(cli_args: list[str] | None) -> dict:
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="coaxrotor-compile-cache-")
    from numba.core import event

    per_function: dict[str, float] = {}
    stack: list[list[float]] = []

    class _Listener(event.Listener):
        def on_start(self, ev):
            stack.append([time.perf_counter(), 0.0])

        def on_end(self, ev):
            start, children = stack.pop()
            dt = time.perf_counter() - start
            if stack:
                stack[-1][1] += dt
            fn = ev.data["dispatcher"].py_func
            name = f"{fn.__module__}.{fn.__qualname__}"
            per_function[name] = per_function.get(name, 0.0) + dt - children

    event.register("numba:compile", _Listener())
    from coaxrotor.cli.main import main

    work = tempfile.mkdtemp(prefix="coaxrotor-compile-")
    cwd = os.getcwd()
    os.chdir(work)
    try:
        t0 = time.perf_counter()
        if cli_args:
            rc = main(cli_args)
        else:
            rc = main(["init", "case.toml"]) or main(["run", "case.toml", "--quiet"])
        wall = time.perf_counter() - t0
    finally:
        os.chdir(cwd)
    return {"command": cli_args or ["init + run of the template"], "exit_code": rc, "wall_s": wall,
            "compile_s": sum(per_function.values()),
            "functions": dict(sorted(per_function.items(), key=lambda kv: -kv[1]))}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    cli = argv[argv.index("--") + 1:] if "--" in argv else None
    own = argv[:argv.index("--")] if "--" in argv else argv
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--top", type=int, default=30)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(own)
    fig = profile(cli)
    if args.json:
        print(json.dumps(fig))
        return 0
    print(f"coaxrotor compile profile ({os.cpu_count()} CPUs): {' '.join(fig['command'])}")
    print(f"  wall {fig['wall_s']:.1f} s, of it numba compiling {fig['compile_s']:.1f} s "
          f"({len(fig['functions'])} functions); exit code {fig['exit_code']}")
    for name, s in list(fig["functions"].items())[:args.top]:
        print(f"  {s:6.2f} s  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
