"""What every subcommand of the `coaxrotor` command shares: the one-line user error, the exit
statuses and the output-folder rule. :mod:`coaxrotor.cli.main` and the subcommand modules import
it; it imports none of them."""

from __future__ import annotations

from pathlib import Path

EXIT_USAGE = 2  # an error the user can fix: one line on stderr, nothing written
EXIT_INTERRUPTED = 130  # Ctrl-C (SIGTERM exits 128 + 15)


class UserError(Exception):
    """An error to report in one line."""


def output_folder(args_out, case_path, suffix: str = "") -> Path:
    """The output folder (``--out`` or the case file's name without .toml, plus ``suffix``),
    checked before any computation.

    Parameters
    ----------
    args_out : str or None
        The ``--out`` option (None or empty: derived from ``case_path``).
    case_path : str or path-like
        The case file.
    suffix : str, optional
        Appended to the case file's stem ("_fvm", "_design").

    Returns
    -------
    pathlib.Path
        The folder, checked usable (:func:`coaxrotor.io.writers.check_output_folder`; UserError otherwise).
    """
    from ..io.writers import check_output_folder

    p = Path(case_path)
    out = Path(args_out) if args_out else p.with_name(p.stem + suffix)
    return check_output_folder(out)


def progress_bar_callback(bar):
    """A free-wake ``progress(fraction, text)`` callback (``coaxrotor.fvm.solver.Progress``) that
    moves the tqdm ``bar`` (total 1000) and shows the text; serves ``coaxrotor fvm`` and
    ``coaxrotor validate --model fvm``.

    Parameters
    ----------
    bar : tqdm.tqdm
        The bar (``total=1000``).

    Returns
    -------
    callable
        ``progress(fraction, text)``.
    """
    def progress(fraction, text):
        bar.n = int(1000 * min(max(fraction, 0.0), 1.0))
        bar.set_postfix_str(text[:60])
        bar.refresh()

    return progress

