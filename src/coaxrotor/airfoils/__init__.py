"""Airfoil section models behind one protocol: (alpha, Reynolds, Mach) -> (cl, cd, cm).

* :class:`AnalyticSection`: linear lift with stall (clip, Viterna, flat plate), drag polar,
  Prandtl-Glauert / Karman-Tsien compressibility, Korn/Lock drag rise, Reynolds scaling.
* :class:`TabulatedSection`: tables in alpha, Mach and Reynolds number (C81, AeroDyn, XFOIL, CSV
  readers in :mod:`coaxrotor.airfoils.formats`), extrapolated to +-180 deg with Viterna.
* :class:`ThicknessFamily` / :class:`ThicknessInterpolatedSection`: sections interpolated by
  thickness ratio, for blades whose thickness varies along the span.
* :mod:`coaxrotor.airfoils.generated`: NACA 4-digit tables generated with NeuralFoil (optional),
  shipped as cached polars, e.g. :func:`naca4_section`, :func:`naca0012`.

Every model has a Python face (``evaluate``) and a compiled face (``compile`` ->
:class:`CompiledSection`, evaluated by ``kernels.section_eval`` in numba code).
"""

from .analytic import AnalyticSection
from .base import CompiledSection, SectionCoefficients, SectionModel, check_operating_range, pack_sections
from .formats import (
    AirfoilFileError,
    AirfoilDataWarning,
    detect_format,
    polar_findings,
    read_aerodyn,
    read_c81,
    read_plain_table,
    read_table,
    read_table_csv,
    read_xfoil,
    write_c81,
    write_table_csv,
)
from .generated import naca0012, naca4_family, naca4_section
from .spanwise import (
    ThicknessFamily,
    ThicknessInterpolatedSection,
    sections_by_thickness,
    sections_per_station,
    with_thickness_sections,
)
from .tables import CoefficientTable, TableRangeWarning, TabulatedSection

__all__ = [
    "AirfoilFileError",
    "AnalyticSection",
    "CoefficientTable",
    "CompiledSection",
    "SectionCoefficients",
    "SectionModel",
    "TableRangeWarning",
    "TabulatedSection",
    "ThicknessFamily",
    "ThicknessInterpolatedSection",
    "check_operating_range",
    "naca0012",
    "naca4_family",
    "naca4_section",
    "pack_sections",
    "AirfoilDataWarning",
    "detect_format",
    "polar_findings",
    "read_aerodyn",
    "read_c81",
    "read_plain_table",
    "read_table",
    "read_table_csv",
    "read_xfoil",
    "sections_by_thickness",
    "sections_per_station",
    "with_thickness_sections",
    "write_c81",
    "write_table_csv",
]
