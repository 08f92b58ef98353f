"""Wake geometry as VTK files for ParaView (an I/O module: it writes files; the physics does not).

:func:`write_wake_vtk` writes one VTK XML PolyData file (``.vtp``, written directly in the documented
VTK XML format) per snapshot, or an XML UnstructuredGrid (``.vtu``) through meshio: every vortex
filament, near-wake trailer and blade quarter-chord line is a polyline; point data carry
``rotor`` (0 upper / single, 1 lower), ``kind`` (0 tip or lumped filament, 1 near wake, 2 blade),
``wake_age`` [rad] and ``free`` (1 for free markers, 0 for the far wake); cell data carry the
filament's release radius r/R. Coordinates in metres. :func:`write_wake_series` writes several
snapshots plus a ParaView ``.pvd`` collection so they play as a time series.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Sequence

import meshio
import numpy as np

from .results import WakeGeometry


def _polylines(wake: WakeGeometry):
    points, lines, rotor, kind, age, free, cell_radius = [], [], [], [], [], [], []
    offset = 0

    def add(xyz, rot, knd, ages, free_flags, radius):
        nonlocal offset
        n = xyz.shape[0]
        points.append(xyz)
        lines.append(np.arange(offset, offset + n))
        rotor.append(np.full(n, rot, dtype=float))
        kind.append(np.full(n, knd, dtype=float))
        age.append(ages)
        free.append(free_flags)
        cell_radius.append(radius)
        offset += n

    n_ages = wake.filaments.shape[1]
    ages = np.arange(n_ages) * wake.step_angle
    free_flags = (np.arange(n_ages) <= wake.free_ages).astype(float)
    for i in range(wake.filaments.shape[0]):
        add(wake.filaments[i], wake.filament_rotor[i], 0, ages, free_flags, wake.filament_radius[i])
    nw_ages = np.arange(wake.near_wake.shape[1]) * wake.step_angle
    for i in range(wake.near_wake.shape[0]):
        add(wake.near_wake[i], wake.near_wake_rotor[i], 1, nw_ages, np.ones_like(nw_ages), np.nan)
    for i in range(wake.blades.shape[0]):
        b = wake.blades[i]
        add(b, wake.blade_rotor[i], 2, np.zeros(b.shape[0]), np.ones(b.shape[0]), np.nan)
    return points, lines, rotor, kind, age, free, cell_radius


def _ascii(values, fmt) -> str:
    return " ".join(fmt % v for v in np.asarray(values).ravel())


def write_wake_vtk(wake: WakeGeometry, path, file_format: str = "vtp") -> Path:
    """Write one wake snapshot; returns the path.

    ``file_format="vtp"`` (default): VTK XML PolyData written directly (the documented VTK XML
    format, ASCII), one polyline cell per filament; ``"vtu"``: XML UnstructuredGrid through meshio
    (two-point line cells), for tools that read meshio formats.

    Parameters
    ----------
    wake : WakeGeometry
        The wake snapshot (filament markers [m], rotor, wake age [rad], release radius [m]).
    path : str or os.PathLike
        Output file; its suffix is replaced by ``file_format``.
    file_format : str, optional
        ``"vtp"`` (default) or ``"vtu"``.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    if file_format not in ("vtp", "vtu"):
        raise ValueError(f"file_format {file_format!r}: expected 'vtp' or 'vtu'")
    path = Path(path).with_suffix("." + file_format)
    path.parent.mkdir(parents=True, exist_ok=True)
    points, lines, rotor, kind, age, free, radius = _polylines(wake)
    pts = np.concatenate(points)
    pdata = {
        "rotor": np.concatenate(rotor),
        "kind": np.concatenate(kind),
        "wake_age": np.concatenate(age),
        "free": np.concatenate(free),
    }
    if file_format == "vtu":
        cells = np.concatenate([np.stack([ln[:-1], ln[1:]], axis=1) for ln in lines])
        cell_radius = np.concatenate([np.full(ln.size - 1, r) for ln, r in zip(lines, radius)])
        meshio.Mesh(pts, [("line", cells)], point_data=pdata, cell_data={"release_radius": [cell_radius]}).write(path)
        return path
    root = ET.Element("VTKFile", type="PolyData", version="1.0", byte_order="LittleEndian", header_type="UInt64")
    piece = ET.SubElement(ET.SubElement(root, "PolyData"), "Piece", NumberOfPoints=str(pts.shape[0]),
                          NumberOfVerts="0", NumberOfLines=str(len(lines)), NumberOfStrips="0", NumberOfPolys="0")
    pe = ET.SubElement(ET.SubElement(piece, "Points"), "DataArray", type="Float64", NumberOfComponents="3", format="ascii")
    pe.text = _ascii(pts, "%.9g")
    le = ET.SubElement(piece, "Lines")
    ET.SubElement(le, "DataArray", type="Int64", Name="connectivity", format="ascii").text = _ascii(np.concatenate(lines), "%d")
    offsets = np.cumsum([ln.size for ln in lines])
    ET.SubElement(le, "DataArray", type="Int64", Name="offsets", format="ascii").text = _ascii(offsets, "%d")
    pd = ET.SubElement(piece, "PointData", Scalars="wake_age")
    for name, values in pdata.items():
        ET.SubElement(pd, "DataArray", type="Float64", Name=name, format="ascii").text = _ascii(values, "%.9g")
    cd = ET.SubElement(piece, "CellData")
    ET.SubElement(cd, "DataArray", type="Float64", Name="release_radius", format="ascii").text = _ascii(radius, "%.9g")
    ET.ElementTree(root).write(path, xml_declaration=True, encoding="utf-8")
    return path


def write_wake_series(wakes: Sequence[WakeGeometry], directory, stem: str = "wake") -> Path:
    """Write a series of wake snapshots and a ParaView collection.

    Writes ``stem_0000.vtp`` ... (one per snapshot, :func:`write_wake_vtk`) and a ``stem.pvd``
    collection whose time steps are the rotor azimuth [deg].

    Parameters
    ----------
    wakes : Sequence[WakeGeometry]
        The snapshots, in order.
    directory : str or os.PathLike
        Output folder (created if needed).
    stem : str, optional
        File name stem (default ``"wake"``).

    Returns
    -------
    pathlib.Path
        The ``.pvd`` path.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    root = ET.Element("VTKFile", type="Collection", version="0.1")
    coll = ET.SubElement(root, "Collection")
    for i, w in enumerate(wakes):
        p = write_wake_vtk(w, directory / f"{stem}_{i:04d}.vtp")
        ET.SubElement(coll, "DataSet", timestep=f"{np.degrees(w.time_index * w.step_angle):.6g}", file=p.name)
    pvd = directory / f"{stem}.pvd"
    ET.ElementTree(root).write(pvd, xml_declaration=True)
    return pvd
