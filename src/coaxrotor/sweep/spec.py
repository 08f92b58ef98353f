"""Sweep specifications: a base case file plus axes over its parameters (``coaxrotor sweep SWEEP.toml``).

A sweep file::

    [sweep]
    case = "coaxial.toml"          # the base case (a coaxrotor case file), relative to this file
    evaluate = "torque-balance"    # what each point is: see EVALUATIONS
    sampling = "grid"              # "grid" (full factorial), "lhs" (Latin hypercube) or "sobol"
    n_points = 4096                # lhs / sobol only
    seed = 0                       # lhs / sobol only
    chunk_size = 512               # points per task (the unit of scheduling, storage and resume)

    [axes]                         # any case-file key as "table.key", or a run axis
    "coaxial.separation" = {start = 0.1, stop = 0.6, num = 6}
    "coaxial.wake_contraction" = [0.7, 0.8, 0.9]
    CT = {start = 0.004, stop = 0.010, num = 4}
    "solver.preset" = ["paper", "best-physics"]

    [figure]                       # optional: a metric over two axes
    metric = "FM"
    x = "coaxial.separation"
    y = "coaxial.wake_contraction"

Run axes: ``CT`` (thrust target of a trim), ``collective_deg`` and ``collective_lower_deg``
(fixed-collective points; the lower collective defaults to the upper's). Every other axis name is a
dotted key of the case file (``blade.chord``, ``upper.twist_deg``, ``operating.rotor_speed_rpm``,
``operating.climb_speed``, ``coaxial.separation``, ``solver.preset``, ...), set on the base case's
TOML document and validated by the case parser; a key ending in ``_scale`` multiplies the base
case's value or distribution of that key (``upper.chord_scale``, ``lower.twist_deg_scale``,
``blade.radius_scale``: solidity split, twist and size studies). Grid axes take a list of values or
``{start, stop, num}``; sampled axes take ``{low, high}`` (``integer = true`` rounds, e.g. blade
count). The points are numbered in C order of the axes as written (grid) or in sample order.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.case import CaseError, read_toml

EVALUATIONS = ("fixed-collective", "torque-balance", "equal-thrust", "single-thrust", "single-collective")
SAMPLINGS = ("grid", "lhs", "sobol")
RUN_AXES = ("CT", "collective_deg", "collective_lower_deg")
MAX_POINTS = 10**9
DEFAULT_CHUNK = 512
SWEEP_KEYS = {"case", "evaluate", "sampling", "n_points", "seed", "chunk_size"}


class SweepError(CaseError):
    """A malformed sweep file (one line: file, key, value, what was expected)."""


@dataclass(frozen=True)
class Axis:
    """One axis of a sweep (the module docstring gives the names it may take).

    Parameters
    ----------
    name : str
        A run axis (``CT``, ``collective_deg``, ``collective_lower_deg``) or a dotted case-file key.
    values : tuple, optional
        The grid values, in the key's unit (degrees where the key ends in ``_deg``).
    low : float, optional
        Lower end of a sampled range.
    high : float, optional
        Upper end of a sampled range.
    integer : bool, optional
        Round sampled values (e.g. a blade count). Default False.
    """

    name: str
    values: tuple | None = None  # grid values
    low: float | None = None  # sampled range
    high: float | None = None
    integer: bool = False

    @property
    def is_run_axis(self) -> bool:
        """True for an axis the evaluation reads (CT or a collective), not a case-file key."""
        return self.name in RUN_AXES


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: the base case's TOML document, the axes and how points are evaluated.

    Parameters
    ----------
    path : str
        The sweep file.
    case_path : str
        The base case file.
    base : dict
        The case document with relative file paths made absolute (so a worker anywhere on a shared
        filesystem reads the same files).
    evaluate : str
        What each point is, one of :data:`EVALUATIONS`.
    sampling : str
        ``"grid"``, ``"lhs"`` or ``"sobol"``.
    axes : tuple of Axis
        The axes, in the order written.
    n_points : int
        Number of points.
    seed : int
        Seed of the sampled designs.
    chunk_size : int
        Points per task (the unit of scheduling, storage and resume).
    figure : dict
        The optional ``[figure]`` table (metric, x, y), empty when none.
    """

    path: str
    case_path: str
    base: dict
    evaluate: str
    sampling: str
    axes: tuple
    n_points: int
    seed: int
    chunk_size: int
    figure: dict

    @property
    def shape(self) -> tuple:
        """Grid shape (one entry per axis) or (n_points,) for a sampled sweep."""
        if self.sampling == "grid":
            return tuple(len(a.values) for a in self.axes)
        return (self.n_points,)

    @property
    def n_chunks(self) -> int:
        """Number of chunks, ceil(n_points / chunk_size)."""
        return -(-self.n_points // self.chunk_size)

    def chunk_range(self, k: int) -> tuple[int, int]:
        """Return the flat point range ``(i0, i1)`` of chunk ``k`` (points i0 .. i1-1).

        Parameters
        ----------
        k : int
            Chunk number, 0 <= k < n_chunks.
        """
        return k * self.chunk_size, min((k + 1) * self.chunk_size, self.n_points)

    def fingerprint(self) -> str:
        """Return a hash of everything that decides the results (to refuse resuming another sweep's store)."""
        doc = {"base": self.base, "evaluate": self.evaluate, "sampling": self.sampling, "n": self.n_points,
               "seed": self.seed, "chunk": self.chunk_size,
               "axes": [(a.name, a.values, a.low, a.high, a.integer) for a in self.axes]}
        return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()[:16]

    def axis_values(self, i0: int, i1: int) -> dict:
        """Return the axis values of points i0 .. i1-1.

        Parameters
        ----------
        i0 : int
            First point.
        i1 : int
            One past the last point.

        Returns
        -------
        dict
            Axis name -> values (numbers as float arrays, text as object arrays).
        """
        idx = np.arange(i0, i1)
        out = {}
        if self.sampling == "grid":
            sub = np.unravel_index(idx, self.shape)
            for a, s in zip(self.axes, sub):
                vals = np.array(a.values, dtype=object if isinstance(a.values[0], str) else float)
                out[a.name] = vals[s]
            return out
        u = _unit_samples(self.sampling, len(self.axes), self.n_points, self.seed)[i0:i1]
        for j, a in enumerate(self.axes):
            v = a.low + u[:, j] * (a.high - a.low)
            out[a.name] = np.round(v) if a.integer else v
        return out


def _unit_samples(sampling: str, d: int, n: int, seed: int) -> np.ndarray:
    """Samples in the unit cube (deterministic in the seed; computed whole, sliced by chunk)."""
    from scipy.stats import qmc

    if sampling == "lhs":
        return qmc.LatinHypercube(d=d, seed=seed).random(n)
    eng = qmc.Sobol(d=d, scramble=True, seed=seed)
    return eng.random(n)


def _err(path, key, value, expected) -> SweepError:
    return SweepError(f"{path}: {key} = {value!r}: expected {expected}")


def _absolute_files(doc, base_dir: Path):
    """Copy of a case document with every ``file`` key made absolute."""
    if isinstance(doc, dict):
        return {k: (str((base_dir / v).resolve()) if k == "file" and isinstance(v, str) and not Path(v).is_absolute()
                    else _absolute_files(v, base_dir)) for k, v in doc.items()}
    if isinstance(doc, list):
        return [_absolute_files(v, base_dir) for v in doc]
    return doc


def _parse_axis(path, name, value, sampling) -> Axis:
    key = f"axes.{name!s}"
    if not isinstance(name, str) or not name or (name not in RUN_AXES and "." not in name):
        raise _err(path, key, value, f"an axis named by a case-file key as \"table.key\" (e.g. \"coaxial.separation\") "
                   f"or one of {', '.join(RUN_AXES)}")
    if sampling == "grid":
        if isinstance(value, dict):
            extra = set(value) - {"start", "stop", "num"}
            if extra or not {"start", "stop", "num"} <= set(value):
                raise _err(path, key, value, "{start, stop, num} (or a list of values)")
            num = value["num"]
            if not isinstance(num, int) or isinstance(num, bool) or not 1 <= num <= 10**7:
                raise _err(path, key + ".num", num, "an integer from 1 to 10,000,000")
            for k in ("start", "stop"):
                if not _is_number(value[k]):
                    raise _err(path, f"{key}.{k}", value[k], "a finite number")
            vals = tuple(float(v) for v in np.linspace(value["start"], value["stop"], num))
        elif isinstance(value, list) and value:
            if all(isinstance(v, str) for v in value):
                vals = tuple(value)
            elif all(_is_number(v) for v in value):
                vals = tuple(float(v) for v in value)
            else:
                raise _err(path, key, value, "a list of numbers, or a list of texts (e.g. preset names)")
        else:
            raise _err(path, key, value, "a non-empty list of values or {start, stop, num}")
        return Axis(name, values=vals)
    if not isinstance(value, dict) or not {"low", "high"} <= set(value) or set(value) - {"low", "high", "integer"}:
        raise _err(path, key, value, f"{{low, high}} (optionally integer = true) for sampling = \"{sampling}\"")
    lo, hi = value["low"], value["high"]
    if not (_is_number(lo) and _is_number(hi)) or not hi > lo:
        raise _err(path, key, value, "finite numbers with high > low")
    integer = value.get("integer", False)
    if not isinstance(integer, bool):
        raise _err(path, key + ".integer", integer, "true or false")
    return Axis(name, low=float(lo), high=float(hi), integer=integer)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def load_sweep(path) -> SweepSpec:
    """Read and validate a sweep file.

    Anything wrong raises :class:`SweepError` (one line): unknown tables or keys, a missing base
    case, an evaluation that does not fit the axes or the base case's ``case.type``. The values of
    the case-key axes are validated by the case parser when each point is built.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep TOML file.

    Returns
    -------
    SweepSpec
    """
    path = str(path)
    raw = read_toml(path)
    extra = set(raw) - {"sweep", "axes", "figure"}
    if extra:
        raise SweepError(f"{path}: unknown table(s) {sorted(extra)}; a sweep file has [sweep], [axes] and [figure]")
    sw = raw.get("sweep")
    if not isinstance(sw, dict):
        raise SweepError(f"{path}: missing table [sweep] (with case = \"<base case file>\")")
    unknown = set(sw) - SWEEP_KEYS
    if unknown:
        raise SweepError(f"{path}: unknown key(s) sweep.{', sweep.'.join(sorted(unknown))}; expected some of "
                         f"{', '.join(sorted(SWEEP_KEYS))}")
    if not isinstance(sw.get("case"), str):
        raise _err(path, "sweep.case", sw.get("case"), "the base case file (a path, relative to the sweep file)")
    case_path = (Path(path).parent / sw["case"]).resolve()
    if not case_path.is_file():
        raise _err(path, "sweep.case", sw["case"], f"an existing case file ({case_path} not found)")
    evaluate = sw.get("evaluate", "torque-balance")
    if evaluate not in EVALUATIONS:
        raise _err(path, "sweep.evaluate", evaluate, "one of " + ", ".join(f'"{e}"' for e in EVALUATIONS))
    sampling = sw.get("sampling", "grid")
    if sampling not in SAMPLINGS:
        raise _err(path, "sweep.sampling", sampling, "one of " + ", ".join(f'"{s}"' for s in SAMPLINGS))
    chunk = sw.get("chunk_size", DEFAULT_CHUNK)
    if not isinstance(chunk, int) or isinstance(chunk, bool) or not 1 <= chunk <= 10**6:
        raise _err(path, "sweep.chunk_size", chunk, "an integer from 1 to 1,000,000 (points per task)")
    seed = sw.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise _err(path, "sweep.seed", seed, "a non-negative integer")
    axes_t = raw.get("axes")
    if not isinstance(axes_t, dict) or not axes_t:
        raise SweepError(f"{path}: missing or empty table [axes] (at least one axis)")
    axes = tuple(_parse_axis(path, k, v, sampling) for k, v in axes_t.items())
    if sampling == "grid":
        if "n_points" in sw:
            raise SweepError(f"{path}: sweep.n_points is for sampling = \"lhs\" or \"sobol\" (a grid has the product "
                             "of its axes' lengths)")
        n = int(np.prod([len(a.values) for a in axes], dtype=object))
    else:
        n = sw.get("n_points")
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise _err(path, "sweep.n_points", n, f"a positive integer for sampling = \"{sampling}\"")
    if n > MAX_POINTS:
        raise SweepError(f"{path}: the sweep has {n:,} points; at most {MAX_POINTS:,} per sweep file")
    names = [a.name for a in axes]
    trims = evaluate in ("torque-balance", "equal-thrust", "single-thrust")
    if trims and ("collective_deg" in names or "collective_lower_deg" in names):
        raise SweepError(f"{path}: collective axes are for evaluate = \"fixed-collective\" or \"single-collective\" "
                         f"(evaluate = \"{evaluate}\" trims to a thrust: use a CT axis)")
    if not trims and "CT" in names:
        raise SweepError(f"{path}: a CT axis needs a trim (evaluate = \"torque-balance\", \"equal-thrust\" or "
                         "\"single-thrust\")")
    base = _absolute_files(read_toml(str(case_path)), case_path.parent)
    kind = base.get("case", {}).get("type", "coaxial") if isinstance(base.get("case"), dict) else "coaxial"
    single_eval = evaluate.startswith("single")
    if single_eval != (kind == "single"):
        raise _err(path, "sweep.evaluate", evaluate, f"a {'single-rotor' if kind == 'single' else 'coaxial'} "
                   f"evaluation for the base case's case.type = \"{kind}\"")
    fig = raw.get("figure", {})
    if fig:
        if not isinstance(fig, dict) or set(fig) - {"metric", "x", "y"} or "metric" not in fig:
            raise SweepError(f"{path}: [figure] takes metric and x (and y) axis names")
        for k in ("x", "y"):
            if k in fig and fig[k] not in names:
                raise _err(path, f"figure.{k}", fig[k], "one of the axes: " + ", ".join(names))
    return SweepSpec(path, str(case_path), base, evaluate, sampling, axes, int(n), int(seed), int(chunk), dict(fig))


def case_document(spec: SweepSpec, values: dict) -> dict:
    """Return the base case document with the case-key axes set to ``values``.

    A key ending in ``_scale`` multiplies the base value or distribution of that key.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    values : dict
        Axis name -> value of one point (run axes are ignored here).

    Returns
    -------
    dict
        A new TOML document (the base is not changed).
    """
    doc = copy.deepcopy(spec.base)
    for name, v in values.items():
        if name in RUN_AXES:
            continue
        *tables, key = name.split(".")
        t = doc
        for tb in tables:
            t = t.setdefault(tb, {})
            if not isinstance(t, dict):
                raise SweepError(f"{spec.path}: axes.{name}: {tb} is not a table of the base case")
        if key.endswith("_scale") and key[: -len("_scale")] in t:
            # a scaling of a base value or distribution (chord_scale, twist_deg_scale, radius_scale, ...)
            base_key = key[: -len("_scale")]
            f = float(v)
            old = t[base_key]
            if isinstance(old, list) and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in old):
                t[base_key] = [f * float(x) for x in old]
            elif isinstance(old, (int, float)) and not isinstance(old, bool):
                t[base_key] = f * float(old)
            else:
                raise SweepError(f"{spec.path}: axes.{name}: {'.'.join(tables + [base_key])} = {old!r} is not a number "
                                 "or a list of numbers to scale")
            continue
        if isinstance(v, (np.floating, float)) and float(v).is_integer() and isinstance(t.get(key), int):
            v = int(v)
        t[key] = v.item() if hasattr(v, "item") else v
    return doc
