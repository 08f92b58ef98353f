"""`coaxrotor reproduce`: the paper's tables and figures from the package alone.

Writes into one output folder: Table 1 (CSV and Markdown), Figs. 4-8 and 20-22 as PNG with the
data behind each as CSV, the validation error table against Harrington's measurements
(:mod:`.bemt`), the free-vortex-wake figures (:mod:`.fvm`), the design studies (:mod:`.design`), the
propeller studies (:mod:`.propeller`) and an index page (index.md and index.html, :mod:`.report`)
that shows them all. Each module is one group of figures; nothing in the physics packages imports
this package. The files are written as one set with a manifest, ``run.json`` (:func:`reproduce`).
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Callable

from ..bemt import BEMTSettings
from ..bemt.kernels import ignore_inlined_scope_check
from ..io.writers import BackgroundFigures, OutputSet, _pid_running
from . import design, fvm, propeller
from .bemt import figs_4_5, figs_6_7_20_21_22, fig_8, stall_sweep, table_1, validation_table
from .report import Item, Report, relative_name, write_index

# the figure groups run after the BEMT studies, in this order: (name in the index, entry point
# (out_dir: Path, quick: bool) -> list of dicts with keys figure, title, caption, png, csv)
STUDIES: tuple[tuple[str, Callable], ...] = (("free-vortex wake", fvm.reproduce_figures),
                                             ("optimum design", design.reproduce_figures),
                                             ("propellers in axial flight", propeller.reproduce_figures))


_STAGING_RE = re.compile(r"^\.reproduce\.(\d+)-.+\.staging$")


@contextlib.contextmanager
def recording_warnings():
    """Record every warning a study raises (for the index), except the compiler's note on the IR
    it inlines, which a study on an empty numba cache would otherwise list
    (``bemt.kernels.ignore_inlined_scope_check``).

    Yields
    ------
    list of warnings.WarningMessage
        The warnings recorded.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ignore_inlined_scope_check()
        yield caught


def reproduce(out_dir, quick: bool = True, progress: Callable[[str], None] | None = None,
              include_extras: bool = True) -> Report:
    """Run every study and write the outputs into ``out_dir``; returns the report (items and notes).

    ``quick`` runs the shorter grids of the expensive studies; ``progress`` receives one line per
    finished group; ``include_extras`` False runs only the BEMT studies (Table 1, Figs. 4-8, 20-22,
    the stall sweep and the validation table).

    The outputs are one set (:class:`coaxrotor.io.writers.OutputSet`): the studies write into a
    hidden staging folder inside ``out_dir`` (``.reproduce.<pid>-<random>.staging``), and only when
    every study has finished (and the figures, which a helper process renders beside the studies
    where the machine has a second CPU: :class:`coaxrotor.io.writers.BackgroundFigures`) are the
    files moved into place together, the manifest ``run.json`` written last. An error or an
    interrupt (Ctrl-C, SIGTERM) leaves the previous set as it was; the staging folder of a killed
    run is removed by the next run into the folder.

    Parameters
    ----------
    out_dir : str or path-like
        The output folder (created if missing; removed again if nothing was committed).
    quick : bool, optional
        The shorter grids of the expensive studies (the CLI's default; ``--full``: False).
    progress : callable, optional
        Receives one line (str) per finished group (None: silent).
    include_extras : bool, optional
        Also the free-wake, design and propeller studies (:data:`STUDIES`); False: only the BEMT
        studies.

    Returns
    -------
    Report
        The items written (in index order) and the summary notes, ``out`` set to ``out_dir``.
    """
    out = Path(out_dir)
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    _remove_stale_staging(out)
    staging = Path(tempfile.mkdtemp(prefix=f".reproduce.{os.getpid()}-", suffix=".staging", dir=out))
    # both helper processes are forked while this process has one thread: the studies beside
    # the free wake first (they render their own figures), then the figure helper
    beside = _StudiesBeside.start(staging, quick, progress) if include_extras else None
    try:
        with contextlib.ExitStack() as stack:
            if beside is not None:
                stack.enter_context(beside)  # ended on any way out
            with BackgroundFigures():  # the PNGs are rendered in a helper process beside the studies
                if beside is not None:
                    beside.listen()
                rep = _run_studies(staging, quick, progress, include_extras, beside)
        with OutputSet(out, "reproduce", {"quick": quick, "include_extras": include_extras}) as outputs:
            for path in sorted(staging.iterdir()):
                if not path.is_file():
                    raise RuntimeError(f"reproduce: a study wrote {path.name}/, a folder, which an output set "
                                       "cannot hold")
                outputs.add_file(path.name, lambda tmp, path=path: path)  # moved onto the set's temporary
            outputs.commit()
    finally:
        shutil.rmtree(staging, ignore_errors=True)
        if created:
            try:
                out.rmdir()  # only if nothing was committed
            except OSError:
                pass
    rep.out = out
    return rep


def _remove_stale_staging(out: Path) -> None:
    """Remove the staging folders left in ``out`` by reproduce runs whose process no longer runs."""
    for path in out.iterdir():
        m = _STAGING_RE.match(path.name)
        if m and path.is_dir() and not _pid_running(int(m.group(1))):
            shutil.rmtree(path, ignore_errors=True)


def _run_bemt(rep: Report, progress) -> None:
    """Run the BEMT studies into ``rep``, in index order (each looked up when called, so that a test
    may stand in for it)."""
    settings = BEMTSettings()
    steps = [("Table 1", lambda: table_1(rep)), ("Figs. 4-5", lambda: figs_4_5(rep)),
             ("Figs. 6-7, 20-22", lambda: figs_6_7_20_21_22(rep, settings)), ("Fig. 8", lambda: fig_8(rep, settings)),
             ("stall sweep", lambda: stall_sweep(rep, settings)),
             ("validation table", lambda: validation_table(rep, settings))]  # fmt: skip
    for name, fn in steps:
        t0 = time.perf_counter()
        fn()
        if progress:
            progress(f"{name}: done in {time.perf_counter() - t0:.1f} s")


def _run_study(rep: Report, name: str, fn: Callable, quick: bool, progress, label=None, options=None) -> None:
    """Run one of :data:`STUDIES` into ``rep``: its entries, and a note for each distinct warning
    it raised or when it wrote nothing. ``options`` are passed to the study (the free wake's
    ``progress``, a callable that receives a line per part, not shown, and ``parts``); ``label``
    names it in the progress line (default ``name``)."""
    out = rep.out
    t0 = time.perf_counter()
    with recording_warnings() as caught:
        items = fn(out, quick=quick, **(options or {}))
    for d in items:
        rep.add(Item(d.get("figure", name), d.get("title", name), d.get("caption", ""),
                     png=relative_name(out, d.get("png")), csv=relative_name(out, d.get("csv"))))
    if not items:
        rep.notes.append(f"{name}: no figures written (the study found none of its input data; "
                         "e.g. shared/validation/reference beside the repository)")
    distinct = sorted({str(w.message) for w in caught})
    for msg in distinct:
        rep.notes.append(f"{name}: warning: {msg}")
    if progress:
        progress(f"{label or name}: done in {time.perf_counter() - t0:.1f} s"
                 + (f" ({len(distinct)} warning(s), listed in the index)" if distinct else ""))


#: what the forked process of :class:`_StudiesBeside` runs besides the BEMT studies: these parts of
#: the free wake (``fvm.PARTS``) and these of :data:`STUDIES`, chosen to even the two processes'
#: times (warm, 2-core machine: the BEMT studies 19 s, FVM-A 14 s, the design studies 17 s beside
#: the free wake's other parts, 47 s, and the propellers, 6 s)
FVM_PARTS_BESIDE = ("FVM-A",)
STUDIES_BESIDE = ("optimum design",)


def _tasks(beside: bool) -> list[tuple]:
    """The groups one of the two processes runs, as (index in :data:`STUDIES` or -1 for the BEMT
    studies, options of the study, label of its progress line)."""
    name0 = STUDIES[0][0]
    if beside:
        fvm_parts = list(FVM_PARTS_BESIDE)
        tasks = [(-1, None, None), (0, {"parts": fvm_parts}, f"{name0} ({', '.join(fvm_parts)})")]
        return tasks + [(i, {}, None) for i, (name, _) in enumerate(STUDIES) if i and name in STUDIES_BESIDE]
    here = [name for name, _ in fvm.PARTS if name not in FVM_PARTS_BESIDE]
    return [(0, {"parts": here}, None)] + [(i, {}, None) for i, (name, _) in enumerate(STUDIES)
                                           if i and name not in STUDIES_BESIDE]  # fmt: skip


def _run_tasks(tasks, out: Path, quick: bool, progress, step=None) -> list[tuple[int, Report]]:
    """Run ``tasks`` (:func:`_tasks`); returns (study index, report) per task. ``step`` is passed
    to the free wake as its per-part callback."""
    done = []
    for index, options, label in tasks:
        part = Report(out)
        if index < 0:
            _run_bemt(part, progress)
        else:
            name, fn = STUDIES[index]
            opts = dict(options)
            if index == 0 and step is not None:
                opts["progress"] = step
            _run_study(part, name, fn, quick, progress, label=label, options=opts)
        done.append((index, part))
    return done


def _run_studies(out: Path, quick: bool, progress, include_extras: bool, beside=None) -> Report:
    """Every study, writing into ``out``, then the index page; returns the report.

    With ``beside`` (a started :class:`_StudiesBeside`, which the caller ends) part of the extra
    studies runs in that forked process (:func:`_tasks`); the entries are merged in index order
    (the BEMT studies, then :data:`STUDIES` in order, this process's entries of a study before
    those run beside it)."""
    rep = Report(out)
    if beside is None:
        _run_bemt(rep, progress)
        for name, fn in STUDIES if include_extras else ():
            _run_study(rep, name, fn, quick, progress)
    else:
        import numba

        threads = numba.get_num_threads()
        # one core each while both run (threads that wait for each other on a shared core stall
        # for whole time slices), both cores again once the process beside has finished
        numba.set_num_threads(1)

        def step(line):  # called by the free-wake study on this thread between its parts
            if beside.finished():
                numba.set_num_threads(threads)

        try:
            here = _run_tasks(_tasks(False), out, quick, progress, step)
            there = beside.result()
        finally:
            numba.set_num_threads(threads)
        parts = sorted([(index, 0, part) for index, part in here] + [(index, 1, part) for index, part in there],
                       key=lambda t: t[:2])
        for _, _, part in parts:
            rep.items.extend(part.items)
            rep.notes.extend(part.notes)
    write_index(rep)
    return rep


def _beside_possible() -> bool:
    """Whether the studies may run in a forked process: Linux with more than one CPU, this process
    has one thread (a fork copies the others' locks, not the threads) and has not started numba's
    OpenMP threads (a fork would copy a pool the child cannot use)."""
    import threading

    if not sys.platform.startswith("linux") or len(os.sched_getaffinity(0)) < 2 or threading.active_count() > 1:
        return False
    try:
        from numba.np.ufunc import parallel
    except ImportError:  # pragma: no cover - numba is a dependency
        return False
    return not getattr(parallel, "_is_initialized", True)


def _die_with_parent() -> None:
    """Ask Linux to end this (forked) process with SIGTERM when its parent ends (prctl
    PR_SET_PDEATHSIG), so that a killed reproduce leaves no process writing into its staging."""
    import ctypes
    import signal

    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # pragma: no cover - not glibc
        pass


def _beside_main(conn, out: Path, quick: bool) -> None:
    """The forked process of :class:`_StudiesBeside`: runs ``_tasks(True)``; sends ("progress", line)
    per finished group, then ("done", [(study index, report), ...]) or ("error", exception or its
    text)."""
    import signal

    from ..io import writers

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent answers Ctrl-C and ends this process
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent()
    writers._BACKGROUND = None  # forked before the parent's figure helper: render here
    import numba

    numba.set_num_threads(1)  # its compiled loops on one thread: the parent's use both cores
    try:
        def say(line):
            conn.send(("progress", line))

        conn.send(("done", _run_tasks(_tasks(True), out, quick, say)))
    except BaseException as exc:  # noqa: BLE001 - handed to the parent, which raises it
        import traceback

        try:
            conn.send(("error", exc))
        except Exception:  # not picklable: its text
            conn.send(("error", RuntimeError("".join(traceback.format_exception(exc)))))
    finally:
        conn.close()
        os._exit(0)  # no atexit handlers or buffers of the parent's


class _StudiesBeside:
    """One forked process that runs part of reproduce's studies (:func:`_tasks`: the BEMT studies,
    the free wake's wake-length study and the design studies) while the caller runs the rest.

    On the 2-core machine of the README the studies in one process kept about 1.5 cores busy (the
    free wake's Python on one, its Biot-Savart sums on both, the figures in their helper). Both
    processes run numba on one thread each while both run: threads that wait for each other on a
    shared core stall for whole time slices (the free wake on two threads beside this process took
    62 s instead of 49 s); the caller goes back to every thread once this one has finished. Warm,
    measured in one hour: 58 s against 70 s in one process (docs/fvm.md, README). The process is
    forked before the caller's studies start numba's threads (:func:`_beside_possible`, else the
    studies run in the caller, one after the other); it renders its own figures, writes into the
    same staging folder (the groups' file names are distinct), ignores Ctrl-C (the caller ends it)
    and ends with its parent. Its progress lines reach the caller's ``progress`` through a reader
    thread."""

    def __init__(self, process, conn, progress):
        self._process, self._conn, self._progress = process, conn, progress
        self._message = None
        self._reader = None

    def listen(self) -> None:
        """Start the thread that relays the process's messages (after any other fork of the
        caller's: a process with threads is not forked safely)."""
        import threading

        self._reader = threading.Thread(target=self._read, name="reproduce-beside", daemon=True)
        self._reader.start()

    @classmethod
    def start(cls, out: Path, quick: bool, progress) -> "_StudiesBeside | None":
        """Fork the process, or return None where that is not possible (:func:`_beside_possible`)."""
        if not _beside_possible():
            return None
        import multiprocessing

        ctx = multiprocessing.get_context("fork")
        reader, writer = ctx.Pipe(duplex=False)
        process = ctx.Process(target=_beside_main, args=(writer, out, quick), name="reproduce-beside", daemon=True)
        process.start()
        writer.close()
        return cls(process, reader, progress)

    def _read(self) -> None:
        try:
            while True:
                message = self._conn.recv()
                if message[0] == "progress":
                    if self._progress:
                        self._progress(message[1])
                else:
                    self._message = message
                    return
        except (EOFError, OSError):
            return

    def finished(self) -> bool:
        """Whether the process has sent its result (or its error)."""
        return self._message is not None

    def result(self) -> list[tuple[int, Report]]:
        """Wait for the process; returns its (study index, report) per group (:func:`_run_tasks`) or
        raises what it raised."""
        if self._reader is None:
            self.listen()
        self._reader.join()
        self._process.join()
        if self._message is None:
            code = self._process.exitcode
            if code is not None and code < 0:
                # ended by a signal: one sent to the whole process group (a job scheduler's
                # SIGTERM) reaches this process too; give its handler the moment to unwind first
                time.sleep(0.5)
            raise RuntimeError(f"reproduce: the studies beside the free wake ended without a result "
                               f"(exit status {code})")
        if self._message[0] == "error":
            raise self._message[1]
        return self._message[1]

    def __enter__(self) -> "_StudiesBeside":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if self._process.is_alive():  # the caller failed or was interrupted: end the process
            self._process.terminate()
        self._process.join()
        self._conn.close()


__all__ = ["Item", "Report", "STUDIES", "fig_8", "figs_4_5", "figs_6_7_20_21_22", "reproduce", "stall_sweep",
           "table_1", "validation_table", "write_index"]
