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
    try:
        with BackgroundFigures():  # the PNGs are rendered in a helper process beside the studies
            rep = _run_studies(staging, quick, progress, include_extras)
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


def _run_studies(out: Path, quick: bool, progress, include_extras: bool) -> Report:
    """Every study, writing into ``out``, then the index page; returns the report."""
    rep = Report(out)
    settings = BEMTSettings()
    steps = [("Table 1", lambda: table_1(rep)), ("Figs. 4-5", lambda: figs_4_5(rep)),
             ("Figs. 6-7, 20-22", lambda: figs_6_7_20_21_22(rep, settings)), ("Fig. 8", lambda: fig_8(rep, settings)),
             ("stall sweep", lambda: stall_sweep(rep, settings)),
             ("validation table", lambda: validation_table(rep, settings))]
    for name, fn in steps:
        t0 = time.perf_counter()
        fn()
        if progress:
            progress(f"{name}: done in {time.perf_counter() - t0:.1f} s")
    for name, fn in STUDIES if include_extras else ():
        t0 = time.perf_counter()
        with recording_warnings() as caught:
            items = fn(out, quick=quick)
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
            progress(f"{name}: done in {time.perf_counter() - t0:.1f} s"
                     + (f" ({len(distinct)} warning(s), listed in the index)" if distinct else ""))
    write_index(rep)
    return rep


__all__ = ["Item", "Report", "STUDIES", "fig_8", "figs_4_5", "figs_6_7_20_21_22", "reproduce", "stall_sweep",
           "table_1", "validation_table", "write_index"]
