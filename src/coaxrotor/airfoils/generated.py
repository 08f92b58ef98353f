"""NACA 4-digit section tables generated with NeuralFoil, with documented compressibility.

NeuralFoil (P. Sharpe, https://github.com/peterdsharpe/NeuralFoil, MIT licence; a neural network
trained on XFOIL analyses, shipped with its weights so it runs offline) gives incompressible
polars cl, cd, cm (alpha, Re) for any airfoil shape. It is optional (``pip install neuralfoil``,
the ``neuralfoil`` extra): its output for the NACA 00xx sections the project needs is cached in
``coaxrotor/data/airfoils/naca00xx_neuralfoil_polars.csv``, so runs are reproducible without it.

Generation (:func:`neuralfoil_polars`): NeuralFoil model ``"xlarge"``, amplification factor
n_crit = 9 (XFOIL's default, a quiet tunnel) and one of two transition settings:

* ``"tripped"``: transition fixed at 5% chord on both surfaces (the grit location of Ladson,
  NASA TM-4074, 1988). The default: rotor blades in service run with largely turbulent boundary
  layers (leading-edge contamination, erosion, the other rotor's wake);
* ``"free"``: free transition (a clean, smooth section in smooth flow).

Symmetric sections are symmetrised (cl, cm odd and cd even in alpha; NeuralFoil is symmetric to
a few 1e-4 only). Points whose NeuralFoil ``analysis_confidence`` falls below ``min_confidence``
(default 0.5; low confidence is typical deep in stall) are dropped from the outer end of each
polar, so the post-stall model takes over there.

Compressibility (:func:`compressible_polar`), applied to the cached M = 0 polars at each Mach
number of the table, by similarity scaling of the trusted incompressible polar about its zero-lift
angle alpha_0 (:func:`zero_lift_angle_deg`): with the mapped angle
alpha' = alpha_0 + (alpha - alpha_0) g / r,
cl(alpha, M) = r cl0(alpha'), cd = cd0(alpha') + cd_wave, cm = cm0(alpha'), where

1. g = 1/beta, beta = sqrt(1 - M^2) (Prandtl-Glauert; Mach number capped at ``mach_cap``), so the
   lift slope at zero lift follows Prandtl-Glauert and the zero-lift angle does not move with the
   Mach number (Prandtl-Glauert similarity: the lift of a thin cambered section at a given
   incidence scales by 1/beta). For the symmetric NACA 00xx sections alpha_0 = 0 and the map is
   alpha' = alpha g / r;
2. r = r(M) = Cn1(M) / Cn1(0.3), Cn1 the critical (stall-onset) normal-force coefficient of the
   NACA 0012 in the Leishman-Beddoes model (Leishman & Beddoes, "A semi-empirical model for dynamic
   stall", J. AHS 34(3), 1989: Cn1 = 1.45, 1.2, 1.05, 0.92 at M = 0.3, 0.4, 0.5, 0.6); r = 1 below
   M = 0.3, held at r(0.6) = 0.634 above M = 0.6, where Cn1 marks shock-induced separation onset
   rather than maximum lift. So Cl_max(M) = r Cl_max,0 and the stall keeps its incompressible
   shape, moving to alpha_0 + (alpha_s,0 - alpha_0) r / g. The same ratio is used for every
   thickness (an assumption: the model's data are for the NACA 0012). ``stall_mach="none"``: r = 1;
3. cd_wave: Korn's relation with Lock's law at the compressible cl (``kernels.korn_drag_rise``,
   kappa_a = 0.87 for conventional sections: M_dd = 0.75 at zero lift for the NACA 0012);
4. beyond the scaled polar: the Viterna extension of :class:`TabulatedSection`.
"""

from __future__ import annotations

import math
from datetime import datetime, timezone
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Sequence

import numpy as np

from .._validation import InputError, choice, in_range
from .kernels import compressibility_factor, korn_drag_rise
from .spanwise import ThicknessFamily, ThicknessInterpolatedSection
from .tables import TabulatedSection

TRANSITIONS = {
    "tripped": {"n_crit": 9.0, "xtr_upper": 0.05, "xtr_lower": 0.05},
    "free": {"n_crit": 9.0, "xtr_upper": 1.0, "xtr_lower": 1.0},
}
NEURALFOIL_MODEL = "xlarge"
CACHE_THICKNESSES = (0.09, 0.12, 0.15, 0.18, 0.21, 0.24, 0.27, 0.30, 0.33)
CACHE_REYNOLDS = (2e5, 5e5, 1e6, 2e6, 3e6, 6e6, 1e7)
CACHE_ALPHA_DEG = tuple(np.round(np.arange(-24.0, 24.0 + 1e-9, 0.5), 2))
DEFAULT_MACH = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.725, 0.75, 0.775, 0.8, 0.825, 0.85, 0.875, 0.9)
POLAR_CACHE = "naca00xx_neuralfoil_polars.csv"
NACA0012_TABLE = "naca0012.csv"
NACA0012_C81 = "naca0012_re3e6.c81"
STALL_MACH_MODELS = ("leishman-beddoes", "none")
GENERATOR_COMPRESSIBILITY = ("prandtl-glauert", "none")
LB_HOLD_MACH = 0.6  # the Cn1 ratio is held beyond this Mach number (see clmax_mach_ratio)
# Leishman & Beddoes (1989), NACA 0012: critical normal force Cn1 against Mach number
LB_MACH = np.array([0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8])
LB_CN1 = np.array([1.45, 1.2, 1.05, 0.92, 0.68, 0.5, 0.18])
CSV_POLAR_COLUMNS = ("transition", "thickness", "reynolds", "alpha_deg", "cl", "cd", "cm", "confidence")


def data_path(name: str) -> Path:
    """Return the path of a file shipped in ``coaxrotor/data/airfoils``.

    Parameters
    ----------
    name : str
        The file name.
    """
    return Path(str(resources.files("coaxrotor").joinpath("data", "airfoils", name)))


def naca4_code(thickness: float, camber: float = 0.0, camber_position: float = 0.4) -> str:
    """Return the NACA 4-digit designation, e.g. ``naca4_code(0.12) == "naca0012"``, (0.12, 0.02, 0.4) -> "naca2412".

    Parameters
    ----------
    thickness : float
        t/c [-], in [0.01, 0.99].
    camber : float, optional
        Maximum camber / chord [-] (default 0).
    camber_position : float, optional
        Chordwise position of the maximum camber / chord [-] (default 0.4).
    """
    in_range("thickness", thickness, 0.01, 0.99)
    in_range("camber", camber, 0.0, 0.095)
    in_range("camber_position", camber_position, 0.0, 0.9)
    m = int(round(camber * 100))
    p = int(round(camber_position * 10)) if m else 0
    t = int(round(thickness * 100))
    return f"naca{m}{p}{t:02d}"


def _require_neuralfoil():
    try:
        import aerosandbox as asb
        import neuralfoil as nf
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "generating new polars needs NeuralFoil: pip install neuralfoil (or the 'neuralfoil' extra of "
            "coaxrotor); the shipped NACA 00xx polars need nothing extra"
        ) from exc
    return nf, asb


def neuralfoil_polars(
    airfoil: str,
    reynolds: Sequence[float],
    alpha_deg: Sequence[float] = CACHE_ALPHA_DEG,
    *,
    transition: str = "tripped",
    model_size: str = NEURALFOIL_MODEL,
    symmetric: bool | None = None,
) -> dict[str, np.ndarray]:
    """Incompressible NeuralFoil polars of one section.

    Symmetric sections (default: NACA "naca00xx") are symmetrised on an alpha grid symmetric about zero.

    Parameters
    ----------
    airfoil : str
        A NACA 4-digit name ("naca0015") or anything ``aerosandbox.Airfoil`` accepts.
    reynolds : sequence of float
        Chord Reynolds numbers [-].
    alpha_deg : sequence of float, optional
        Angles of attack [deg] (default ``CACHE_ALPHA_DEG``, -24..24 by 0.5).
    transition : str, optional
        ``"tripped"`` (default) or ``"free"`` (:data:`TRANSITIONS`).
    model_size : str, optional
        NeuralFoil model (default ``"xlarge"``).
    symmetric : bool, optional
        Symmetrise (cl, cm odd, cd even in alpha); default: for "naca00" names.

    Returns
    -------
    dict
        ``cl``, ``cd``, ``cm``, ``confidence`` as (n_reynolds, n_alpha) arrays [-], with the
        ``reynolds`` and ``alpha_deg`` [deg] grids.
    """
    choice("transition", transition, tuple(TRANSITIONS))
    nf, asb = _require_neuralfoil()
    af = asb.Airfoil(airfoil)
    if af.coordinates is None:
        raise InputError("airfoil", airfoil, "a shape aerosandbox.Airfoil knows (e.g. 'naca0012')")
    re = np.asarray(reynolds, dtype=float)
    a = np.asarray(alpha_deg, dtype=float)
    A, R = np.meshgrid(a, re)
    out = nf.get_aero_from_airfoil(af, alpha=A.ravel(), Re=R.ravel(), model_size=model_size, **TRANSITIONS[transition])
    res = {k: np.asarray(out[v], dtype=float).reshape(R.shape) for k, v in
           (("cl", "CL"), ("cd", "CD"), ("cm", "CM"), ("confidence", "analysis_confidence"))}
    if symmetric is None:
        symmetric = airfoil.lower().startswith("naca00")
    if symmetric:
        if not np.allclose(a, -a[::-1]):
            raise InputError("alpha_deg", a, "a grid symmetric about 0 to symmetrise a symmetric section")
        res["cl"] = 0.5 * (res["cl"] - res["cl"][:, ::-1])
        res["cm"] = 0.5 * (res["cm"] - res["cm"][:, ::-1])
        res["cd"] = 0.5 * (res["cd"] + res["cd"][:, ::-1])
        res["confidence"] = np.minimum(res["confidence"], res["confidence"][:, ::-1])
    res["reynolds"] = re
    res["alpha_deg"] = a
    return res


def write_polar_cache(path, entries, *, note: str = "") -> Path:
    """Write NeuralFoil polars as a CSV cache with provenance comment lines.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    entries : list of tuple
        ``[(transition, thickness t/c, polars dict)]`` (:func:`neuralfoil_polars`).
    note : str, optional
        A further comment line.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import neuralfoil

    path = Path(path)
    lines = [
        "# Incompressible section polars (M = 0) generated with NeuralFoil "
        f"{getattr(neuralfoil, '__version__', '?')} (P. Sharpe, MIT licence, github.com/peterdsharpe/NeuralFoil),",
        f"# model_size = {NEURALFOIL_MODEL!r}, n_crit = 9; transition 'tripped': forced at x/c = 0.05 on both surfaces "
        "(as Ladson, NASA TM-4074); 'free': free transition.",
        "# Symmetric NACA 00xx sections symmetrised (cl, cm odd, cd even in alpha). Written by "
        "coaxrotor.airfoils.generated.build_polar_cache on "
        f"{datetime.now(timezone.utc).strftime('%Y-%m-%d')}.",
        "# Columns: transition, thickness ratio t/c, Reynolds number, alpha [deg], cl, cd, cm (quarter chord), "
        "NeuralFoil analysis_confidence.",
    ]
    if note:
        lines.append("# " + note)
    lines.append(",".join(CSV_POLAR_COLUMNS))
    for transition, thickness, pol in entries:
        for ir, re_ in enumerate(pol["reynolds"]):
            for ia, a in enumerate(pol["alpha_deg"]):
                lines.append(
                    f"{transition},{thickness:.4g},{re_:.6g},{a:.6g},{pol['cl'][ir, ia]:.5f},{pol['cd'][ir, ia]:.6f},"
                    f"{pol['cm'][ir, ia]:.5f},{pol['confidence'][ir, ia]:.3f}"
                )
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def build_polar_cache(
    path=None,
    thicknesses: Sequence[float] = CACHE_THICKNESSES,
    reynolds: Sequence[float] = CACHE_REYNOLDS,
    alpha_deg: Sequence[float] = CACHE_ALPHA_DEG,
    transitions: Sequence[str] = ("tripped", "free"),
) -> Path:
    """Regenerate the NACA 00xx polar cache (needs NeuralFoil).

    Parameters
    ----------
    path : str or os.PathLike, optional
        The file (default: the shipped one).
    thicknesses : sequence of float, optional
        t/c [-] of the sections (default ``CACHE_THICKNESSES``).
    reynolds : sequence of float, optional
        Reynolds numbers [-] (default ``CACHE_REYNOLDS``).
    alpha_deg : sequence of float, optional
        Angles of attack [deg] (default ``CACHE_ALPHA_DEG``).
    transitions : sequence of str, optional
        Transition settings (default both).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    entries = []
    for tr in transitions:
        for t in thicknesses:
            entries.append((tr, float(t), neuralfoil_polars(naca4_code(t), reynolds, alpha_deg, transition=tr)))
    return write_polar_cache(path or data_path(POLAR_CACHE), entries)


@lru_cache(maxsize=8)
def read_polar_cache(path=None) -> dict:
    """Read a polar cache CSV (memoised); a malformed file raises ``AirfoilFileError`` naming the line.

    Parameters
    ----------
    path : str or os.PathLike, optional
        The file (default: the shipped NACA 00xx cache).

    Returns
    -------
    dict
        (transition, t/c) -> polars dict (``reynolds``, ``alpha_deg`` [deg], ``cl``, ``cd``, ``cm``,
        ``confidence``).
    """
    from .formats import AirfoilFileError

    path = Path(path) if path is not None else data_path(POLAR_CACHE)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise AirfoilFileError(path, None, f"cannot be read ({exc})") from None
    rows: dict[tuple[str, float], list] = {}
    header = None
    for i, line in enumerate(text.splitlines()):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        parts = [x.strip() for x in s.split(",")]
        if header is None:
            header = parts
            if tuple(header) != CSV_POLAR_COLUMNS:
                raise AirfoilFileError(path, i + 1, f"expected the columns {list(CSV_POLAR_COLUMNS)}, found {header}")
            continue
        if len(parts) != len(header):
            raise AirfoilFileError(path, i + 1, f"{len(parts)} values where the header has {len(header)}")
        try:
            vals = [float(x) for x in parts[1:]]
        except ValueError:
            raise AirfoilFileError(path, i + 1, f"not a row of numbers: {s[:60]!r}") from None
        rows.setdefault((parts[0], vals[0]), []).append(vals[1:])
    out = {}
    for key, r in rows.items():
        r = np.array(r)
        res = np.unique(r[:, 0])
        alpha = np.unique(r[:, 1])
        if r.shape[0] != res.size * alpha.size:
            raise AirfoilFileError(path, None, f"polars of {key} do not form a Reynolds x alpha grid")
        r = r[np.lexsort((r[:, 1], r[:, 0]))]
        shp = (res.size, alpha.size)
        out[key] = {
            "reynolds": res, "alpha_deg": alpha,
            "cl": r[:, 2].reshape(shp), "cd": r[:, 3].reshape(shp), "cm": r[:, 4].reshape(shp),
            "confidence": r[:, 5].reshape(shp),
        }
    return out


def clmax_mach_ratio(mach) -> np.ndarray:
    """Return r(M) = Cn1(M)/Cn1(0.3) of the NACA 0012 (Leishman & Beddoes 1989).

    1 below M = 0.3, linear between their Mach numbers, held at r(0.6) = 0.634 above M = 0.6 (beyond
    about 0.6 Cn1 marks the onset of shock-induced separation rather than the maximum static lift; the
    transonic losses are left to the Korn/Lock drag rise).

    Parameters
    ----------
    mach : array_like
        Mach number [-].
    """
    m = np.minimum(np.asarray(mach, dtype=float), LB_HOLD_MACH)
    return np.interp(m, LB_MACH, LB_CN1) / LB_CN1[0]


def trusted_range(conf: np.ndarray, min_confidence: float, i0: int) -> tuple[int, int]:
    """Return the largest index range (lo, hi) around i0 (alpha = 0) in which the confidence stays >= min_confidence.

    Parameters
    ----------
    conf : numpy.ndarray
        NeuralFoil's confidence [-] on the alpha grid.
    min_confidence : float
        Threshold [-].
    i0 : int
        Index of alpha = 0.
    """
    hi = i0
    while hi + 1 < conf.size and conf[hi + 1] >= min_confidence:
        hi += 1
    lo = i0
    while lo - 1 >= 0 and conf[lo - 1] >= min_confidence:
        lo -= 1
    return lo, hi


def zero_lift_angle_deg(alpha_deg, cl, *, upward: bool = True) -> float:
    """Zero of cl(alpha) nearest alpha = 0 (linear between grid points) [deg].

    ``upward=True``: only crossings where cl increases with alpha (the zero-lift angle of a polar
    with a positive lift slope); ``upward=False``: crossings either way, as the similarity map of
    :func:`compressible_polar` needs (thick sections at low Reynolds numbers can have a negative
    lift slope at zero lift: NeuralFoil's tripped NACA 0033 at Re <= 1e6, whose zero-lift angle is
    0 but whose nearest upward crossings are at -+1.5 to 3 deg). A zero on a grid point is returned
    exactly (so 0 for a symmetrised symmetric section).

    Parameters
    ----------
    alpha_deg : array_like
        Angle-of-attack grid [deg].
    cl : array_like
        Lift coefficient on the grid [-].
    upward : bool, optional
        Only crossings where cl increases (default True).

    Returns
    -------
    float
        The zero-lift angle [deg] (InputError where cl does not cross zero).
    """
    a = np.asarray(alpha_deg, dtype=float)
    c = np.asarray(cl, dtype=float)
    best = None
    for k in range(a.size - 1):
        c1, c2 = c[k], c[k + 1]
        if c1 == c2 or not (min(c1, c2) <= 0.0 <= max(c1, c2)) or (upward and c2 < c1):
            continue
        z = a[k] + (a[k + 1] - a[k]) * (c1 / (c1 - c2))
        if best is None or abs(z) < abs(best):
            best = z
    if best is None:
        raise InputError("cl", "no upward zero crossing" if upward else "no zero crossing", "a polar through zero lift")
    return float(best)


def compressible_polar(
    alpha_deg, cl0, cd0, cm0, confidence, thickness: float, mach: float, *,
    compressibility: str = "prandtl-glauert", stall_mach: str = "leishman-beddoes",
    korn_kappa: float = 0.87, mach_cap: float = 0.95, min_confidence: float = 0.5,
):
    """One incompressible polar at Mach number M (see module docstring): (cl, cd, cm) on the
    alpha grid [deg], NaN outside the kept range.

    Similarity scaling of the trusted incompressible polar about its zero-lift angle alpha_0: with
    g = 1/beta (Prandtl-Glauert, M capped at ``mach_cap``; 1 for ``compressibility="none"``),
    r = r(M) the Cl_max ratio (1 for ``stall_mach="none"``) and the mapped angle
    alpha' = alpha_0 + (alpha - alpha_0) g / r,
    cl(alpha) = r cl0(alpha'), cd(alpha) = cd0(alpha') + cd_wave(cl, M), cm(alpha) = cm0(alpha'),
    each incompressible curve read by PCHIP. The zero-lift angle is the same at every Mach number,
    the lift slope at zero lift is g times the incompressible one, Cl_max is r times it, and the
    stall keeps its shape (the drag bucket and the moment break move with the stall angle).

    The trusted range is the index range about alpha = 0 where ``confidence`` >= ``min_confidence``
    (:func:`trusted_range`), widened to at least one grid point either side of alpha = 0; alpha_0
    is the zero of cl0 there nearest alpha = 0 (:func:`zero_lift_angle_deg`, crossings either way:
    0 for a symmetric section), and cl0 must cross zero in that range (else InputError). Outside
    the range the result is NaN (the post-stall model of :class:`TabulatedSection` takes over).

    Parameters
    ----------
    alpha_deg : array_like
        Angle-of-attack grid [deg].
    cl0 : array_like
        Incompressible lift coefficient [-] on the grid.
    cd0 : array_like
        Incompressible drag coefficient [-].
    cm0 : array_like
        Incompressible quarter-chord moment coefficient [-].
    confidence : array_like
        NeuralFoil's confidence [-].
    thickness : float
        t/c [-] (drag rise).
    mach : float
        Mach number M [-].
    compressibility : str, optional
        ``"prandtl-glauert"`` (default) or ``"none"``.
    stall_mach : str, optional
        ``"leishman-beddoes"`` (default) or ``"none"``.
    korn_kappa : float, optional
        Korn's technology factor kappa_a (default 0.87).
    mach_cap : float, optional
        Mach number cap of the similarity factor and the drag rise (default 0.95).
    min_confidence : float, optional
        Confidence threshold of the trusted range (default 0.5).

    Returns
    -------
    tuple of numpy.ndarray
        cl, cd, cm [-] on the grid.
    """
    from scipy.interpolate import PchipInterpolator

    a = np.asarray(alpha_deg, dtype=float)
    cl0 = np.asarray(cl0, dtype=float)
    cd0 = np.asarray(cd0, dtype=float)
    cm0 = np.asarray(cm0, dtype=float)
    i0 = int(np.argmin(np.abs(a)))
    lo, hi = trusted_range(np.asarray(confidence), min_confidence, i0)
    lo = min(lo, i0 - 1)
    hi = max(hi, i0 + 1)
    sl = slice(lo, hi + 1)
    a0 = zero_lift_angle_deg(a[sl], cl0[sl], upward=False)
    g = 1.0 if compressibility == "none" else compressibility_factor(1, mach, mach_cap)
    r = float(clmax_mach_ratio(mach)) if stall_mach == "leishman-beddoes" else 1.0
    k = g / r
    ap = a0 + (a - a0) * k
    keep = (ap >= a[lo] - 1e-9) & (ap <= a[hi] + 1e-9)
    cl = np.full(a.size, np.nan)
    cd = np.full(a.size, np.nan)
    cm = np.full(a.size, np.nan)
    pl = PchipInterpolator(a[sl], cl0[sl])
    pd = PchipInterpolator(a[sl], cd0[sl])
    pm = PchipInterpolator(a[sl], cm0[sl])
    x = ap[keep]
    clk = r * pl(x)
    cl[keep] = clk
    cdw = np.array([korn_drag_rise(c, min(mach, mach_cap), thickness, korn_kappa)[0] for c in clk])
    cd[keep] = pd(x) + cdw
    cm[keep] = pm(x)
    return cl, cd, cm


def table_from_polars(
    polars: dict, thickness: float, *, mach: Sequence[float] = DEFAULT_MACH, name: str = "", source: str = "",
    compressibility: str = "prandtl-glauert", stall_mach: str = "leishman-beddoes", korn_kappa: float = 0.87,
    mach_cap: float = 0.95, min_confidence: float = 0.5, cd_max: float = 1.3,
) -> TabulatedSection:
    """Return a TabulatedSection (Re x Mach x alpha) built from incompressible polars (see module docstring).

    Parameters
    ----------
    polars : dict
        One thickness's polars (:func:`read_polar_cache`, :func:`neuralfoil_polars`).
    thickness : float
        t/c [-].
    mach : sequence of float, optional
        Mach numbers [-] of the table (default ``DEFAULT_MACH``, 0..0.9).
    name : str, optional
        The section's name.
    source : str, optional
        Provenance text.
    compressibility : str, optional
        ``"prandtl-glauert"`` (default) or ``"none"``.
    stall_mach : str, optional
        ``"leishman-beddoes"`` (default: Cl_max scaled by :func:`clmax_mach_ratio`) or ``"none"``.
    korn_kappa : float, optional
        Korn's technology factor kappa_a of the drag rise (default 0.87).
    mach_cap : float, optional
        Mach number cap (default 0.95).
    min_confidence : float, optional
        NeuralFoil confidence below which the polar is not trusted (default 0.5).
    cd_max : float, optional
        Flat-plate drag at 90 deg of the Viterna extension [-] (default 1.3).

    Returns
    -------
    TabulatedSection
    """
    choice("compressibility", compressibility, GENERATOR_COMPRESSIBILITY)
    choice("stall_mach", stall_mach, STALL_MACH_MODELS)
    in_range("min_confidence", min_confidence, 0.0, 1.0)
    m = np.asarray(mach, dtype=float)
    a = polars["alpha_deg"]
    nr = polars["reynolds"].size
    shape = (nr, m.size, a.size)
    cl = np.empty(shape)
    cd = np.empty(shape)
    cm = np.empty(shape)
    for ir in range(nr):
        for im, mm in enumerate(m):
            cl[ir, im], cd[ir, im], cm[ir, im] = compressible_polar(
                a, polars["cl"][ir], polars["cd"][ir], polars["cm"][ir], polars["confidence"][ir], thickness, float(mm),
                compressibility=compressibility, stall_mach=stall_mach, korn_kappa=korn_kappa, mach_cap=mach_cap,
                min_confidence=min_confidence,
            )
    return TabulatedSection.from_arrays(
        np.radians(a), cl, cd, cm, mach=m, reynolds=polars["reynolds"], name=name, source=source,
        thickness=thickness, cd_max=cd_max,
    )


def _source_text(transition, compressibility, stall_mach, korn_kappa) -> str:
    return (
        f"NeuralFoil {NEURALFOIL_MODEL} polars (n_crit 9, transition {transition}) at M = 0, cached in "
        f"{POLAR_CACHE}; compressibility {compressibility} on cl and cm, Cl_max(M) "
        f"{'scaled by the Leishman-Beddoes (1989) NACA 0012 Cn1(M) ratio' if stall_mach != 'none' else 'not limited'}, "
        f"Korn/Lock drag rise (kappa_a = {korn_kappa:g}); Viterna extension to +-180 deg "
        "(coaxrotor.airfoils.generated)"
    )


@lru_cache(maxsize=16)
def naca4_family(
    transition: str = "tripped", *, mach: tuple = DEFAULT_MACH, compressibility: str = "prandtl-glauert",
    stall_mach: str = "leishman-beddoes", korn_kappa: float = 0.87, min_confidence: float = 0.5,
    cd_max: float = 1.3, thicknesses: tuple | None = None, cache: str | None = None,
) -> ThicknessFamily:
    """Return the NACA 00xx family from the cached NeuralFoil polars (memoised).

    Compressibility applied, interpolated linearly in t/c.

    t/c 0.09 to 0.33 by 0.03, Re 2e5 to 1e7 (module docstring).

    Parameters
    ----------
    transition : str, optional
        ``"tripped"`` (default) or ``"free"``.
    mach : tuple of float, optional
        Mach numbers [-] of the tables (default ``DEFAULT_MACH``).
    compressibility : str, optional
        ``"prandtl-glauert"`` (default) or ``"none"``.
    stall_mach : str, optional
        ``"leishman-beddoes"`` (default: Cl_max scaled by :func:`clmax_mach_ratio`) or ``"none"``.
    korn_kappa : float, optional
        Korn's technology factor kappa_a of the drag rise (default 0.87).
    min_confidence : float, optional
        NeuralFoil confidence below which the polar is not trusted (default 0.5).
    cd_max : float, optional
        Flat-plate drag at 90 deg of the Viterna extension [-] (default 1.3).
    thicknesses : tuple of float, optional
        A subset of the cached t/c.
    cache : str, optional
        Another polar cache file (:func:`build_polar_cache`).

    Returns
    -------
    ThicknessFamily
    """
    choice("transition", transition, tuple(TRANSITIONS))
    polars = read_polar_cache(cache)
    avail = sorted(t for (tr, t) in polars if tr == transition)
    if not avail:
        raise InputError("transition", transition, f"a transition present in the polar cache ({sorted(polars)})")
    use = avail if thicknesses is None else [float(t) for t in thicknesses]
    for t in use:
        if not any(abs(t - x) < 1e-9 for x in avail):
            raise InputError("thicknesses", t, f"cached thickness ratios {avail}")
    src = _source_text(transition, compressibility, stall_mach, korn_kappa)
    members = [
        table_from_polars(
            polars[(transition, t)], t, mach=mach, name=f"NACA 00{int(round(t * 100)):02d} ({transition})", source=src,
            compressibility=compressibility, stall_mach=stall_mach, korn_kappa=korn_kappa,
            min_confidence=min_confidence, cd_max=cd_max,
        )
        for t in use
    ]
    return ThicknessFamily(tuple(members), name=f"NACA 00xx NeuralFoil family ({transition})")


def naca4_section(thickness: float, transition: str = "tripped", *, drag_scale: float = 1.0,
                  **kwargs) -> ThicknessInterpolatedSection:
    """Return a symmetric NACA 4-digit section of thickness ratio t/c at any Reynolds and Mach number.

    The cached NeuralFoil family interpolated in t/c (:func:`naca4_family`): t/c 0.09..0.33,
    Re 2e5..1e7 tabulated, Mach 0..0.9.

    Parameters
    ----------
    thickness : float
        t/c [-].
    transition : str, optional
        ``"tripped"`` (default) or ``"free"``.
    drag_scale : float, optional
        Factor on cd (default 1).
    **kwargs
        Passed to :func:`naca4_family`.

    Returns
    -------
    ThicknessInterpolatedSection
    """
    return naca4_family(transition, **kwargs).at(thickness, drag_scale)


def generate_naca4_table(
    thickness: float, camber: float = 0.0, camber_position: float = 0.4, *,
    reynolds: Sequence[float] = CACHE_REYNOLDS, alpha_deg: Sequence[float] = CACHE_ALPHA_DEG,
    transition: str = "tripped", cache_path=None, **kwargs,
) -> TabulatedSection:
    """Return a NACA 4-digit section of any thickness and camber.

    Polars from the cache file ``cache_path`` if it holds them, else generated with NeuralFoil and
    written there (so the next run is reproducible without it); then :func:`table_from_polars`.

    Parameters
    ----------
    thickness : float
        t/c [-].
    camber : float, optional
        Maximum camber / chord [-] (default 0).
    camber_position : float, optional
        Position of the maximum camber / chord [-] (default 0.4).
    reynolds : sequence of float, optional
        Reynolds numbers [-] (default ``CACHE_REYNOLDS``).
    alpha_deg : sequence of float, optional
        Angles of attack [deg] (default ``CACHE_ALPHA_DEG``).
    transition : str, optional
        ``"tripped"`` (default) or ``"free"``.
    cache_path : str or os.PathLike, optional
        Polar cache file to read and write.
    **kwargs
        Passed to :func:`table_from_polars`.

    Returns
    -------
    TabulatedSection
    """
    code = naca4_code(thickness, camber, camber_position)
    key = (f"{transition}-{code}", float(thickness))
    polars = None
    if cache_path is not None and Path(cache_path).exists():
        polars = read_polar_cache(str(cache_path)).get(key)
    if polars is None:
        polars = neuralfoil_polars(code, reynolds, alpha_deg, transition=transition)
        if cache_path is not None:
            write_polar_cache(cache_path, [(key[0], float(thickness), polars)], note=f"section {code}")
            read_polar_cache.cache_clear()
    return table_from_polars(
        polars, float(thickness), name=code.upper(),
        source=_source_text(transition, kwargs.get("compressibility", "prandtl-glauert"),
                            kwargs.get("stall_mach", "leishman-beddoes"), kwargs.get("korn_kappa", 0.87)),
        **kwargs,
    )


@lru_cache(maxsize=2)
def naca0012(path=None) -> TabulatedSection:
    """Return the shipped NACA 0012 table (alpha -180..180 deg, Mach 0..0.9, Re 1e6..1e7; memoised).

    Its source is in the file's header (:func:`build_naca0012_table`).

    Parameters
    ----------
    path : str or os.PathLike, optional
        Another table CSV to read (default the shipped one).
    """
    from .formats import read_table_csv

    return read_table_csv(path or data_path(NACA0012_TABLE))


NACA0012_REYNOLDS = (1e6, 2e6, 3e6, 6e6, 1e7)


def build_naca0012_table(path=None, c81_path=None, transition: str = "tripped") -> tuple[Path, Path]:
    """Write the shipped NACA 0012 tables from the cached polars.

    A CSV over Re x Mach x alpha (alpha on the C81 default grid, -180..180 deg) and a C81 file at Re = 3e6.

    Parameters
    ----------
    path : str or os.PathLike, optional
        The CSV (default the shipped one).
    c81_path : str or os.PathLike, optional
        The C81 file (default the shipped one).
    transition : str, optional
        ``"tripped"`` (default) or ``"free"``.

    Returns
    -------
    tuple of pathlib.Path
        The CSV and the C81 file written.
    """
    from .formats import DEFAULT_C81_ALPHA_DEG, write_c81, write_table_csv

    fam = naca4_family(transition, thicknesses=(0.12,))
    sec = fam.sections[0]
    a = np.radians(DEFAULT_C81_ALPHA_DEG)
    m = np.asarray(DEFAULT_MACH)
    re = np.asarray(NACA0012_REYNOLDS)
    c = sec.evaluate(a[None, None, :], re[:, None, None], m[None, :, None])
    src = (sec.source + f". Tabulated by build_naca0012_table at alpha = the C81 default grid (79 angles), "
           f"Re = {', '.join(f'{x:.0e}' for x in re)}.")
    table = TabulatedSection.from_arrays(a, c.cl, c.cd, c.cm, mach=m, reynolds=re, name="NACA 0012", source=src,
                                         thickness=0.12)
    p1 = write_table_csv(path or data_path(NACA0012_TABLE), table)
    p2 = write_c81(c81_path or data_path(NACA0012_C81), sec, reynolds=3e6, mach=m, name="NACA 0012 Re 3e6 NeuralFoil",
                   source=src)
    return p1, p2
