"""Input checks shared by the frozen input types.

Every check raises :class:`InputError` (a ``ValueError``) whose message names the field, the value
received and what was expected, so a user reading one line knows what to fix.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class InputError(ValueError):
    """Invalid input: the message names the field, the value and the expectation.

    The message reads ``"<field> = <value>: expected <expected>"``.

    Parameters
    ----------
    field : str
        The field (or case-file key) that is wrong.
    value : object
        The value received (shown shortened when long).
    expected : str
        What was expected, e.g. ``"a positive number"``.
    """

    def __init__(self, field: str, value: Any, expected: str):
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field} = {_show(value)}: expected {expected}")

    @property
    def shown(self) -> str:
        """The value as the message shows it (one short line, also for large objects)."""
        return _show(self.value)


MAX_SHOWN = 160  # characters of a value shown in an error message


def _show(value: Any) -> str:
    if isinstance(value, np.ndarray):
        with np.printoptions(precision=4, threshold=6):
            text = f"array{np.array2string(value, separator=', ')}"
    else:
        text = repr(value)
    text = " ".join(text.split())
    if len(text) > MAX_SHOWN:
        # a large object (a section table, a rotor): its type and the start of its repr are enough
        text = f"{text[:MAX_SHOWN - 40]}... ({type(value).__name__}, {len(text)} characters)"
    return text


def _not_a_real_number(value: Any) -> bool:
    """True for values that float() would accept but that are not real numbers: strings, bytes,
    booleans and complex numbers (so ``radius="3"`` or ``n_blades=True`` is an input error)."""
    if isinstance(value, (str, bytes, bool, np.bool_, complex, np.complexfloating)):
        return True
    if isinstance(value, np.ndarray):
        return value.ndim != 0 or value.dtype.kind not in "iuf"
    return False


def finite_float(field: str, value: Any) -> float:
    """Return ``value`` as a finite float, else raise InputError (strings, booleans and complex refused).

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    """
    if _not_a_real_number(value):
        raise InputError(field, value, "a real number (not a string, boolean or complex)")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InputError(field, value, "a real number") from None
    except OverflowError:
        raise InputError(field, value, "a finite number (too large for a float)") from None
    if not math.isfinite(out):
        raise InputError(field, value, "a finite number (not NaN or infinite)")
    return out


def positive(field: str, value: Any) -> float:
    """Return ``value`` as a finite float > 0, else raise InputError.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    """
    out = finite_float(field, value)
    if out <= 0.0:
        raise InputError(field, value, "a positive number")
    return out


def non_negative(field: str, value: Any) -> float:
    """Return ``value`` as a finite float >= 0, else raise InputError.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    """
    out = finite_float(field, value)
    if out < 0.0:
        raise InputError(field, value, "a number >= 0")
    return out


def in_range(field: str, value: Any, low: float, high: float, *, low_open=False, high_open=False) -> float:
    """Return ``value`` as a finite float inside [low, high], else raise InputError.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    low : float
        Lower bound.
    high : float
        Upper bound.
    low_open : bool, optional
        Exclude ``low`` (default False).
    high_open : bool, optional
        Exclude ``high`` (default False).
    """
    out = finite_float(field, value)
    lo_ok = out > low if low_open else out >= low
    hi_ok = out < high if high_open else out <= high
    if not (lo_ok and hi_ok):
        lb = "(" if low_open else "["
        hb = ")" if high_open else "]"
        raise InputError(field, value, f"a number in {lb}{low:g}, {high:g}{hb}")
    return out


def positive_int(field: str, value: Any, maximum: int | None = None, what: str = "") -> int:
    """Return ``value`` as a whole number >= 1, else raise InputError.

    A float with an integral value (2.0) is returned as the int 2; callers store the returned int.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    maximum : int, optional
        A limit on the size.
    what : str, optional
        Why the limit (quoted in the message).
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and math.isfinite(value) and float(value).is_integer():
            value = int(value)
        else:
            raise InputError(field, value, "a whole number >= 1")
    if value < 1:
        raise InputError(field, value, "a whole number >= 1")
    if maximum is not None and value > maximum:
        raise InputError(field, value, f"at most {maximum:,}" + (f" ({what})" if what else ""))
    return int(value)


def limited(field: str, value: Any, low: float, high: float, unit: str = "", why: str = "") -> float:
    """Return ``value`` as a finite float inside the physical limits [low, high], else raise InputError.

    A value outside can only be a mistake; the message quotes the limits in ``unit`` and says ``why``.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    low : float
        Lower limit.
    high : float
        Upper limit.
    unit : str, optional
        Unit of the limits, for the message.
    why : str, optional
        What the limits are, for the message.
    """
    out = finite_float(field, value)
    if not low <= out <= high:
        u = f" {unit}" if unit else ""
        raise InputError(field, value, f"a value in [{low:g}, {high:g}]{u}" + (f" ({why})" if why else ""))
    return out


def finite_array(field: str, value: Any, *, ndim: int = 1) -> np.ndarray:
    """Return ``value`` as a read-only float array of ``ndim`` dimensions with finite entries, else raise InputError.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    ndim : int, optional
        Required number of dimensions (default 1).
    """
    if isinstance(value, (str, bytes)):
        raise InputError(field, value, "an array of real numbers (not a string)")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise InputError(field, value, "an array of real numbers") from None
    if raw.dtype.kind in "USbcV" or (raw.dtype.kind == "O" and any(_not_a_real_number(v) for v in raw.ravel())):
        raise InputError(field, value, "an array of real numbers (not strings, booleans or complex)")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InputError(field, value, "an array of real numbers") from None
    if arr.ndim != ndim:
        raise InputError(field, value, f"a {ndim}-D array")
    if not np.all(np.isfinite(arr)):
        raise InputError(field, value, "finite values (no NaN or infinity)")
    arr.setflags(write=False)
    return arr


def choice(field: str, value: Any, options: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``options``, else raise InputError listing them.

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    options : tuple of str
        The accepted values.
    """
    if value not in options:
        raise InputError(field, value, "one of " + ", ".join(repr(o) for o in options))
    return value


def flag(field: str, value: Any) -> bool:
    """Return ``value`` as a bool if it is True or False (a numpy bool included), else raise
    InputError (a string such as "no" or a number is not taken for a switch).

    Parameters
    ----------
    field : str
        The field's name, for the message.
    value : object
        The value received.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(field, value, "true or false")
    return bool(value)
