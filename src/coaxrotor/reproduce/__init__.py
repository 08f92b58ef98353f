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
import multiprocessing
import os
import queue as queue_module
import re
import shutil
import signal
import tempfile
import time
import warnings
from pathlib import Path
from typing import Callable

from ..bemt import BEMTSettings
from ..bemt.kernels import ignore_inlined_scope_check
from ..io.writers import OutputSet, _pid_running
from . import design, fvm, propeller
from .bemt import figs_4_5, figs_6_7_20_21_22, fig_8, stall_sweep, table_1, validation_table
from .report import Item, Report, relative_name, write_index

# the figure groups run after the BEMT studies, in this order: (name in the index, entry point
# (out_dir: Path, quick: bool) -> list of dicts with keys figure, title, caption, png, csv)
STUDIES: tuple[tuple[str, Callable], ...] = (("free-vortex wake", fvm.reproduce_figures),
                                             ("optimum design", design.reproduce_figures),
                                             ("propellers in axial flight", propeller.reproduce_figures))


# the study group that runs in a second process beside the others (reproduce(processes=2)): the
# longest one, whose compiled sums are most of a warm reproduce
SEPARATE_STUDY = "free-vortex wake"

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
              include_extras: bool = True, processes: int = 1) -> Report:
    """Run every study and write the outputs into ``out_dir``; returns the report (items and notes).

    ``quick`` runs the shorter grids of the expensive studies; ``progress`` receives one line per
    finished group; ``include_extras`` False runs only the BEMT studies (Table 1, Figs. 4-8, 20-22,
    the stall sweep and the validation table).

    The outputs are one set (:class:`coaxrotor.io.writers.OutputSet`): the studies write into a
    hidden staging folder inside ``out_dir`` (``.reproduce.<pid>-<random>.staging``), and only when
    every study has finished are the files moved into place together, the manifest ``run.json``
    written last. An error or an interrupt (Ctrl-C, SIGTERM) leaves the previous set as it was; the
    staging folder of a killed run is removed by the next run into the folder.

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
    processes : int, optional
        1 (default): every study in this process, one after the other. 2: the free-wake figures
        (:data:`SEPARATE_STUDY`) in a second process while this one runs the others (the same
        outputs). Measured on the 2-core development machine (2026-12-18): 2 processes took a
        first reproduce on an empty numba cache from 212-223 s to 191 s (the compiling is split),
        but a warm one from 121 s to 152 s (both processes' compiled sums want both cores, and
        their idle OpenMP threads spin), so the default stays 1.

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
    try:
        rep = _run_studies(staging, quick, progress, include_extras, int(processes) >= 2)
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


def _run_study(fn, out: Path, quick: bool):
    """One study group: (its figure dicts, the distinct warnings it raised, seconds)."""
    t0 = time.perf_counter()
    with recording_warnings() as caught:
        items = fn(out, quick=quick)
    return items, sorted({str(w.message) for w in caught}), time.perf_counter() - t0


def _study_process(fn, out: str, quick: bool, results) -> None:
    """Entry point of the second process (:data:`SEPARATE_STUDY`): runs the study group ``fn``
    (a module-level function, pickled by reference) into ``out`` and puts ("ok", items, warnings,
    seconds) or ("error", message) on ``results``. Ctrl-C is left to the parent, which ends this
    process."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        results.put(("ok",) + _run_study(fn, Path(out), quick))
    except BaseException as exc:  # reported by the parent, which raises it
        results.put(("error", f"{type(exc).__name__}: {exc}"))


class _SeparateStudy:
    """The study group :data:`SEPARATE_STUDY` running in a spawned process (started on
    construction); :meth:`result` waits for it, :meth:`stop` ends it (an interrupt, an error)."""

    def __init__(self, fn, out: Path, quick: bool):
        ctx = multiprocessing.get_context("spawn")
        self.results = ctx.Queue()
        self.process = ctx.Process(target=_study_process, args=(fn, str(out), quick, self.results),
                                   name="coaxrotor-reproduce-fvm", daemon=True)
        self.process.start()

    def result(self):
        """(items, warnings, seconds) of the study; raises RuntimeError if it failed or died."""
        while True:
            try:
                msg = self.results.get(timeout=1.0)
                break
            except queue_module.Empty:
                if not self.process.is_alive():
                    raise RuntimeError(f"reproduce: the process of the {SEPARATE_STUDY} figures ended "
                                       f"(exit status {self.process.exitcode}) without a result") from None
        self.process.join()
        if msg[0] != "ok":
            raise RuntimeError(f"reproduce: {SEPARATE_STUDY} figures: {msg[1]}")
        return msg[1:]

    def stop(self) -> None:
        """End the process if it still runs."""
        if self.process.is_alive():
            self.process.terminate()
        self.process.join()


def _run_studies(out: Path, quick: bool, progress, include_extras: bool, separate: bool = False) -> Report:
    """Every study, writing into ``out``, then the index page; returns the report. ``separate``:
    the :data:`SEPARATE_STUDY` group runs in a second process meanwhile."""
    rep = Report(out)
    settings = BEMTSettings()
    studies = dict(STUDIES)
    other = _SeparateStudy(studies[SEPARATE_STUDY], out, quick) if (separate and include_extras
                                                                   and SEPARATE_STUDY in studies) else None
    try:
        steps = [("Table 1", lambda: table_1(rep)), ("Figs. 4-5", lambda: figs_4_5(rep)),
                 ("Figs. 6-7, 20-22", lambda: figs_6_7_20_21_22(rep, settings)),
                 ("Fig. 8", lambda: fig_8(rep, settings)), ("stall sweep", lambda: stall_sweep(rep, settings)),
                 ("validation table", lambda: validation_table(rep, settings))]
        for name, fn in steps:
            t0 = time.perf_counter()
            fn()
            if progress:
                progress(f"{name}: done in {time.perf_counter() - t0:.1f} s")
        done = {}

        def finished(name, result, where=""):
            done[name] = result
            if progress:
                distinct, seconds = result[1], result[2]
                progress(f"{name}: done in {seconds:.1f} s{where}"
                         + (f" ({len(distinct)} warning(s), listed in the index)" if distinct else ""))

        for name, fn in STUDIES if include_extras else ():
            if other is None or name != SEPARATE_STUDY:
                finished(name, _run_study(fn, out, quick))
        if other is not None:
            finished(SEPARATE_STUDY, other.result(), " (in a second process)")
    finally:
        if other is not None:
            other.stop()
    for name, _ in STUDIES if include_extras else ():
        items, distinct, _ = done[name]
        for d in items:
            rep.add(Item(d.get("figure", name), d.get("title", name), d.get("caption", ""),
                         png=relative_name(out, d.get("png")), csv=relative_name(out, d.get("csv"))))
        if not items:
            rep.notes.append(f"{name}: no figures written (the study found none of its input data; "
                             "e.g. shared/validation/reference beside the repository)")
        for msg in distinct:
            rep.notes.append(f"{name}: warning: {msg}")
    write_index(rep)
    return rep


__all__ = ["Item", "Report", "SEPARATE_STUDY", "STUDIES", "fig_8", "figs_4_5", "figs_6_7_20_21_22", "reproduce", "stall_sweep",
           "table_1", "validation_table", "write_index"]
