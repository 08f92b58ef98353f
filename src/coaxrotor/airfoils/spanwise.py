"""Sections that vary along the span: a family of tables interpolated by thickness ratio.

A :class:`ThicknessFamily` packs tabulated sections of several thickness ratios (NACA 0012,
0015, ..., 0030 for example) into one compiled blob on common alpha, Mach and Reynolds grids; a
:class:`ThicknessInterpolatedSection` is the family at one thickness ratio. All stations of a
blade built from one family share the blob (``pack_sections`` stores it once) and differ only in
the thickness ratio carried in their parameters, so spanwise variation costs nothing extra in the
kernels: the lookup interpolates linearly in t/c between the two neighbouring members
(clamped, with a warning, outside the family's range).

For a ``Blade`` (``coaxrotor.geometry``) with a ``thickness`` distribution use
:func:`with_thickness_sections`; :func:`sections_by_thickness` gives the callable ``r -> section``
that ``Blade.section`` accepts. A blade may also list one section per entry of ``stations``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cached_property
from typing import Callable, Sequence

import numpy as np

from .._validation import InputError, finite_float
from .base import KIND_TABLE, P_TAB_CD_SCALE, P_TAB_THICKNESS, CompiledSection, SectionCoefficients
from .kernels import evaluate_compiled_full
from .tables import TableRangeWarning, TabulatedSection, _check_range, _default_re, _linear_lift, _node_data, _pack


@dataclass(frozen=True, eq=False)
class ThicknessFamily:
    """Tabulated sections of increasing thickness ratio, interpolated linearly in t/c.

    Parameters
    ----------
    sections : tuple of TabulatedSection
        The members, each with its ``thickness`` set unless ``thicknesses`` is given.
    thicknesses : tuple of float, optional
        t/c [-] of each member (default: the members' ``thickness``), distinct; the members are
        sorted by it.
    name : str, optional
        Label used in warnings.
    """

    sections: tuple
    thicknesses: tuple | None = None
    name: str = ""

    def __post_init__(self):
        secs = tuple(self.sections)
        if len(secs) < 1:
            raise InputError("sections", secs, "at least one tabulated section")
        for s in secs:
            if not isinstance(s, TabulatedSection):
                raise InputError("sections", s, "TabulatedSection members")
        if self.thicknesses is None:
            th = [s.thickness for s in secs]
            if any(t is None for t in th):
                raise InputError("thicknesses", None, "a thickness per member (or members with .thickness set)")
        else:
            th = [finite_float("thicknesses", t) for t in self.thicknesses]
            if len(th) != len(secs):
                raise InputError("thicknesses", self.thicknesses, f"{len(secs)} values, one per section")
        order = np.argsort(th)
        th = tuple(float(th[k]) for k in order)
        secs = tuple(secs[k] for k in order)
        if any(b <= a for a, b in zip(th[:-1], th[1:])):
            raise InputError("thicknesses", th, "distinct thickness ratios")
        if th[0] <= 0 or th[-1] >= 1:
            raise InputError("thicknesses", th, "thickness ratios in (0, 1)")
        object.__setattr__(self, "sections", secs)
        object.__setattr__(self, "thicknesses", th)
        object.__setattr__(self, "_warned", set())

    @property
    def label(self) -> str:
        """The name, or 'thickness family'."""
        return self.name or "thickness family"

    @property
    def thickness_range(self) -> tuple[float, float]:
        """(thinnest, thickest) member's t/c [-]."""
        return self.thicknesses[0], self.thicknesses[-1]

    @property
    def mach_range(self) -> tuple[float, float]:
        """(lowest, highest) Mach number [-] covered by every member."""
        r = [s.mach_range for s in self.sections]
        return max(x[0] for x in r), min(x[1] for x in r)

    @cached_property
    def reynolds(self) -> np.ndarray:
        """Every Reynolds number [-] tabulated by a member, sorted."""
        return np.unique(np.concatenate([s.reynolds for s in self.sections]))

    @cached_property
    def _packed(self):
        return _pack([_node_data(s) for s in self.sections], self.thicknesses)

    def at(self, thickness: float, drag_scale: float = 1.0) -> "ThicknessInterpolatedSection":
        """Return the family at one thickness ratio (clamped to the family's range, warning once).

        Parameters
        ----------
        thickness : float
            t/c [-].
        drag_scale : float, optional
            Factor on the drag coefficient (default 1: as tabulated).

        Returns
        -------
        ThicknessInterpolatedSection
        """
        return ThicknessInterpolatedSection(self, float(thickness), float(drag_scale))

    def check_range(self, reynolds=None, mach=None) -> None:
        """Warn once per kind if a Mach or Reynolds number is outside the family's tables.

        Parameters
        ----------
        reynolds : array_like, optional
            Station Reynolds numbers [-].
        mach : array_like, optional
            Station Mach numbers [-].
        """
        _check_range(self, self.label, self.mach_range, self.reynolds, reynolds, mach,
                     max(s.reynolds_drag_exponent for s in self.sections))

    def _check_thickness(self, t: float, stacklevel: int = 4) -> None:
        lo, hi = self.thickness_range
        if (t < lo - 1e-12 or t > hi + 1e-12) and "thickness" not in self._warned:
            self._warned.add("thickness")
            warnings.warn(
                f"{self.label}: thickness ratio {t:.4g} is outside the family's range [{lo:g}, {hi:g}]; the "
                f"section of t/c = {lo if t < lo else hi:g} is used",
                TableRangeWarning,
                stacklevel=stacklevel,
            )


@dataclass(frozen=True, eq=False)
class ThicknessInterpolatedSection:
    """A :class:`ThicknessFamily` at one thickness ratio (a section model).

    Parameters
    ----------
    family : ThicknessFamily
        The family.
    thickness : float
        t/c [-] (clamped to the family's range in the kernels, with a warning).
    drag_scale : float, optional
        Factor on the drag coefficient (> 0; default 1), e.g. a profile-drag level fitted once per rotor.
    """

    family: ThicknessFamily
    thickness: float
    drag_scale: float = 1.0

    def __post_init__(self):
        if not isinstance(self.family, ThicknessFamily):
            raise InputError("family", self.family, "a ThicknessFamily")
        if not finite_float("drag_scale", self.drag_scale) > 0:
            raise InputError("drag_scale", self.drag_scale, "a positive factor")
        t = finite_float("thickness", self.thickness)
        self.family._check_thickness(t, stacklevel=5)

    @property
    def name(self) -> str:
        """Label: the family's and the thickness ratio."""
        return f"{self.family.label} at t/c = {self.thickness:.4g}"

    def compile(self) -> CompiledSection:
        """Return the section packed for the compiled kernels (the family's shared blob, this t/c and drag scale)."""
        blob, params = self.family._packed
        p = params.copy()
        lo, hi = self.family.thickness_range
        p[P_TAB_THICKNESS] = min(max(self.thickness, lo), hi)
        p[P_TAB_CD_SCALE] = self.drag_scale
        return CompiledSection(KIND_TABLE, p, blob)

    def check_range(self, reynolds=None, mach=None) -> None:
        """Warn once per kind if a Mach or Reynolds number is outside the family's tables.

        Parameters
        ----------
        reynolds : array_like, optional
            Station Reynolds numbers [-].
        mach : array_like, optional
            Station Mach numbers [-].
        """
        self.family.check_range(reynolds, mach)

    def evaluate(self, alpha, reynolds=None, mach=None) -> SectionCoefficients:
        """Return the coefficients at ``alpha``, Reynolds and Mach number (broadcast).

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad] (any angle).
        reynolds : array_like, optional
            Chord Reynolds number [-].
        mach : array_like, optional
            Mach number [-] (None: 0).

        Returns
        -------
        SectionCoefficients
            cl, cd, cm [-].
        """
        _check_range(self.family, self.family.label, self.family.mach_range, self.family.reynolds, reynolds, mach,
                     max(s.reynolds_drag_exponent for s in self.family.sections), 4)
        cl, cd, cm, _, _ = evaluate_compiled_full(self.compile(), alpha, reynolds, mach)
        return SectionCoefficients(cl=cl, cd=cd, cm=cm)

    def derivatives(self, alpha, reynolds=None, mach=None):
        """Return (dcl/dalpha, dcd/dalpha) [1/rad] as the compiled kernels see them.

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad] (any angle).
        reynolds : array_like, optional
            Chord Reynolds number [-].
        mach : array_like, optional
            Mach number [-] (None: 0).
        """
        _, _, _, dcl, dcd = evaluate_compiled_full(self.compile(), alpha, reynolds, mach)
        return dcl, dcd

    def linear_lift(self, reynolds=None) -> tuple[float, float]:
        """Return (lift slope [1/rad], zero-lift angle [rad]) at the lowest Mach number.

        See ``TabulatedSection.linear_lift``.

        Parameters
        ----------
        reynolds : float, optional
            Reynolds number [-] (default the family's middle value).
        """
        return _linear_lift(self.compile(), self.family.mach_range[0], _default_re(self.family.reynolds, reynolds))


def sections_by_thickness(family: ThicknessFamily, thickness,
                          drag_scale: float = 1.0) -> Callable[[float], ThicknessInterpolatedSection]:
    """Return the callable ``r -> family.at(t(r), drag_scale)`` for ``Blade.section``.

    Parameters
    ----------
    family : ThicknessFamily
        The family.
    thickness : float, callable or tuple
        t/c [-]: a number, a callable of the non-dimensional radius r, or a pair ``(stations, values)``
        interpolated linearly.
    drag_scale : float, optional
        Factor on the drag coefficient (default 1: as tabulated).

    Returns
    -------
    callable
        r -> ThicknessInterpolatedSection (with a ``family`` attribute).
    """
    if callable(thickness):
        fun = thickness
    elif isinstance(thickness, tuple) and len(thickness) == 2:
        st = np.asarray(thickness[0], dtype=float)
        va = np.asarray(thickness[1], dtype=float)
        if st.shape != va.shape or st.ndim != 1 or st.size < 2 or np.any(np.diff(st) <= 0):
            raise InputError("thickness", thickness, "(stations, values): equal-length 1-D arrays, stations increasing")

        def fun(r):
            return np.interp(r, st, va)
    else:
        t0 = finite_float("thickness", thickness)

        def fun(r):
            return t0

    def section(r: float) -> ThicknessInterpolatedSection:
        t = float(np.asarray(fun(np.asarray(float(r))), dtype=float))
        if not math.isfinite(t):
            raise InputError("thickness", t, f"a finite thickness ratio at r = {r}")
        return family.at(t, drag_scale)

    section.family = family  # for introspection
    return section


def with_thickness_sections(blade, family: ThicknessFamily, drag_scale: float = 1.0):
    """Return a copy of ``blade`` whose section at each radius is ``family`` at the blade's thickness.

    Parameters
    ----------
    blade : Blade
        A blade with a ``thickness`` distribution (``coaxrotor.geometry.Blade.thickness``).
    family : ThicknessFamily
        The family.
    drag_scale : float, optional
        Factor on the drag coefficient (default 1: as tabulated).

    Returns
    -------
    Blade
    """
    if getattr(blade, "thickness", None) is None:
        raise InputError("blade.thickness", None, "a thickness distribution on the blade")
    return blade.replace(section=sections_by_thickness(family, blade.thickness_at, drag_scale))


def sections_per_station(family: ThicknessFamily, thicknesses: Sequence[float], drag_scale: float = 1.0) -> list:
    """Return one section per entry of a blade's ``stations``: ``family.at(t)`` for each thickness.

    Parameters
    ----------
    family : ThicknessFamily
        The family.
    thicknesses : sequence of float
        t/c [-] at the stations.
    drag_scale : float, optional
        Factor on the drag coefficient (default 1: as tabulated).

    Returns
    -------
    list of ThicknessInterpolatedSection
    """
    return [family.at(float(t), drag_scale) for t in thicknesses]
