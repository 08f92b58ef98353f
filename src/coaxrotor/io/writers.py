"""Writers that never leave a half-written file: each file is written to a temporary name in the
same folder and renamed into place (os.replace is atomic on POSIX and Windows). Files are created
with the permissions the user's umask gives (0666 & ~umask), like any other program's.

A command's outputs are one set (:class:`OutputSet`): every file is first written as a hidden
temporary (``.NAME.<pid>-<random>.tmp``) in the output folder; when all are written, the previous
manifest ``run.json`` is removed, the files are renamed into place, files the previous manifest
listed that this run did not write are removed, and the new ``run.json`` (the files, their sizes and
SHA-256, the command, the version and the time) is written LAST. A folder whose ``run.json`` is
missing holds no complete set; one that has it holds exactly the files it lists, from one run. The
commit holds an exclusive lock on the folder (POSIX), so concurrent runs into one folder cannot mix
their files; a failed or interrupted run removes its temporaries, and temporaries left by a killed
process (its pid no longer running) are removed by the next run into the folder.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
import json
import hashlib
import os
import re
import secrets
import sys
from pathlib import Path
from typing import Iterable, Sequence

from .. import __version__


def provenance_lines(case_text: str | None = None, extra: dict | None = None) -> list[str]:
    """Return comment lines recording the package version, the time (UTC) and, optionally, the resolved case.

    Parameters
    ----------
    case_text : str, optional
        The resolved case file, quoted line by line under ``# case:``.
    extra : dict, optional
        Further ``# key: value`` lines.

    Returns
    -------
    list of str
        Lines starting with ``#``, without newlines.
    """
    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    lines = [f"# written by coaxrotor {__version__} at {now}"]
    for k, v in (extra or {}).items():
        lines.append(f"# {k}: {v}")
    if case_text:
        lines.append("# case:")
        lines += ["#   " + ln for ln in case_text.splitlines()]
    return lines


def atomic_write_text(path, text: str) -> Path:
    """Write ``text`` as UTF-8 to ``path`` atomically (:func:`atomic_write_bytes`).

    Parameters
    ----------
    path : str or os.PathLike
        The file (its folder is created if needed).
    text : str
        The content.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


MANIFEST = "run.json"
_TMP_RE = re.compile(r"^\..+\.(\d+)-[0-9a-f]{8}\.tmp(\.\w+)?$")


def file_mode() -> int:
    """Return the mode a new file gets from the user's umask: 0666 & ~umask."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def _temporary(folder: Path, name: str, suffix: str = "") -> tuple[int, Path]:
    """Create ``.NAME.<pid>-<random>.tmp[suffix]`` in ``folder`` (exclusive), mode from the umask."""
    for _ in range(100):
        tmp = folder / f".{name}.{os.getpid()}-{secrets.token_hex(4)}.tmp{suffix}"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), file_mode())
        except FileExistsError:
            continue
        return fd, tmp
    raise FileExistsError(f"{folder}: cannot create a temporary file for {name}")  # pragma: no cover


def _pid_running(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True  # someone else's process, or cannot tell: keep its files
    return True


def remove_stale_temporaries(folder) -> int:
    """Remove the temporaries (``.NAME.<pid>-<random>.tmp``) left in ``folder`` by processes that no longer run.

    Parameters
    ----------
    folder : str or os.PathLike
        The output folder (nothing happens if it does not exist).

    Returns
    -------
    int
        How many were removed.
    """
    folder = Path(folder)
    n = 0
    if not folder.is_dir():
        return 0
    for p in folder.iterdir():
        m = _TMP_RE.match(p.name)
        if m and not _pid_running(int(m.group(1))):
            try:
                p.unlink()
                n += 1
            except OSError:
                pass
    return n


def atomic_write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to a temporary file in the same folder, then rename it into place.

    Parameters
    ----------
    path : str or os.PathLike
        The file (its folder is created if needed).
    data : bytes
        The content.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _temporary(path.parent, path.name)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def check_output_folder(path, what: str = "--out") -> Path:
    """Check, before any computation, that ``path`` can be an output folder.

    It must not be an existing file and must lie under a writable existing folder; otherwise
    :class:`OutputError` (a one-line message) is raised.

    Parameters
    ----------
    path : str or os.PathLike
        The output folder (it need not exist yet).
    what : str, optional
        How the messages name it (default ``"--out"``).

    Returns
    -------
    pathlib.Path
        ``path`` as a Path.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputError(f"{what} {path}: exists and is not a folder")
    p = path
    while not p.exists():
        if p.parent == p:
            break
        p = p.parent
    if p.exists() and not p.is_dir():
        raise OutputError(f"{what} {path}: {p} is a file, not a folder")
    if p.exists() and not os.access(p, os.W_OK | os.X_OK):
        raise OutputError(f"{what} {path}: {p} is not writable")
    return path


class OutputError(OSError):
    """An output folder that cannot be used (an existing file, not writable)."""


class _FolderLock:
    """An exclusive lock on a folder (flock on the folder itself; a no-op where unsupported)."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.fd = None

    def __enter__(self):
        try:
            import fcntl

            self.fd = os.open(self.folder, os.O_RDONLY)
            fcntl.flock(self.fd, fcntl.LOCK_EX)
        except (ImportError, OSError):
            if self.fd is not None:
                os.close(self.fd)
            self.fd = None
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            import fcntl

            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
            self.fd = None
        return False


class OutputSet:
    """The output files of one run, written as temporaries and committed together with a manifest.

    The manifest (``run.json``) is written last; see the module docstring. Use as a context manager:
    leaving it with an exception (an error, Ctrl-C, a SIGTERM turned into SystemExit) removes the
    temporaries and, if this set created the folder and it is empty, the folder.

    >>> with OutputSet(out, "run") as s:
    ...     s.add_text("points.csv", text)
    ...     s.add_file("sweep.nc", lambda tmp: ds.to_netcdf(tmp))
    ...     s.commit()

    Parameters
    ----------
    folder : str or os.PathLike
        The output folder (created on the first file).
    command : str
        The command that writes the set, recorded in the manifest.
    info : dict, optional
        Further manifest entries (JSON-serialisable).
    """

    def __init__(self, folder, command: str, info: dict | None = None):
        self.folder = Path(folder)
        self.command = command
        self.info = dict(info or {})
        self.staged: dict[str, Path] = {}
        self.digests: dict[str, str] = {}
        self.created_folder = False
        self.committed = False

    def _prepare(self):
        if not self.folder.exists():
            self.folder.mkdir(parents=True, exist_ok=True)
            self.created_folder = True
        remove_stale_temporaries(self.folder)

    def _check_name(self, name: str):
        if name == MANIFEST or "/" in name or "\\" in name or name.startswith("."):
            raise ValueError(f"output file name {name!r}")
        if name in self.staged:
            raise ValueError(f"output file {name!r} added twice")

    def add_bytes(self, name: str, data: bytes) -> None:
        """Stage a file with the given content (written now to a hidden temporary).

        Parameters
        ----------
        name : str
            File name in the folder (no path separators, not hidden, not ``run.json``, not added before).
        data : bytes
            The content.
        """
        self._check_name(name)
        self._prepare()
        fd, tmp = _temporary(self.folder, name)
        self.staged[name] = tmp
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        self.digests[name] = hashlib.sha256(data).hexdigest()

    def add_text(self, name: str, text: str) -> None:
        """Stage a text file, encoded as UTF-8 (:meth:`add_bytes`).

        Parameters
        ----------
        name : str
            File name in the folder.
        text : str
            The content.
        """
        self.add_bytes(name, text.encode("utf-8"))

    def add_file(self, name: str, write) -> None:
        """Stage a file written by a library writer.

        Parameters
        ----------
        name : str
            File name in the folder.
        write : callable
            ``write(tmp_path)`` writes the file; the temporary keeps the name's suffix (``.tmp.vtp``) for
            writers that pick the format from it. If it returns another existing path, that file is
            moved onto the temporary.
        """
        self._check_name(name)
        self._prepare()
        fd, tmp = _temporary(self.folder, name, Path(name).suffix)
        os.close(fd)
        self.staged[name] = tmp
        written = write(tmp)
        if isinstance(written, (str, os.PathLike)) and Path(written) != tmp and Path(written).exists():
            os.replace(written, tmp)
        os.chmod(tmp, file_mode())
        h = hashlib.sha256()
        with open(tmp, "rb") as fh:
            for chunk in iter(lambda: fh.read(1 << 20), b""):
                h.update(chunk)
        self.digests[name] = h.hexdigest()

    def commit(self) -> list[Path]:
        """Rename every staged file into place and write the manifest last (under the folder lock).

        Files the previous manifest listed that this set did not write are removed.

        Returns
        -------
        list of pathlib.Path
            The files written (the manifest not included).
        """
        self._prepare()
        now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
        manifest_path = self.folder / MANIFEST
        with _FolderLock(self.folder):
            old = []
            try:
                old = [f["name"] for f in json.loads(manifest_path.read_text(encoding="utf-8")).get("files", [])]
            except (OSError, ValueError, TypeError, AttributeError, KeyError):
                old = []
            if manifest_path.exists():
                manifest_path.unlink()
            out = []
            files = []
            for name, tmp in self.staged.items():
                target = self.folder / name
                size = tmp.stat().st_size
                os.replace(tmp, target)
                out.append(target)
                files.append({"name": name, "bytes": size, "sha256": self.digests[name]})
            for name in old:
                if isinstance(name, str) and name not in self.staged and "/" not in name and name != MANIFEST:
                    try:
                        (self.folder / name).unlink()
                    except OSError:
                        pass
            doc = {"coaxrotor_version": __version__, "command": self.command, "written_at": now,
                   "complete": True, **self.info, "files": files}
            atomic_write_text(manifest_path, json.dumps(doc, indent=1) + "\n")
        self.committed = True
        self.staged = {}
        return out

    def abort(self) -> None:
        """Remove the staged temporaries (and the folder, if this set created it and it is empty)."""
        for tmp in self.staged.values():
            try:
                tmp.unlink()
            except OSError:
                pass
        self.staged = {}
        if self.created_folder:
            try:
                self.folder.rmdir()  # only if empty
            except OSError:
                pass

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if not self.committed:
            self.abort()
        return False


def csv_text(header: Sequence[str], rows: Iterable[Sequence], comments: Sequence[str] = ()) -> str:
    """Return a CSV table as text: comment lines, the header, then the rows.

    Floats are written as the shortest repr that round-trips (NaN as ``nan``).

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of sequence
        The rows.
    comments : sequence of str, optional
        Lines written first (e.g. :func:`provenance_lines`).

    Returns
    -------
    str
    """
    buf = io.StringIO()
    for c in comments:
        buf.write(c.rstrip("\n") + "\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in rows:
        w.writerow([_fmt(v) for v in row])
    return buf.getvalue()


def _fmt(v):
    """Numbers as the shortest repr that round-trips (numpy scalars included), NaN as 'nan'."""
    import numpy as np

    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return repr(v) if v == v else "nan"
    if isinstance(v, np.integer):
        return str(int(v))
    return v


def write_csv(path, header, rows, comments=()) -> Path:
    """Write a CSV table atomically (:func:`csv_text`).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    header : sequence of str
        Column names.
    rows : iterable of sequence
        The rows.
    comments : sequence of str, optional
        Lines written first.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return atomic_write_text(path, csv_text(header, rows, comments))


def write_json(path, obj) -> Path:
    """Write ``obj`` as indented JSON atomically (numpy scalars as floats).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    obj : object
        JSON-serialisable data.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return atomic_write_text(path, json.dumps(obj, indent=2, default=float) + "\n")


def figure_png(fig) -> bytes:
    """Return a matplotlib figure rendered as PNG bytes (130 dpi, tight bounding box).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=130, bbox_inches="tight")
    return buf.getvalue()


def save_figure(fig, path) -> Path:
    """Render a matplotlib figure to PNG bytes, then write them atomically.

    Inside a :class:`BackgroundFigures` block the figure is handed (pickled) to its helper process,
    which renders and writes it while the caller goes on; the file then exists once the block has
    ended (a figure that cannot be pickled is rendered here, as outside a block).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        The PNG file.

    Returns
    -------
    pathlib.Path
        The path written (or being written by the block's helper).
    """
    if _BACKGROUND is not None and _BACKGROUND.submit(fig, path):
        return Path(path)
    return atomic_write_bytes(path, figure_png(fig))


def _render_figure_file(payload: bytes, path: str) -> str:
    """Helper process of :class:`BackgroundFigures`: unpickle a figure, render it as
    :func:`figure_png` does and write it atomically. Returns the path written."""
    import pickle

    import matplotlib

    matplotlib.use("Agg", force=False)
    fig = pickle.loads(payload)
    atomic_write_bytes(path, figure_png(fig))
    return path


def _ignore_interrupts() -> None:
    """Initializer of the helper process of :class:`BackgroundFigures`: Ctrl-C reaches the whole
    process group, and only the parent answers it (one line, then the helper is shut down); a
    SIGTERM ends the helper at once (not the parent's unwinding handler, which the fork copied)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


_BACKGROUND: "BackgroundFigures | None" = None


class BackgroundFigures:
    """Render the figures saved inside the block in one helper process, beside the computation.

    A figure's PNG (matplotlib's Agg renderer, text layout and the tight bounding box, about 0.4 s
    a figure) is work that does not need the studies' results once the figure is built; a second
    core can do it while the first computes the next study. :func:`save_figure` pickles the figure
    (about 10 ms; the rendering is byte for byte the same as in the caller's process) and queues
    it; leaving the block waits for every figure and raises the first failure (an exception inside
    the block cancels the figures not yet rendered and removes nothing: the caller's staging
    cleans up). The helper is forked when the block starts, before the studies start compiled
    threads (a spawned one would re-import the caller's main script); where fork is not the
    platform's safe default (macOS, Windows), on a machine with one CPU, or with
    ``enabled=False``, the block renders inline.

    Parameters
    ----------
    enabled : bool, optional
        Use the helper process (default True where more than one CPU is available).
    """

    def __init__(self, enabled: bool | None = None):
        on_linux = sys.platform.startswith("linux")
        if enabled is None:
            enabled = on_linux and len(os.sched_getaffinity(0)) > 1
        self.enabled = bool(enabled) and on_linux
        self._pool = None
        self._futures: list = []
        self._previous = None

    def __enter__(self) -> "BackgroundFigures":
        global _BACKGROUND
        if self.enabled:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self._pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("fork"),
                                             initializer=_ignore_interrupts)
            self._pool.submit(int).result()  # fork the helper now, from this thread alone
        self._previous, _BACKGROUND = _BACKGROUND, self
        return self

    def submit(self, fig, path) -> bool:
        """Queue ``fig`` for ``path``.

        Parameters
        ----------
        fig : matplotlib.figure.Figure
            The figure (pickled now: later changes to it do not reach the file).
        path : str or os.PathLike
            The PNG file.

        Returns
        -------
        bool
            True when queued; False (the caller renders it) where there is no helper or the figure
            cannot be pickled.
        """
        if self._pool is None:
            return False
        import pickle

        try:
            payload = pickle.dumps(fig)
        except Exception:  # e.g. a lambda in a formatter
            return False
        self._futures.append(self._pool.submit(_render_figure_file, payload, str(path)))
        return True

    def __exit__(self, exc_type, exc, tb) -> None:
        global _BACKGROUND
        _BACKGROUND = self._previous
        if self._pool is None:
            return
        try:
            if exc_type is None:
                for future in self._futures:
                    future.result()  # the first failure is raised here
        finally:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
