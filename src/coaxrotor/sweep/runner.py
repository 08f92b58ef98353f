"""Run a sweep: chunks scheduled in-process or by Dask, written to a zarr store as they finish.

Schedulers (``scheduler`` of :func:`run_sweep`, ``--scheduler`` of ``coaxrotor sweep``):

* None (default): a local ``dask.distributed`` cluster, one single-threaded worker process per
  CPU (nothing to configure);
* an address such as ``tcp://10.0.0.5:8786``: an existing ``dask.distributed`` scheduler (a cluster);
* ``"synchronous"``: every chunk in this process, in order (no Dask; the reference the Dask runs
  are bit-identical to, and the baseline of ``benchmarks/bench_sweep.py``).

At most ``2 x workers`` chunks are in flight; each task writes its chunk to the store where it runs
(a shared filesystem for a cluster) and returns only its counts; the driver marks the chunk done
after the task has returned, so memory is bounded by the chunk size, the driver's traffic does not
grow with the sweep, and a killed sweep resumes where it stopped (``resume=True``, the default, skips chunks marked done in a store made by the same
sweep; a store of another sweep is refused).
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .engine import OUTPUTS, ChunkResult, evaluate_chunk
from .spec import SweepError, SweepSpec

STORE_NAME = "sweep.zarr"


@dataclass(frozen=True)
class SweepSummary:
    """What a sweep run did: points, failures, time and where the results are.

    Parameters
    ----------
    store : str
        Path of the zarr store.
    n_points : int
        Points of the sweep.
    n_chunks : int
        Chunks of the sweep.
    n_chunks_run : int
        Chunks evaluated by this run.
    n_chunks_skipped : int
        Chunks already done in the store (resumed).
    n_failed : int
        Points that did not converge, in the chunks run.
    wall_s : float
        Wall time of the run [s].
    scheduler : str
        The scheduler used, in words.
    """

    store: str
    n_points: int
    n_chunks: int
    n_chunks_run: int
    n_chunks_skipped: int
    n_failed: int
    wall_s: float
    scheduler: str

    @property
    def points_per_s(self) -> float:
        """Points evaluated per second of wall time (NaN for a zero-time run)."""
        done = self.n_points * (self.n_chunks_run / max(self.n_chunks, 1))
        return done / self.wall_s if self.wall_s > 0 else float("nan")

    def text(self) -> str:
        """Return a one-line summary of the run."""
        return (f"{self.n_points:,} points in {self.n_chunks} chunks ({self.n_chunks_run} run, "
                f"{self.n_chunks_skipped} already done), {self.n_failed:,} failed point(s) in the chunks run, "
                f"{self.wall_s:.1f} s ({self.points_per_s:,.0f} points/s, {self.scheduler}); results in {self.store}")


def _open_store(spec: SweepSpec, path: Path, resume: bool):
    import zarr

    fp = spec.fingerprint()
    if path.exists():
        g = zarr.open_group(str(path), mode="r+")
        if g.attrs.get("fingerprint") != fp:
            raise SweepError(f"{path}: a store of another sweep (fingerprint {g.attrs.get('fingerprint')!r}, this "
                             f"sweep {fp!r}); choose another --out or remove it")
        if not resume:
            g["chunk_done"][:] = False
        return g
    g = zarr.open_group(str(path), mode="w", zarr_format=2)
    n, c = spec.n_points, spec.chunk_size
    for name, (dtype, units, desc) in OUTPUTS.items():
        fill = {"f8": np.nan, "i8": 0, "?": False}.get(dtype, "")
        a = g.create_array(name, shape=(n,), chunks=(c,), dtype=dtype, fill_value=fill)
        a.attrs.update({"_ARRAY_DIMENSIONS": ["point"], "units": units, "description": desc})
    for ax in spec.axes:
        text = ax.values is not None and isinstance(ax.values[0], str)
        a = g.create_array("axis:" + ax.name, shape=(n,), chunks=(c,), dtype="<U64" if text else "f8",
                           fill_value="" if text else np.nan)
        a.attrs.update({"_ARRAY_DIMENSIONS": ["point"], "axis": ax.name})
    # written by the driver only (one writer): one zarr chunk may hold many flags
    done = g.create_array("chunk_done", shape=(spec.n_chunks,), chunks=(max(1, min(spec.n_chunks, 4096)),),
                          dtype="?", fill_value=False)
    done.attrs["_ARRAY_DIMENSIONS"] = ["chunk"]
    g.attrs.update({"fingerprint": fp, "sweep_file": spec.path, "case_file": spec.case_path,
                    "evaluate": spec.evaluate, "sampling": spec.sampling, "shape": list(spec.shape),
                    "axes": [a.name for a in spec.axes], "chunk_size": c, "n_points": n,
                    "grid_values": {a.name: list(a.values) for a in spec.axes} if spec.sampling == "grid" else {},
                    "normalisation": "coefficients on one rotor's disk area and tip speed; CP = CQ"})
    return g


@dataclass(frozen=True)
class ChunkDone:
    """What a task returns to the driver: the chunk's numbers, not its data (written by the task).

    Parameters
    ----------
    index : int
        Chunk number.
    i0 : int
        First point of the chunk.
    i1 : int
        One past its last point.
    n_failed : int
        Points of the chunk that did not converge.
    seconds : float
        Wall time of the evaluation [s].
    """

    index: int
    i0: int
    i1: int
    n_failed: int
    seconds: float


def _write_data(store: str, spec: SweepSpec, res: ChunkResult):
    """Write one chunk's outputs and axis values into the store (arrays chunked like the sweep, so
    tasks writing different chunks never touch the same zarr chunk)."""
    import zarr

    g = zarr.open_group(store, mode="r+")
    sl = slice(res.i0, res.i1)
    for name in OUTPUTS:
        g[name][sl] = res.values[name]
    for name, v in spec.axis_values(res.i0, res.i1).items():
        g["axis:" + name][sl] = v.astype(str) if v.dtype == object else v


def evaluate_and_store(payload, k: int) -> ChunkDone:
    """The task of every scheduler: evaluate chunk ``k`` and write it to the store, where it runs.

    It runs on a worker on a shared filesystem, or in this process; the driver then marks the chunk
    done. Only a few numbers travel back, so the driver's memory and network do not grow with the sweep.

    Parameters
    ----------
    payload : tuple of (SweepSpec, str)
        The sweep and the store's path (scattered once to every worker).
    k : int
        Chunk number.

    Returns
    -------
    ChunkDone
    """
    spec, store = payload
    res = evaluate_chunk(spec, k)
    _write_data(store, spec, res)
    return ChunkDone(res.index, res.i0, res.i1, res.n_failed, res.seconds)


def run_sweep(spec: SweepSpec, out_dir, *, scheduler: str | None = None, workers: int | None = None,
              resume: bool = True, progress: bool = True, max_chunks: int | None = None,
              figure: bool = True, client=None) -> SweepSummary:
    """Evaluate every pending chunk of ``spec`` into ``out_dir/sweep.zarr`` (module docstring).

    Also writes ``summary.json`` and, when the sweep has a ``[figure]`` and every chunk is done, the figure.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    out_dir : str or os.PathLike
        Output folder (created if needed).
    scheduler : str, optional
        None (default): a local Dask cluster; an address ``tcp://host:port``; or ``"synchronous"``.
    workers : int, optional
        Worker processes of a local cluster (default: one per CPU).
    resume : bool, optional
        Skip chunks marked done in a store of the same sweep (default True); False recomputes them.
    progress : bool, optional
        Show a progress bar (default True).
    max_chunks : int, optional
        Stop after that many chunks (a partial run, resumed by the next call).
    figure : bool, optional
        Draw the ``[figure]`` when the sweep is complete (default True).
    client : distributed.Client, optional
        A client to use (and leave open) instead of ``scheduler``.

    Returns
    -------
    SweepSummary
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out {out}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    store = out / STORE_NAME
    g = _open_store(spec, store, resume)
    done = np.asarray(g["chunk_done"][:], dtype=bool)
    pending = [k for k in range(spec.n_chunks) if not done[k]]
    if max_chunks is not None:
        pending = pending[:max_chunks]
    skipped = int(done.sum())
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=sum(spec.chunk_range(k)[1] - spec.chunk_range(k)[0] for k in pending), unit="pt",
                   desc="sweep", smoothing=0.1, dynamic_ncols=True)
    n_failed = 0
    t0 = time.perf_counter()

    def finished(res: ChunkDone):
        nonlocal n_failed
        g["chunk_done"][res.index] = True  # after the task wrote the data: a killed run never marks a chunk it did not write
        n_failed += res.n_failed
        if bar is not None:
            bar.update(res.i1 - res.i0)
            bar.set_postfix(failed=n_failed, refresh=False)

    label = "synchronous"
    try:
        label = _run_dask(spec, store.resolve(), pending, finished, scheduler, workers, client)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - t0
    summary = SweepSummary(str(store), spec.n_points, spec.n_chunks, len(pending), skipped, n_failed, wall, label)
    (out / "summary.json").write_text(json.dumps({**summary.__dict__, "points_per_s": summary.points_per_s},
                                                 indent=2) + "\n")
    if figure and spec.figure and bool(np.all(g["chunk_done"][:])):
        from ..plotting.sweep import plot_sweep

        y = spec.figure.get("y")
        plot_sweep(open_sweep(store), spec.figure["metric"], coordinate_name(spec.figure["x"]),
                   coordinate_name(y) if y else None, out / f"sweep_{spec.figure['metric']}.png")
    return summary


def _run_dask(spec, store, pending, finished, scheduler, workers, client=None) -> str:
    return map_tasks(evaluate_and_store, pending, finished, scheduler=scheduler, workers=workers, client=client,
                     shared=(spec, str(store)))


def map_tasks(fn, items, on_result, *, scheduler=None, workers=None, client=None, shared=None) -> str:
    """The sweep engine's scheduling, for any task: ``fn(shared, item)`` for each item on Dask.

    A local cluster by default, ``scheduler`` an address, or ``client``; at most two tasks per worker
    in flight, ``on_result(result)`` called here as each finishes (in completion order). Serves
    :func:`run_sweep` (chunks) and the optimiser's multi-start
    (:func:`coaxrotor.design.optimize.optimise_multistart`).

    Parameters
    ----------
    fn : callable
        ``fn(shared, item) -> result``, picklable for Dask.
    items : iterable
        The work items.
    on_result : callable
        Called with each result in this process.
    scheduler : str, optional
        None (default): a local cluster; an address; or ``"synchronous"`` (this process, in order).
    workers : int, optional
        Worker processes of a local cluster (default: one per CPU).
    client : distributed.Client, optional
        A client to use (and leave open).
    shared : object, optional
        Data every task receives (scattered once).

    Returns
    -------
    str
        A label of the scheduler used.
    """
    items = list(items)
    if client is None and (scheduler == "synchronous" or not items):
        for it in items:
            on_result(fn(shared, it))
        return "synchronous"
    from distributed import Client, LocalCluster, as_completed

    given = client is not None
    cluster = None
    if given:
        n = workers or max(1, len(client.scheduler_info().get("workers", {})))
        label = f"dask client {client.scheduler.address}, {n} worker(s)"
    elif scheduler is None:
        n = workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
        label = f"dask local cluster, {n} worker(s)"
    else:
        client = Client(scheduler)
        n = workers or max(1, len(client.scheduler_info().get("workers", {})))
        label = f"dask scheduler {scheduler}, {n} worker(s)"
    try:
        window = 2 * n
        queue = list(items)
        shared_f = client.scatter(shared, broadcast=True)
        futures = [client.submit(fn, shared_f, it, pure=False) for it in queue[:window]]
        queue = queue[window:]
        ac = as_completed(futures)
        for fut in ac:
            on_result(fut.result())
            fut.release()
            if queue:
                ac.add(client.submit(fn, shared_f, queue.pop(0), pure=False))
    finally:
        if not given:
            client.close()
        if cluster is not None:
            cluster.close()
    return label


def coordinate_name(axis: str) -> str:
    """Return the Dataset coordinate of an axis.

    The axis name, except ``target_CT`` for the thrust axis CT (beside the computed ``CT``).

    Parameters
    ----------
    axis : str
        The axis name.
    """
    return "target_CT" if axis == "CT" else axis


def open_sweep(path):
    """Open a sweep store as an :class:`xarray.Dataset`.

    A grid sweep has one dimension per axis (named by the axis, coordinates its values), a sampled
    sweep runs along ``point`` with the axes as coordinates; every output carries its units; points
    not yet computed are NaN (``chunks_done`` in the attributes).

    Parameters
    ----------
    path : str or os.PathLike
        The ``sweep.zarr`` store.

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr
    import zarr

    g = zarr.open_group(str(path), mode="r")
    axes = list(g.attrs["axes"])
    shape = tuple(g.attrs["shape"])
    grid = g.attrs["sampling"] == "grid"
    data = {}
    for name in OUTPUTS:
        v = np.asarray(g[name][:])
        attrs = {k: g[name].attrs[k] for k in ("units", "description")}
        dims = tuple(coordinate_name(a) for a in axes) if grid else ("point",)
        data[name] = (dims, v.reshape(shape) if grid else v, attrs)
    coords = {}
    if grid:
        for ax in axes:
            coords[coordinate_name(ax)] = np.asarray(g.attrs["grid_values"][ax])
    else:
        for ax in axes:
            coords[coordinate_name(ax)] = ("point", np.asarray(g["axis:" + ax][:]))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({k: g.attrs[k] for k in ("evaluate", "sampling", "case_file", "sweep_file", "normalisation")})
    ds.attrs["chunks_done"] = int(np.sum(g["chunk_done"][:]))
    ds.attrs["n_chunks"] = int(g["chunk_done"].shape[0])
    return ds
