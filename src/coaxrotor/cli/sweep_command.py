"""`coaxrotor sweep SWEEP.toml --out DIR`: design-space sweeps in chunks, on Dask, into a zarr store.

The sweep file names a base case file and axes over its parameters (:mod:`coaxrotor.sweep.spec`).
The default scheduler is a local Dask cluster (one worker per CPU, nothing to configure);
``--scheduler tcp://HOST:8786`` uses a running dask.distributed scheduler, ``--scheduler
synchronous`` runs in this process. Results stream to ``DIR/sweep.zarr`` chunk by chunk (open with
``coaxrotor.sweep.open_sweep``); a killed sweep resumes from its finished chunks when run again with
the same ``--out``; ``DIR/summary.json`` and the ``[figure]`` of the sweep file are written at the end.
"""

from __future__ import annotations


def add_parser(sub):
    """Register the ``sweep`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``coaxrotor`` parser.
    """
    p = sub.add_parser("sweep", help="design-space sweep of a case file over axes (grid, LHS, Sobol) on Dask")
    p.add_argument("sweep", help="sweep file (TOML: [sweep] case = ..., [axes], optional [figure])")
    p.add_argument("--out", required=True, help="output folder (sweep.zarr, summary.json, figure); resumed if it "
                   "holds this sweep's store")
    p.add_argument("--scheduler", default=None, help="dask.distributed scheduler address, or 'synchronous' "
                   "(default: a local cluster with one worker per CPU)")
    p.add_argument("--workers", type=int, default=None, help="workers of the local cluster (default: CPUs)")
    p.add_argument("--restart", action="store_true", help="recompute every chunk (default: resume)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args) -> int:
    """`coaxrotor sweep`: run a sweep file into ``--out`` (resuming finished chunks) and print its summary.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``sweep`` (the sweep file), ``out``, ``scheduler``, ``workers``,
        ``restart`` and ``no_progress``.

    Returns
    -------
    int
        Exit status 0 (a bad sweep file or option raises SweepError: exit status 2).
    """
    from pathlib import Path

    from ..sweep import load_sweep, run_sweep
    from ..sweep.spec import SweepError

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out {out}: exists and is not a folder")
    if args.workers is not None and args.workers < 1:
        raise SweepError(f"--workers {args.workers}: expected a positive number of workers")
    spec = load_sweep(args.sweep)
    summary = run_sweep(spec, out, scheduler=args.scheduler, workers=args.workers, resume=not args.restart,
                        progress=not args.no_progress)
    print(summary.text())
    return 0
