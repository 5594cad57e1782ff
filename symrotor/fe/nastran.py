"""Nastran bulk data exchange through pyNastran (optional extra ``symrotor[nastran]``).

Export writes what Nastran's SOL 103 would run: GRID, CBAR with its orientation vector,
PBAR (A, I1, I2, J), MAT1 (one per section, since densities are scaled to the structural
mass), CONM2 and an EIGRL for the modes. Node names, groups and named points travel as
card comments (``$ node NAME``, ``$ group NAME``, ``$ point NAME``) so a round trip keeps
them. Import reads that subset (also CBEAM/PBEAM) into a :class:`FuselageModel`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..io import atomic_path
from .beam import Section
from .model import Element, FuselageModel, LumpedMass, _check_connectivity


def _bdf():
    try:
        from pyNastran.bdf.bdf import BDF
    except ImportError:  # pragma: no cover - depends on the environment
        raise InputError("argument", "--export-bdf", "needs pyNastran: pip install 'symrotor[nastran]'") from None
    return BDF


def export_bdf(model: FuselageModel, path: str | Path, n_modes: int = 40) -> None:
    """Write the model as a Nastran SOL 103 bulk data file (atomically)."""
    bdf = _bdf()(debug=None)
    from pyNastran.bdf.case_control_deck import CaseControlDeck

    bdf.sol = 103
    bdf.case_control_deck = CaseControlDeck(["METHOD = 1", "DISPLACEMENT(PLOT) = ALL", "BEGIN BULK"])
    names = {i: n for i, n in enumerate(model.node_names)}
    point_of = {v: k for k, v in model.points.items()}
    for i, xyz in enumerate(model.xyz):
        comment = f"node {names[i]}" + (f"\n point {point_of[i]}" if i in point_of else "")
        bdf.add_grid(i + 1, list(xyz), comment=comment)
    pid = {}
    for k, (name, s) in enumerate(model.sections.items(), start=1):
        bdf.add_mat1(k, s.e, s.g, None, rho=s.density, comment=f"section {name}")
        # Nastran: I1 bends in plane 1 (element x-y), i.e. about local z.
        bdf.add_pbar(k, k, A=s.area, i1=s.iz, i2=s.iy, j=s.j)
        pid[name] = k
    for e, el in enumerate(model.elements, start=1):
        bdf.add_cbar(e, pid[el.section], [el.a + 1, el.b + 1], list(el.orientation), None, comment=f"group {el.group}")
    for k, lm in enumerate(model.masses, start=len(model.elements) + 1):
        ix, iy, iz = lm.inertia
        bdf.add_conm2(k, lm.node + 1, lm.mass, I=[ix, 0.0, iy, 0.0, 0.0, iz], comment=f"group {lm.group}")
    bdf.add_eigrl(1, nd=n_modes)
    with atomic_path(path) as tmp:
        bdf.write_bdf(str(tmp), size=16, is_double=True, enddata=True)  # 16-digit fields: exact round trip


def _tag(comment: str, key: str) -> str | None:
    for line in (comment or "").splitlines():
        words = line.strip().lstrip("$").split()
        if len(words) == 2 and words[0] == key:
            return words[1]
    return None


def import_bdf(path: str | Path) -> FuselageModel:
    """Read GRID, CBAR/CBEAM, PBAR/PBEAM, MAT1 and CONM2 cards into a fuselage model."""
    source = str(path)
    bdf = _bdf()(debug=None)
    try:
        bdf.read_bdf(source, xref=False, punch=False)
    except Exception as exc:  # pyNastran raises many kinds
        raise InputError(source, "", f"not a readable bulk data file: {exc}") from None
    ids = sorted(bdf.nodes)
    index = {nid: i for i, nid in enumerate(ids)}
    names, points = [], {}
    for nid in ids:
        g = bdf.nodes[nid]
        names.append(_tag(g.comment, "node") or f"n{nid}")
        p = _tag(g.comment, "point")
        if p:
            points[p] = index[nid]
    xyz = np.array([bdf.nodes[nid].xyz for nid in ids], dtype=float)
    sections = {}
    for pid, prop in bdf.properties.items():
        mat = bdf.materials[prop.mid]
        if prop.type == "PBAR":
            area, i1, i2, j = prop.A, prop.i1, prop.i2, prop.j
        elif prop.type == "PBEAM":
            area, i1, i2, j = prop.A[0], prop.i1[0], prop.i2[0], prop.j[0]
        else:
            raise InputError(source, f"property {pid}", f"{prop.type} is not supported (PBAR, PBEAM)")
        sections[f"p{pid}"] = Section(area, i2, i1, j, mat.e, mat.g, mat.rho)
    elements = []
    for eid, el in sorted(bdf.elements.items()):
        if el.type not in ("CBAR", "CBEAM"):
            raise InputError(source, f"element {eid}", f"{el.type} is not supported (CBAR, CBEAM)")
        if el.x is None:
            raise InputError(source, f"element {eid}", "needs an orientation vector (X1, X2, X3), not G0")
        a, b = (index[n] for n in el.node_ids)
        elements.append(Element(a, b, f"p{el.pid}", np.array(el.x, dtype=float), _tag(el.comment, "group") or "structure"))
    masses = []
    for _, m in sorted(bdf.masses.items()):
        inertia = np.array([m.I[0], m.I[2], m.I[5]], dtype=float)
        masses.append(LumpedMass(index[m.nid], float(m.mass), inertia, _tag(m.comment, "group") or "mass"))
    model = FuselageModel(source, names, xyz, sections, elements, masses, points)
    _check_connectivity(model)
    return model
