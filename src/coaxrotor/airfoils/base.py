"""The section-model protocol shared by every solver (BEMT, free wake, optimiser).

A section model maps (angle of attack [rad], Reynolds number, Mach number) to section coefficients
(cl, cd, cm). Two faces:

* a Python face, :meth:`SectionModel.evaluate`, vectorised with numpy broadcasting, for users, plots
  and tests;
* a compiled face, :meth:`SectionModel.compile`, that packs the model into plain arrays
  (:class:`CompiledSection`) which the numba kernels evaluate with
  :func:`coaxrotor.airfoils.kernels.section_eval`. The two faces must agree to round-off; the tests
  check it for every model.

Compiled layout (one row per blade station; see ``kernels.py`` for the evaluation):

``kind``   int: ``KIND_ANALYTIC`` or ``KIND_TABLE``
``params`` float[N_PARAMS]: model parameters (analytic) or table offsets and sizes (table)
``blob``   float[:]: table data shared by all stations (empty for analytic models)

A table blob may hold a family of sections of different thickness ratios on common grids
(``P_TAB_NTHICK`` > 1); each station then carries its own thickness in ``P_TAB_THICKNESS`` while
all stations share one blob object, so :func:`pack_sections` stores it once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

KIND_ANALYTIC = 0
KIND_TABLE = 1
N_PARAMS = 24

# Analytic parameter slots (see AnalyticSection and kernels.section_eval).
P_CLA = 0  # lift-curve slope at low Mach [1/rad]
P_ALPHA0 = 1  # zero-lift angle [rad]
P_D0 = 2  # drag polar Cd = d0 + d1*alpha_e + d2*alpha_e**2, alpha_e = alpha - alpha0
P_D1 = 3
P_D2 = 4
P_CLMAX = 5
P_CLMIN = 6
P_STALL = 7  # 0: clip cl at Cl_max/Cl_min (paper); 1: Viterna to +-180 deg; 2: flat plate
P_COMPRESS = 8  # 0: none; 1: Prandtl-Glauert on the lift; 2: Karman-Tsien
P_MACH_CAP = 9  # compressibility factor evaluated at min(M, cap)
P_DRAG_RISE = 10  # 0: none; 1: Korn drag divergence + Lock's fourth-power law
P_KORN_KA = 11  # Korn technology factor (0.87 conventional, 0.95 supercritical)
P_THICKNESS = 12  # thickness ratio t/c
P_CD_MAX = 13  # flat-plate drag at 90 deg (Viterna)
P_RE_REF = 14  # Reynolds scaling of the drag polar: cd * (Re_ref / Re)**n
P_RE_EXP = 15
P_CM0 = 16  # pitching moment about the quarter chord (constant below stall)
P_REV_LIFT = 17  # reverse-flow lift factor (0.7, AirfoilPrep) used beyond 90 deg
P_STALL_BLEND = 18  # flat-plate post-stall: blend width [rad] from the stall point
# Table slots (see kernels.table_core for the blob layout)
# Slots shared by every kind: the attached-flow linear-lift estimate (slope [1/rad], zero-lift angle),
# written by the BEMT's prepare step from ``linear_lift()`` and used only for initial guesses.
P_GUESS_SLOPE = 22
P_GUESS_ALPHA0 = 23
P_TAB_OFFSET = 0  # start of this table in the blob
P_TAB_NALPHA = 1  # alpha nodes (the grid spans -pi..pi)
P_TAB_NMACH = 2  # Mach nodes
P_TAB_NRE = 3  # Reynolds nodes (log10 Re stored)
P_TAB_NTHICK = 4  # thickness-ratio nodes (1 for a single section)
P_TAB_THICKNESS = 5  # this station's thickness ratio (used when NTHICK > 1)
P_TAB_NMAP = 6  # entries of the uniform alpha -> interval index map (O(1) lookup)
P_TAB_MAP_SCALE = 7  # nmap / (2 pi): map index = int((alpha + pi) * scale)
P_TAB_RE_EXP = 8  # drag scaling (Re_edge / Re)**n outside the Reynolds range (0: hold)
P_TAB_CD_SCALE = 9  # factor on the tabulated drag (1: as tabulated)


@dataclass(frozen=True)
class SectionCoefficients:
    """Section coefficients from :meth:`SectionModel.evaluate` (arrays broadcast to a common shape).

    Parameters
    ----------
    cl : numpy.ndarray
        Lift coefficient [-].
    cd : numpy.ndarray
        Drag coefficient [-].
    cm : numpy.ndarray
        Pitching-moment coefficient about the quarter chord [-].
    """

    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray


@dataclass(frozen=True)
class CompiledSection:
    """A section model packed for the compiled kernels (see the module docstring for the layout).

    Parameters
    ----------
    kind : int
        Model kind code (``KIND_*`` of this module) the kernels dispatch on.
    params : numpy.ndarray, shape (N_PARAMS,)
        The model's parameters (``P_*`` indices; for a table its offset and sizes in ``blob``).
    blob : numpy.ndarray
        Table data (may be empty for an analytic model).
    """

    kind: int
    params: np.ndarray  # (N_PARAMS,)
    blob: np.ndarray  # table data (may be empty)


@runtime_checkable
class SectionModel(Protocol):
    """Anything with these methods can be a blade section."""

    def evaluate(self, alpha, reynolds=None, mach=None) -> SectionCoefficients:
        """Coefficients at angle of attack ``alpha`` [rad].

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad].
        reynolds : array_like, optional
            Chord Reynolds number [-] (None: the model's reference value).
        mach : array_like, optional
            Mach number [-] (None: incompressible).

        Returns
        -------
        SectionCoefficients
            cl, cd, cm broadcast to a common shape.
        """

    def compile(self) -> CompiledSection:
        """Pack into arrays for the numba kernels."""

    def linear_lift(self) -> tuple[float, float]:
        """(lift slope [1/rad], zero-lift angle [rad]) of the attached-flow range at low Mach.

        Used for initial guesses and for the paper's closed-form inflow (Eq. 15)."""


def pack_sections(compiled: list[CompiledSection]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stack per-station compiled sections into the kernels' arrays.

    Table offsets are rebased into one shared blob; identical blobs are stored once.

    Parameters
    ----------
    compiled : list of CompiledSection
        One compiled section per blade station.

    Returns
    -------
    tuple of numpy.ndarray
        ``(kind[n], params[n, N_PARAMS], blob)``; the kinds are int8 where every station is analytic
        (the kernels then compile without the table code, ``kernels.analytic_only_kind``), else int64.
    """
    n = len(compiled)
    kinds = np.empty(n, dtype=np.int64)
    params = np.empty((n, N_PARAMS), dtype=np.float64)
    pieces: list[np.ndarray] = []
    seen: dict[int, int] = {}
    total = 0
    for i, c in enumerate(compiled):
        kinds[i] = c.kind
        params[i] = c.params
        if c.kind == KIND_TABLE:
            key = id(c.blob)
            if key not in seen:
                seen[key] = total
                pieces.append(np.asarray(c.blob, dtype=np.float64))
                total += c.blob.size
            params[i, P_TAB_OFFSET] = seen[key] + c.params[P_TAB_OFFSET]
    if not pieces:
        # every station analytic: the kinds as int8, the type from which the kernels compile without
        # the table code (kernels.analytic_only_kind)
        kinds = kinds.astype(np.int8)
        blob = np.zeros(1)
    elif len(pieces) == 1:
        blob = pieces[0]  # one shared table (e.g. a thickness family): no copy
    else:
        blob = np.concatenate(pieces)
    return kinds, params, blob


def check_operating_range(sections, reynolds, mach) -> None:
    """Warn (once per table) where stations ask a table for Mach or Reynolds numbers it does not
    cover. ``sections``: one model per station (or one for all); ``reynolds``, ``mach``: the
    stations' values (e.g. a BEMT result's ``reynolds`` and ``mach``). Models without tables
    (analytic) are skipped. The compiled kernels extrapolate silently; call this from Python
    after (or before) a solve.

    Parameters
    ----------
    sections : SectionModel or list of SectionModel
        One model per station, or one for all.
    reynolds : array_like
        Chord Reynolds numbers [-] of the stations.
    mach : array_like
        Mach numbers [-] of the stations.
    """
    re = np.atleast_1d(np.asarray(reynolds, dtype=float))
    ma = np.atleast_1d(np.asarray(mach, dtype=float))
    if not isinstance(sections, (list, tuple)):
        sections = [sections] * max(re.size, ma.size)
    groups: dict[int, tuple] = {}
    for i, s in enumerate(sections):
        check = getattr(getattr(s, "family", s), "check_range", None)
        if check is None:
            continue
        key = id(getattr(s, "family", s))
        groups.setdefault(key, (check, []))[1].append(i)
    for check, idx in groups.values():
        idx = np.asarray(idx)
        check(reynolds=re[idx] if re.size > 1 else re, mach=ma[idx] if ma.size > 1 else ma)
