"""Tabulated sections: cl, cd, cm against angle of attack, Mach number and Reynolds number.

A :class:`TabulatedSection` holds the data as read (each coefficient on its own alpha and Mach
grid, as in a C81 table; NaN marks "no data point", so sub-tables of different alpha range or
spacing share one array) and builds, once, the packed form the compiled kernels evaluate:

* **alpha**: monotone cubic (PCHIP, Fritsch & Carlson 1980) through each sub-table's own points,
  stored as values and slopes on the union of all nodes, evaluated as a cubic Hermite; refining
  a Hermite interpolant with its own values and slopes is exact, so the packed table reproduces
  each sub-table's PCHIP curve. C1 in alpha, so dcl/dalpha is continuous for Newton iterations.
* **beyond the data** (alpha outside a sub-table's range): the Viterna-Corrigan post-stall model
  with AirfoilPrep-style reverse flow (``kernels.post_stall``), matched at the table's end points
  (``cd_max``, ``reverse_lift_factor``), sampled every ``extension_step`` with its exact slope;
  the pitching moment follows the flat-plate centre-of-pressure model
  (``kernels.post_stall_moment``). A table that already reaches beyond +-80 deg is closed across
  +-180 deg by a periodic PCHIP instead.
* **Mach number**: linear between tabulated Mach numbers, held at the ends.
* **Reynolds number**: linear in log10 Re, held at the ends for cl and cm; cd is scaled by
  (Re_edge / Re)^n outside the range (``reynolds_drag_exponent``, n = 0.2: turbulent skin friction,
  Schlichting). Asking for a Mach or Reynolds number outside the table warns once per table.
* **thickness**: a :class:`ThicknessFamily` of sections packs all members on common grids and
  interpolates linearly in t/c (see ``spanwise.py``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from typing import Sequence

import numpy as np

from .._validation import InputError, finite_float, in_range, positive
from .base import (
    KIND_TABLE,
    N_PARAMS,
    P_TAB_MAP_SCALE,
    P_TAB_NALPHA,
    P_TAB_NMACH,
    P_TAB_NMAP,
    P_TAB_NRE,
    P_TAB_NTHICK,
    P_TAB_OFFSET,
    P_TAB_CD_SCALE,
    P_TAB_RE_EXP,
    P_TAB_THICKNESS,
    CompiledSection,
    SectionCoefficients,
)
from .kernels import (
    STALL_VITERNA,
    evaluate_compiled_full,
    post_stall_many,
    post_stall_moment_many,
)

TWO_PI = 2.0 * math.pi
NODE_MERGE_TOL = 1e-7  # rad: nodes closer than this are one node
VITERNA_LIMIT = math.radians(80.0)  # a table reaching beyond this is closed periodically
MAX_MAP = 1 << 16
MIN_HALF_RANGE = math.radians(0.2)
COEFFICIENTS = ("cl", "cd", "cm")


class TableRangeWarning(UserWarning):
    """A table was asked for a Mach or Reynolds number outside its range (and extrapolated)."""


@dataclass(frozen=True, eq=False)
class CoefficientTable:
    """One coefficient against alpha [rad] and Mach number, for each Reynolds number of the table.

    ``values[ir, im, ia]`` at ``alpha[ia]``, ``mach[im]``; NaN where a sub-table has no point.
    Each sub-table (ir, im) needs at least two points; its range is from its first to its last
    point (NaN between them are gaps in the sampling, not missing data).

    Parameters
    ----------
    alpha : array_like
        Angles of attack [rad], strictly increasing, within [-pi, pi].
    mach : array_like
        Mach numbers [-], strictly increasing, in [0, 1.5).
    values : array_like
        The coefficient [-], shape (n_reynolds, n_mach, n_alpha) (or (n_mach, n_alpha), or (n_alpha,)).
    """

    alpha: np.ndarray
    mach: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        a = np.array(self.alpha, dtype=float).ravel()
        m = np.array(self.mach, dtype=float).ravel()
        v = np.array(self.values, dtype=float)
        if v.ndim == 1:
            v = v[None, None, :]
        elif v.ndim == 2:
            v = v[None, :, :]
        if v.ndim != 3 or v.shape[1:] != (m.size, a.size):
            raise InputError("values", v.shape, f"shape (n_reynolds, {m.size}, {a.size}) (Mach x alpha)")
        if a.size < 2 or not np.all(np.isfinite(a)) or np.any(np.diff(a) <= 0):
            raise InputError("alpha", a, "at least two finite, strictly increasing angles [rad]")
        if a[0] < -math.pi - 1e-9 or a[-1] > math.pi + 1e-9:
            raise InputError("alpha", a, "angles within [-pi, pi] rad (give them in radians)")
        if m.size < 1 or not np.all(np.isfinite(m)) or np.any(np.diff(m) <= 0) or m[0] < 0 or m[-1] >= 1.5:
            raise InputError("mach", m, "finite, strictly increasing Mach numbers in [0, 1.5)")
        if np.any(np.isinf(v)):
            raise InputError("values", "inf", "finite coefficients (NaN marks a missing point)")
        counts = np.sum(np.isfinite(v), axis=2)
        if np.any(counts < 2):
            ir, im = np.argwhere(counts < 2)[0]
            raise InputError("values", v[ir, im], f"at least two points in sub-table (Reynolds {ir}, Mach {im})")
        a.setflags(write=False)
        m.setflags(write=False)
        v.setflags(write=False)
        object.__setattr__(self, "alpha", a)
        object.__setattr__(self, "mach", m)
        object.__setattr__(self, "values", v)

    @property
    def n_reynolds(self) -> int:
        """Number of Reynolds-number sub-tables."""
        return self.values.shape[0]

    def subtable(self, ir: int, im: int) -> tuple[np.ndarray, np.ndarray]:
        """Return (alpha [rad], values) of the points of sub-table (ir, im).

        Parameters
        ----------
        ir : int
            Reynolds index.
        im : int
            Mach index.
        """
        v = self.values[ir, im]
        ok = np.isfinite(v)
        return self.alpha[ok], v[ok]


def _as_coefficient_table(name, value, alpha, mach) -> CoefficientTable | None:
    if value is None:
        return None
    if isinstance(value, CoefficientTable):
        return value
    return CoefficientTable(alpha=alpha, mach=mach, values=value)


@dataclass(frozen=True, eq=False)
class TabulatedSection:
    """A section model from tables of cl, cd (and cm) against alpha, Mach and Reynolds number.

    Build one with :meth:`from_arrays` or a reader (``read_c81``, ``read_aerodyn``, ``read_xfoil``,
    ``read_table_csv`` in ``coaxrotor.airfoils.formats``).

    Parameters
    ----------
    cl : CoefficientTable
        Lift coefficient [-] against alpha [rad] and Mach number.
    cd : CoefficientTable
        Drag coefficient [-].
    cm : CoefficientTable, optional
        Quarter-chord moment coefficient [-] (None: zero moment).
    reynolds : array_like, optional
        Reynolds numbers [-] of the tables (one per first index of the values); a single table of
        unknown Reynolds number (e.g. a C81 file) has ``reynolds = (0,)`` (the default) and ignores Re.
    name : str, optional
        Label (kept by the writers).
    source : str, optional
        Provenance (kept by the writers).
    thickness : float, optional
        Thickness ratio t/c [-], if known (used by :class:`ThicknessFamily`).
    cd_max : float, optional
        Flat-plate drag at 90 deg of the Viterna extension [-] (1.11 + 0.018 AR for a blade of
        aspect ratio AR; default 1.3).
    reverse_lift_factor : float, optional
        Reverse-flow lift scaling of the extension [-] (AirfoilPrep: 0.7, the default).
    reynolds_drag_exponent : float, optional
        n in cd ~ (Re_edge/Re)^n outside the Reynolds range (default 0.2).
    extension_step : float, optional
        Node spacing of the sampled extension [rad] (default 2 deg).
    drag_scale : float, optional
        Factor on the whole drag coefficient (default 1: as tabulated), e.g. a roughness or
        profile-drag level fitted once per rotor; applied in the kernels, not to the stored data.
    """

    cl: CoefficientTable
    cd: CoefficientTable
    cm: CoefficientTable | None = None
    reynolds: np.ndarray = field(default_factory=lambda: np.zeros(1))
    name: str = ""
    source: str = ""
    thickness: float | None = None
    cd_max: float = 1.3
    reverse_lift_factor: float = 0.7
    reynolds_drag_exponent: float = 0.2
    extension_step: float = math.radians(2.0)
    drag_scale: float = 1.0

    def __post_init__(self):
        for nm in ("cl", "cd"):
            if not isinstance(getattr(self, nm), CoefficientTable):
                raise InputError(nm, getattr(self, nm), "a CoefficientTable")
        if self.cm is not None and not isinstance(self.cm, CoefficientTable):
            raise InputError("cm", self.cm, "a CoefficientTable or None")
        re = np.array(self.reynolds, dtype=float).ravel()
        if re.size < 1 or not np.all(np.isfinite(re)):
            raise InputError("reynolds", re, "finite Reynolds numbers")
        if re.size > 1 and (np.any(re <= 0) or np.any(np.diff(re) <= 0)):
            raise InputError("reynolds", re, "positive, strictly increasing Reynolds numbers")
        if re.size == 1 and re[0] < 0:
            raise InputError("reynolds", re, "a Reynolds number > 0, or 0 for 'unknown'")
        re.setflags(write=False)
        object.__setattr__(self, "reynolds", re)
        for nm in COEFFICIENTS:
            t = getattr(self, nm)
            if t is not None and t.n_reynolds != re.size:
                raise InputError(nm, t.values.shape, f"{re.size} Reynolds tables (one per entry of reynolds)")
        if self.thickness is not None:
            in_range("thickness", self.thickness, 0.0, 1.0, low_open=True)
        positive("cd_max", self.cd_max)
        in_range("reverse_lift_factor", self.reverse_lift_factor, 0.0, 1.0)
        in_range("reynolds_drag_exponent", self.reynolds_drag_exponent, 0.0, 1.0)
        in_range("extension_step", self.extension_step, 1e-3, math.radians(10.0))
        in_range("drag_scale", self.drag_scale, 0.0, 10.0, low_open=True)
        for nm in COEFFICIENTS:
            t = getattr(self, nm)
            if t is None:
                continue
            for ir in range(re.size):
                for im in range(t.mach.size):
                    xs, _ = t.subtable(ir, im)
                    periodic = xs[-1] > VITERNA_LIMIT or xs[0] < -VITERNA_LIMIT
                    if not periodic and (xs[0] > -MIN_HALF_RANGE or xs[-1] < MIN_HALF_RANGE):
                        raise InputError(
                            f"{nm} (Reynolds {ir}, Mach {t.mach[im]:g})",
                            f"alpha from {math.degrees(xs[0]):.2f} to {math.degrees(xs[-1]):.2f} deg",
                            "data on both sides of zero incidence (at least -0.2..0.2 deg) for the "
                            "post-stall extension; mirror the data of a symmetric section first",
                        )
        object.__setattr__(self, "_warned", set())

    # construction ----------------------------------------------------------------------------
    @classmethod
    def from_arrays(cls, alpha, cl, cd, cm=None, *, mach=0.0, reynolds=0.0, **kwargs) -> "TabulatedSection":
        """Return a section from arrays on one alpha grid.

        Parameters
        ----------
        alpha : array_like
            Angles of attack [rad], shape (na,).
        cl : array_like
            Lift coefficient [-], shape (na,), (nm, na) or (nr, nm, na); NaN marks missing points.
        cd : array_like
            Drag coefficient [-], the same shape.
        cm : array_like, optional
            Moment coefficient [-], the same shape (None: zero moment).
        mach : array_like, optional
            Mach numbers [-], shape (nm,) (default 0).
        reynolds : array_like, optional
            Reynolds numbers [-], shape (nr,) (default 0: unknown, ignored).
        **kwargs
            Further fields of :class:`TabulatedSection` (name, source, thickness, ...).

        Returns
        -------
        TabulatedSection
        """
        mach = np.atleast_1d(np.asarray(mach, dtype=float))
        return cls(
            cl=_as_coefficient_table("cl", cl, alpha, mach),
            cd=_as_coefficient_table("cd", cd, alpha, mach),
            cm=_as_coefficient_table("cm", cm, alpha, mach),
            reynolds=np.atleast_1d(np.asarray(reynolds, dtype=float)),
            **kwargs,
        )

    def replace(self, **changes) -> "TabulatedSection":
        """Return a copy with ``changes`` applied (validated as at construction).

        Parameters
        ----------
        **changes
            Field name -> new value.

        Returns
        -------
        TabulatedSection
        """
        from dataclasses import replace

        return replace(self, **changes)

    # ranges ----------------------------------------------------------------------------------
    @property
    def mach_range(self) -> tuple[float, float]:
        """(lowest, highest) Mach number [-] covered by every coefficient's table."""
        grids = [t.mach for t in (self.cl, self.cd, self.cm) if t is not None]
        return max(g[0] for g in grids), min(g[-1] for g in grids)

    @property
    def reynolds_range(self) -> tuple[float, float]:
        """(lowest, highest) tabulated Reynolds number [-]."""
        return float(self.reynolds[0]), float(self.reynolds[-1])

    @property
    def label(self) -> str:
        """The name, or 'tabulated section'."""
        return self.name or "tabulated section"

    def check_range(self, reynolds=None, mach=None) -> None:
        """Warn (once per table and kind) if a Mach or Reynolds number is outside the table.

        The compiled kernels extrapolate silently; a solver that evaluates through
        ``section_eval`` should call this once with its station Reynolds and Mach numbers.

        Parameters
        ----------
        reynolds : array_like, optional
            Station Reynolds numbers [-].
        mach : array_like, optional
            Station Mach numbers [-].
        """
        _check_range(self, self.label, self.mach_range, self.reynolds, reynolds, mach, self.reynolds_drag_exponent)

    def _check(self, reynolds, mach):
        _check_range(self, self.label, self.mach_range, self.reynolds, reynolds, mach, self.reynolds_drag_exponent, 4)

    # protocol --------------------------------------------------------------------------------
    @cached_property
    def _packed(self):
        return _pack([_node_data(self)], None)

    def compile(self) -> CompiledSection:
        """Return the section packed for the compiled kernels (``KIND_TABLE``; the drag scale in its parameters)."""
        blob, params = self._packed
        p = params.copy()
        p[P_TAB_CD_SCALE] = self.drag_scale
        return CompiledSection(KIND_TABLE, p, blob)

    def evaluate(self, alpha, reynolds=None, mach=None) -> SectionCoefficients:
        """Return the coefficients at ``alpha``, Reynolds and Mach number (broadcast; warns once outside the table).

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad] (any angle).
        reynolds : array_like, optional
            Chord Reynolds number [-] (None: the table's own).
        mach : array_like, optional
            Mach number [-] (None: 0).

        Returns
        -------
        SectionCoefficients
            cl, cd, cm [-].
        """
        self._check(reynolds, mach)
        cl, cd, cm, _, _ = evaluate_compiled_full(self.compile(), alpha, reynolds, mach)
        return SectionCoefficients(cl=cl, cd=cd, cm=cm)

    def derivatives(self, alpha, reynolds=None, mach=None) -> tuple[np.ndarray, np.ndarray]:
        """Return (dcl/dalpha, dcd/dalpha) [1/rad] as the compiled kernels see them.

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad] (any angle).
        reynolds : array_like, optional
            Chord Reynolds number [-] (None: the table's own).
        mach : array_like, optional
            Mach number [-] (None: 0).
        """
        _, _, _, dcl, dcd = evaluate_compiled_full(self.compile(), alpha, reynolds, mach)
        return dcl, dcd

    def linear_lift(self, reynolds=None) -> tuple[float, float]:
        """(lift slope [1/rad], zero-lift angle [rad]) at the lowest tabulated Mach number.

        The zero-lift angle is the zero of cl nearest 0 in [-15, 15] deg; the slope the mean of
        dcl/dalpha over alpha_0 +- 2 deg. ``reynolds`` defaults to the middle tabulated value.

        Parameters
        ----------
        reynolds : float, optional
            Reynolds number [-] (default the middle tabulated value).

        Returns
        -------
        tuple of (float, float)
            Lift slope [1/rad] and zero-lift angle [rad].
        """
        return _linear_lift(self.compile(), self.mach_range[0], _default_re(self.reynolds, reynolds))


def _default_re(grid: np.ndarray, reynolds) -> float:
    if reynolds is not None:
        return float(reynolds)
    return float(grid[(grid.size - 1) // 2])


def _linear_lift(compiled: CompiledSection, mach: float, reynolds: float) -> tuple[float, float]:
    a = np.radians(np.linspace(-15.0, 15.0, 1201))
    cl, _, _, _, _ = evaluate_compiled_full(compiled, a, reynolds, mach)
    sign = np.sign(cl)
    idx = np.nonzero(sign[:-1] * sign[1:] <= 0)[0]
    if idx.size == 0:
        raise InputError("table", "cl", "a lift curve that crosses zero within +-15 deg (for linear_lift)")
    k = idx[np.argmin(np.abs(a[idx]))]
    if cl[k + 1] == cl[k]:
        a0 = a[k]
    else:
        a0 = a[k] - cl[k] * (a[k + 1] - a[k]) / (cl[k + 1] - cl[k])
    aa = a0 + np.radians(np.linspace(-2.0, 2.0, 41))
    _, _, _, dcl, _ = evaluate_compiled_full(compiled, aa, reynolds, mach)
    return float(np.mean(dcl)), float(a0)


def _check_range(obj, label, mach_range, re_grid, reynolds, mach, re_exp, stacklevel=3) -> None:
    warned = obj._warned
    if mach is not None:
        m = np.asarray(mach, dtype=float)
        if m.size:
            lo, hi = mach_range
            if np.nanmax(m) > hi + 1e-9 and "mach-high" not in warned:
                warned.add("mach-high")
                warnings.warn(
                    f"{label}: Mach number {np.nanmax(m):.3g} is above the table's range [{lo:g}, {hi:g}]; "
                    f"the coefficients are held at M = {hi:g} (compressibility not extrapolated)",
                    TableRangeWarning,
                    stacklevel=stacklevel,
                )
            if np.nanmin(m) < lo - 1e-9 and "mach-low" not in warned:
                warned.add("mach-low")
                warnings.warn(
                    f"{label}: Mach number {np.nanmin(m):.3g} is below the table's range [{lo:g}, {hi:g}]; "
                    f"the coefficients are held at M = {lo:g}",
                    TableRangeWarning,
                    stacklevel=stacklevel,
                )
    if reynolds is not None and re_grid[0] > 0:
        r = np.asarray(reynolds, dtype=float)
        r = r[r > 0] if r.ndim else (r[None] if r > 0 else r[None][:0])
        if r.size:
            lo, hi = float(re_grid[0]), float(re_grid[-1])
            how = (
                f"cl and cm are held at the nearest tabulated Reynolds number and cd is scaled by "
                f"(Re_edge/Re)^{re_exp:g} at every angle, post-stall included (reynolds_drag_exponent = 0 holds "
                "cd instead)" if re_exp > 0 else
                "cl, cd and cm are held at the nearest tabulated Reynolds number (reynolds_drag_exponent = 0)"
            )
            if r.max() > hi * (1 + 1e-9) and "re-high" not in warned:
                warned.add("re-high")
                warnings.warn(
                    f"{label}: Reynolds number {r.max():.3g} is above the table's range [{lo:.3g}, {hi:.3g}]; {how}",
                    TableRangeWarning,
                    stacklevel=stacklevel,
                )
            if r.min() < lo * (1 - 1e-9) and "re-low" not in warned:
                warned.add("re-low")
                warnings.warn(
                    f"{label}: Reynolds number {r.min():.3g} is below the table's range [{lo:.3g}, {hi:.3g}]; {how}",
                    TableRangeWarning,
                    stacklevel=stacklevel,
                )


# ------------------------------------------------------------------------------------------------
# building the packed tables
# ------------------------------------------------------------------------------------------------
@dataclass
class _NodeData:
    """A section on node grids: values and slopes data[nr, nm, 3, na, 2]."""

    alpha: np.ndarray
    mach: np.ndarray
    reynolds: np.ndarray
    data: np.ndarray
    re_exp: float


def _merge_nodes(x: np.ndarray) -> np.ndarray:
    x = np.unique(np.clip(x, -math.pi, math.pi))
    keep = np.concatenate([[True], np.diff(x) > NODE_MERGE_TOL])
    x = x[keep]
    x[0] = -math.pi
    x[-1] = math.pi
    return x


def _extension_grid(step: float) -> np.ndarray:
    n = int(math.ceil(math.pi / step))
    g = np.linspace(0.0, math.pi, n + 1)
    g = np.union1d(g, [0.5 * math.pi])
    return np.concatenate([-g[::-1], g[1:]])


def _pchip(xs, ys):
    """scipy's PchipInterpolator through (xs, ys), imported on first use (scipy.interpolate is half
    a second of every command's start-up otherwise, the rejection of a bad case file included)."""
    from scipy.interpolate import PchipInterpolator

    return PchipInterpolator(xs, ys)


def _periodic_pchip(xs, ys):
    if xs[-1] - xs[0] >= TWO_PI - NODE_MERGE_TOL:
        xs, ys = xs[:-1], ys[:-1]
    xx = np.concatenate([xs - TWO_PI, xs, xs + TWO_PI])
    yy = np.concatenate([ys, ys, ys])
    return _pchip(xx, yy)


def _subtable_curve(coef: str, xs, ys, nodes, sec: TabulatedSection, cd_min: float):
    """Values and slopes of one coefficient's sub-table at the nodes (data, then extension)."""
    out_v = np.empty(nodes.size)
    out_s = np.empty(nodes.size)
    lo, hi = xs[0], xs[-1]
    inside = (nodes >= lo - 1e-12) & (nodes <= hi + 1e-12)
    periodic = hi > VITERNA_LIMIT or lo < -VITERNA_LIMIT
    if periodic:
        p = _periodic_pchip(xs, ys)
        shifted = np.where(nodes < lo, nodes + TWO_PI, nodes)
        out_v[:] = p(shifted)
        out_s[:] = p(shifted, 1)
        return out_v, out_s
    p = _pchip(xs, ys)
    out_v[inside] = p(nodes[inside])
    out_s[inside] = p(nodes[inside], 1)
    ext = ~inside
    if np.any(ext):
        a = np.ascontiguousarray(nodes[ext])
        cl = np.empty(a.size)
        cd = np.empty(a.size)
        dcl = np.empty(a.size)
        dcd = np.empty(a.size)
        if coef == "cl":
            post_stall_many(a, hi, ys[-1], 0.0, lo, ys[0], 0.0, sec.cd_max, sec.reverse_lift_factor, 0.0,
                            STALL_VITERNA, 1.0, cl, cd, dcl, dcd)
            out_v[ext], out_s[ext] = cl, dcl
        else:
            post_stall_many(a, hi, 0.0, ys[-1], lo, 0.0, ys[0], sec.cd_max, sec.reverse_lift_factor, cd_min,
                            STALL_VITERNA, 1.0, cl, cd, dcl, dcd)
            out_v[ext], out_s[ext] = cd, dcd
    return out_v, out_s


def _interp_axis(grid_own: np.ndarray, data: np.ndarray, grid_new: np.ndarray, axis: int) -> np.ndarray:
    """Linear interpolation of data along ``axis`` from grid_own to grid_new, held at the ends."""
    if grid_own.size == 1:
        return np.repeat(np.take(data, [0], axis=axis), grid_new.size, axis=axis)
    idx = np.clip(np.searchsorted(grid_own, grid_new, side="right") - 1, 0, grid_own.size - 2)
    w = (np.clip(grid_new, grid_own[0], grid_own[-1]) - grid_own[idx]) / (grid_own[idx + 1] - grid_own[idx])
    shape = [1] * data.ndim
    shape[axis] = grid_new.size
    w = w.reshape(shape)
    return np.take(data, idx, axis=axis) * (1.0 - w) + np.take(data, idx + 1, axis=axis) * w


def _node_data(sec: TabulatedSection) -> _NodeData:
    tables = {"cl": sec.cl, "cd": sec.cd, "cm": sec.cm}
    nr = sec.reynolds.size
    # union of alpha nodes: all data points, plus the extension grid outside the common range
    data_nodes = [t.alpha[np.any(np.isfinite(t.values), axis=(0, 1))] for t in tables.values() if t is not None]
    lo_common, hi_common = -math.pi, math.pi
    for t in tables.values():
        if t is None:
            continue
        for ir in range(nr):
            for im in range(t.mach.size):
                xs, _ = t.subtable(ir, im)
                lo_common = max(lo_common, xs[0])
                hi_common = min(hi_common, xs[-1])
    ext = _extension_grid(sec.extension_step)
    ext = ext[(ext < lo_common) | (ext > hi_common)]
    nodes = _merge_nodes(np.concatenate(data_nodes + [ext, [-math.pi, math.pi]]))
    mach = np.unique(np.concatenate([t.mach for t in tables.values() if t is not None]))
    na = nodes.size
    out = np.zeros((nr, mach.size, 3, na, 2))
    # cl and cd on their own Mach grids, then linearly onto the union Mach grid
    for k, coef in enumerate(("cl", "cd")):
        t = tables[coef]
        own = np.empty((nr, t.mach.size, na, 2))
        for ir in range(nr):
            for im in range(t.mach.size):
                xs, ys = t.subtable(ir, im)
                cd_min = float(np.min(ys)) if coef == "cd" else 0.0
                own[ir, im, :, 0], own[ir, im, :, 1] = _subtable_curve(coef, xs, ys, nodes, sec, cd_min)
        out[:, :, k] = _interp_axis(t.mach, own, mach, axis=1)
    t = tables["cm"]
    if t is not None:
        own = np.empty((nr, t.mach.size, na, 2))
        for ir in range(nr):
            for im in range(t.mach.size):
                xs, ys = t.subtable(ir, im)
                lo, hi = xs[0], xs[-1]
                if hi > VITERNA_LIMIT or lo < -VITERNA_LIMIT:
                    p = _periodic_pchip(xs, ys)
                    shifted = np.where(nodes < lo, nodes + TWO_PI, nodes)
                    own[ir, im, :, 0] = p(shifted)
                    own[ir, im, :, 1] = p(shifted, 1)
                    continue
                jm = int(np.searchsorted(mach, t.mach[im]))
                clv = out[ir, jm, 0, :, 0]
                cdv = out[ir, jm, 1, :, 0]
                p = _pchip(xs, ys)
                inside = (nodes >= lo - 1e-12) & (nodes <= hi + 1e-12)
                v = np.empty(na)
                v[inside] = p(nodes[inside])
                i_hi = int(np.argmin(np.abs(nodes - hi)))
                i_lo = int(np.argmin(np.abs(nodes - lo)))
                cm_ext = np.empty(na)
                post_stall_moment_many(
                    np.ascontiguousarray(nodes), np.ascontiguousarray(clv), np.ascontiguousarray(cdv),
                    hi, ys[-1], clv[i_hi], cdv[i_hi], lo, ys[0], clv[i_lo], cdv[i_lo], cm_ext,
                )
                v[~inside] = cm_ext[~inside]
                slope = np.gradient(v, nodes)
                slope[inside] = p(nodes[inside], 1)
                own[ir, im, :, 0] = v
                own[ir, im, :, 1] = slope
        out[:, :, 2] = _interp_axis(t.mach, own, mach, axis=1)
    re_exp = sec.reynolds_drag_exponent if sec.reynolds[0] > 0 else 0.0
    return _NodeData(nodes, mach, sec.reynolds.copy(), out, re_exp)


def _hermite_refine(nd: _NodeData, nodes: np.ndarray) -> np.ndarray:
    """Values and slopes of nd's Hermite curves at new nodes (exact: same cubics)."""
    x = nd.alpha
    i = np.clip(np.searchsorted(x, nodes, side="right") - 1, 0, x.size - 2)
    h = x[i + 1] - x[i]
    s = (nodes - x[i]) / h
    v0 = nd.data[..., i, 0]
    m0 = nd.data[..., i, 1]
    v1 = nd.data[..., i + 1, 0]
    m1 = nd.data[..., i + 1, 1]
    s2, s3 = s * s, s * s * s
    val = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * h * m1
    der = ((6 * s2 - 6 * s) * v0 + (-6 * s2 + 6 * s) * v1) / h + (3 * s2 - 4 * s + 1) * m0 + (3 * s2 - 2 * s) * m1
    return np.stack([val, der], axis=-1)


def _pack(members: list[_NodeData], thicknesses: Sequence[float] | None):
    """Blob and base params for one section (thicknesses None) or a thickness family."""
    nodes = _merge_nodes(np.concatenate([m.alpha for m in members]))
    mach = np.unique(np.concatenate([m.mach for m in members]))
    re_grids = [m.reynolds for m in members]
    reynolds = np.unique(np.concatenate(re_grids))
    if reynolds.size > 1 and reynolds[0] <= 0:
        raise InputError("reynolds", reynolds, "known Reynolds numbers for every member of a family")
    logre = np.log10(reynolds) if reynolds[0] > 0 else np.zeros(1)
    datas = []
    for m in members:
        d = m.data if np.array_equal(m.alpha, nodes) else _hermite_refine(m, nodes)
        d = _interp_axis(m.mach, d, mach, axis=1)
        if m.reynolds.size != reynolds.size or not np.allclose(m.reynolds, reynolds):
            mlog = np.log10(m.reynolds) if m.reynolds[0] > 0 else np.zeros(1)
            d = _interp_axis(mlog, d, logre, axis=0)
        datas.append(d)
    data = np.stack(datas)  # nt, nr, nm, 3, na, 2
    na = nodes.size
    hmin = float(np.min(np.diff(nodes)))
    nmap = int(min(MAX_MAP, max(na, math.ceil(TWO_PI / hmin))))
    scale = nmap / TWO_PI
    starts = -math.pi + np.arange(nmap) / scale
    idx = np.clip(np.searchsorted(nodes, starts, side="right") - 1, 0, na - 2).astype(float)
    thick = np.asarray(thicknesses if thicknesses is not None else [0.0], dtype=float)
    blob = np.concatenate([nodes, mach, logre, thick, idx, data.ravel()])
    blob.setflags(write=False)
    p = np.zeros(N_PARAMS)
    p[P_TAB_OFFSET] = 0
    p[P_TAB_NALPHA] = na
    p[P_TAB_NMACH] = mach.size
    p[P_TAB_NRE] = logre.size
    p[P_TAB_NTHICK] = thick.size
    p[P_TAB_THICKNESS] = thick[0]
    p[P_TAB_NMAP] = nmap
    p[P_TAB_MAP_SCALE] = scale
    p[P_TAB_RE_EXP] = max(m.re_exp for m in members)
    p[P_TAB_CD_SCALE] = 1.0
    return blob, p
