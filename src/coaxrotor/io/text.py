"""Reading a user's text file with one-line errors (missing, a folder, unreadable, not UTF-8, NUL
bytes): the one reader behind case files and measurement files."""

from __future__ import annotations


def read_user_text(path, error, kind: str, *, encoding: str = "utf-8") -> str:
    """The text of a user's file, or one clear error naming the file.

    Parameters
    ----------
    path : str or os.PathLike
        The file to read.
    error : type[Exception]
        Exception class raised on a problem, called with one message (``CaseError``,
        ``DataFileError``); for a bad byte the message gives its offset, line and column.
    kind : str
        What the file should be, for the messages ("a case file", "a CSV file").
    encoding : str, optional
        Text encoding (default ``"utf-8"``).

    Returns
    -------
    str
        The decoded text (NUL characters are refused).
    """
    path = str(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        raise error(f"{path}: file not found") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not {kind}") from None
    except OSError as e:
        raise error(f"{path}: cannot read the file ({e.strerror})") from None
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise error(f"{path}: not UTF-8 text: byte 0x{data[e.start]:02x} at offset {e.start} (line {line}, "
                    f"column {col}); save the file as UTF-8") from None
    if "\x00" in text:
        off = text.index("\x00")
        raise error(f"{path}: not a text file: a NUL character at offset {off} (line {text.count(chr(10), 0, off) + 1})")
    return text
