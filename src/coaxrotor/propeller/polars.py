"""Generation of the propeller section polars with NeuralFoil (optional; the results are shipped).

The propellers of issue 6 use cambered sections that the project's NACA 00xx cache does not hold:

* **Clark Y** (NACA Report 658 propeller 5868-9, "Clark Y, thickness scaled" per the pyavia notes in
  the shared geometry file): the Clark Y coordinates of the UIUC Airfoil Coordinates Database as
  shipped with AeroSandbox (``aerosandbox.Airfoil("clarky")``, t/c = 0.117), ordinates scaled to each
  thickness ratio of :data:`CLARKY_THICKNESSES` (camber scales with them: the Clark Y family of
  propeller practice is a family of proportional ordinates);
* **Eppler E63** (APC 10x7 SF: APC's own geometry file for this propeller lists "AIRFOIL1: E63" to
  0.98R blending into "APC12" (= NACA 4412) at the tip, thickness ratio 4.45% over most of the
  span; public copy: github.com/pavanandrea/qprop.c, validation/apc_10x7sf/10x7SF-PERF.PE0): the E63
  coordinates of the same database (t/c = 0.0427), unscaled;
* **NACA 4412** (the APC12 tip section; the NACA 4412 polar is also what the qprop.c validation of
  the APC 10x7 SF uses): AeroSandbox's analytic NACA 4-digit generator.

Polars: NeuralFoil (P. Sharpe, MIT licence, github.com/peterdsharpe/NeuralFoil; a network trained on
XFOIL) model ``"xlarge"``, n_crit = 9, transition "tripped" (x/c = 0.05 on both surfaces) or "free",
the two settings of ``coaxrotor.airfoils.generated.TRANSITIONS``, at M = 0 on the alpha grid
``CACHE_ALPHA_DEG`` (-24..24 deg by 0.5 deg) and the Reynolds numbers below (the Clark Y range
covers the 10-ft NACA propeller, Re ~ 0.3e6..3e6; the E63/4412 range the 10-in APC propellers,
Re ~ 2e4..2e5). Compressibility and the post-stall extension are applied when the tables are built
(``coaxrotor.propeller.sections``), as for the project's NACA 00xx family.

Run ``python -m coaxrotor.propeller.polars`` to regenerate ``coaxrotor/propeller/data/*.csv``
(needs ``pip install neuralfoil``; about a minute).
"""

from __future__ import annotations

import math
from datetime import datetime, timezone
from pathlib import Path
from typing import Sequence

import numpy as np

from ..airfoils.generated import CACHE_ALPHA_DEG, CSV_POLAR_COLUMNS, NEURALFOIL_MODEL, TRANSITIONS

DATA_DIR = Path(__file__).resolve().parent / "data"

CLARKY_THICKNESSES = (0.06, 0.08, 0.10, 0.12, 0.15, 0.18, 0.22, 0.26, 0.30)
CLARKY_REYNOLDS = (1e5, 2e5, 5e5, 1e6, 2e6, 4e6)
LOW_REYNOLDS = (1e4, 2e4, 3e4, 5e4, 7e4, 1e5, 1.5e5, 2.5e5, 4e5)

AIRFOILS = {
    # name: (aerosandbox name, thicknesses (None: unscaled), Reynolds numbers, description)
    "clarky": ("clarky", CLARKY_THICKNESSES, CLARKY_REYNOLDS,
               "Clark Y, UIUC coordinate database via AeroSandbox, ordinates scaled to t/c"),
    "e63": ("e63", None, LOW_REYNOLDS, "Eppler E63, UIUC coordinate database via AeroSandbox, unscaled (t/c 0.0427)"),
    "naca4412": ("naca4412", None, LOW_REYNOLDS, "NACA 4412, AeroSandbox NACA 4-digit generator"),
}


def cache_path(airfoil: str) -> Path:
    """Return the shipped polar cache file of ``airfoil``.

    Parameters
    ----------
    airfoil : str
        A key of :data:`AIRFOILS`.
    """
    return DATA_DIR / f"{airfoil}_neuralfoil_polars.csv"


def _require():
    try:
        import aerosandbox as asb
        import neuralfoil as nf
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("generating the propeller polars needs NeuralFoil: pip install neuralfoil") from exc
    return asb, nf


def airfoil_shape(airfoil: str, thickness: float | None = None):
    """Return the aerosandbox Airfoil of one cache entry (Clark Y ordinates scaled to ``thickness``).

    Parameters
    ----------
    airfoil : str
        A key of :data:`AIRFOILS`.
    thickness : float, optional
        Thickness ratio t/c [-] to scale the ordinates to (None: unscaled).
    """
    asb, _ = _require()
    base = asb.Airfoil(AIRFOILS[airfoil][0])
    if thickness is None:
        return base
    t0 = float(base.max_thickness())
    return asb.Airfoil(name=f"{airfoil} t/c={thickness:g}", coordinates=base.coordinates * np.array([1.0, thickness / t0]))


def flat_face_slope(airfoil: str = "clarky", x_range=(0.3, 0.95)) -> tuple[float, float]:
    """Return the lower surface's slope relative to the chord line, and t/c, of the unscaled section.

    By least squares over ``x_range``: for the Clark Y the lower surface is flat aft of about 25%
    chord, and the chord line (leading to trailing edge) is inclined to that flat face by atan(slope);
    with proportional ordinates the slope scales with t/c.

    Parameters
    ----------
    airfoil : str, optional
        A key of :data:`AIRFOILS` (default ``"clarky"``).
    x_range : tuple of float, optional
        Chordwise range x/c of the fit (default 0.3 .. 0.95).

    Returns
    -------
    tuple of (float, float)
        The slope [-] and t/c [-].
    """
    base = airfoil_shape(airfoil)
    c = np.asarray(base.coordinates)
    ile = int(np.argmin(c[:, 0]))
    lower = c[ile:]
    m = (lower[:, 0] >= x_range[0]) & (lower[:, 0] <= x_range[1])
    slope = np.polyfit(lower[m, 0], lower[m, 1], 1)[0]
    return float(slope), float(base.max_thickness())


def neuralfoil_polars(airfoil: str, thickness: float | None, reynolds: Sequence[float],
                      alpha_deg: Sequence[float] = CACHE_ALPHA_DEG, transition: str = "tripped") -> dict:
    """Return NeuralFoil's incompressible polars of one section.

    Parameters
    ----------
    airfoil : str
        A key of :data:`AIRFOILS`.
    thickness : float or None
        t/c [-] to scale to (None: unscaled).
    reynolds : sequence of float
        Chord Reynolds numbers [-].
    alpha_deg : sequence of float, optional
        Angles of attack [deg] (default ``CACHE_ALPHA_DEG``).
    transition : str, optional
        ``"tripped"`` (default) or ``"free"`` (``TRANSITIONS``).

    Returns
    -------
    dict
        ``cl``, ``cd``, ``cm``, ``confidence`` as (n_re, n_alpha) arrays [-], and the ``reynolds`` and
        ``alpha_deg`` [deg] grids.
    """
    asb, nf = _require()
    af = airfoil_shape(airfoil, thickness)
    re = np.asarray(reynolds, dtype=float)
    a = np.asarray(alpha_deg, dtype=float)
    A, R = np.meshgrid(a, re)
    out = nf.get_aero_from_airfoil(af, alpha=A.ravel(), Re=R.ravel(), model_size=NEURALFOIL_MODEL,
                                   **TRANSITIONS[transition])
    res = {k: np.asarray(out[v], dtype=float).reshape(R.shape) for k, v in
           (("cl", "CL"), ("cd", "CD"), ("cm", "CM"), ("confidence", "analysis_confidence"))}
    res["reynolds"] = re
    res["alpha_deg"] = a
    return res


def build_cache(airfoil: str, path=None, transitions=("tripped", "free")) -> Path:
    """Generate and write one airfoil's polar cache.

    The layout of ``coaxrotor.airfoils.generated``: columns transition, thickness, reynolds, alpha_deg,
    cl, cd, cm, confidence, with provenance comment lines.

    Parameters
    ----------
    airfoil : str
        A key of :data:`AIRFOILS`.
    path : str or os.PathLike, optional
        Output file (default :func:`cache_path`).
    transitions : tuple of str, optional
        Transition settings to compute (default both, ``"tripped"`` and ``"free"``).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import neuralfoil

    asb_name, thicknesses, reynolds, desc = AIRFOILS[airfoil]
    entries = []
    for tr in transitions:
        if thicknesses is None:
            t_nat = float(airfoil_shape(airfoil).max_thickness())
            entries.append((tr, t_nat, neuralfoil_polars(airfoil, None, reynolds, transition=tr)))
        else:
            for t in thicknesses:
                entries.append((tr, float(t), neuralfoil_polars(airfoil, float(t), reynolds, transition=tr)))
    lines = [
        f"# Section polars of {desc}, generated by coaxrotor.propeller.polars.build_cache on "
        f"{datetime.now(timezone.utc).strftime('%Y-%m-%d')}",
        f"# with NeuralFoil {getattr(neuralfoil, '__version__', '?')} (P. Sharpe, MIT licence, "
        f"github.com/peterdsharpe/NeuralFoil), model_size = {NEURALFOIL_MODEL!r}, n_crit = 9, M = 0;",
        "# transition 'tripped': forced at x/c = 0.05 on both surfaces; 'free': free transition.",
        "# Columns: transition, thickness ratio t/c, Reynolds number, alpha [deg, from the chord line], cl, cd, "
        "cm (quarter chord), NeuralFoil analysis_confidence.",
    ]
    if airfoil == "clarky":
        s, t0 = flat_face_slope("clarky")
        lines.append(f"# Clark Y flat face: lower-surface slope {s:.5f} relative to the chord line at t/c = {t0:.5f} "
                     f"(least squares over x/c = 0.3..0.95): the chord line is {math.degrees(math.atan(s)):.3f} deg nose-up "
                     "from the flat face.")
    lines.append(",".join(CSV_POLAR_COLUMNS))
    for tr, t, pol in entries:
        for ir, re_ in enumerate(pol["reynolds"]):
            for ia, a in enumerate(pol["alpha_deg"]):
                lines.append(f"{tr},{t:.4g},{re_:.6g},{a:.6g},{pol['cl'][ir, ia]:.5f},{pol['cd'][ir, ia]:.6f},"
                             f"{pol['cm'][ir, ia]:.5f},{pol['confidence'][ir, ia]:.3f}")
    path = Path(path) if path is not None else cache_path(airfoil)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def main(argv=None) -> int:  # pragma: no cover - regeneration script
    """The regeneration script ``python -m coaxrotor.propeller.polars [AIRFOIL ...]``.

    Parameters
    ----------
    argv : list of str, optional
        Airfoil names (default all of :data:`AIRFOILS`).

    Returns
    -------
    int
        Exit status 0.
    """
    import argparse

    p = argparse.ArgumentParser(description="regenerate the propeller section polar caches with NeuralFoil")
    p.add_argument("airfoils", nargs="*", default=sorted(AIRFOILS))
    args = p.parse_args(argv)
    for name in args.airfoils:
        print(f"wrote {build_cache(name)}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
