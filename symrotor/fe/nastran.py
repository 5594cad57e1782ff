"""Nastran bulk data exchange through pyNastran (optional extra ``symrotor[nastran]``).

Export writes what Nastran's SOL 103 would run: GRID, CBAR with its orientation vector,
PBAR (A, I1, I2, J, and the shear-area factors K1 = K2 of a Timoshenko section; blank,
i.e. no shear flexibility, for Euler-Bernoulli), MAT1 (one per section, since densities
are scaled to the structural mass), CONM2, SPC1 for the supports (set 1, selected by
``SPC = 1``) and an EIGRL for the modes. Node names, groups and named points travel as card
comments (``$ node NAME``, ``$ group NAME``, ``$ point NAME``) so a round trip keeps them.
Import reads that subset (also CBEAM/PBEAM, whose shear factors it does not read: a PBEAM
section comes back Euler-Bernoulli) into a :class:`FuselageModel`.
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
import warnings
from pathlib import Path

import numpy as np

from ..errors import InputError, SymrotorError
from ..io import atomic_path
from ..validation import Field, check_list, check_value, read_text
from .beam import Section
from .model import (COORDINATE, INERTIA, MASS, MATERIAL_FIELDS, ORIENTATION, Element, FuselageModel, LumpedMass,
                    check_connectivity, check_element_geometry)

#: pyNastran's value of a blank PBAR K1/K2: no transverse shear flexibility.
NO_SHEAR = 1.0e8
SUPPORT_SET = 1


#: Why a deck cannot be read or written without the optional extra.
NEEDS_PYNASTRAN = "Nastran bulk data needs pyNastran: pip install 'symrotor[nastran]'"


def available() -> bool:
    """Whether pyNastran can be imported (the ``symrotor[nastran]`` extra)."""
    try:
        import pyNastran.bdf.bdf  # noqa: F401
    except ImportError:
        return False
    return True


def _bdf():
    try:
        from pyNastran.bdf.bdf import BDF
    except ImportError:  # pragma: no cover - depends on the environment
        raise SymrotorError(NEEDS_PYNASTRAN) from None
    return BDF


def export_bdf(model: FuselageModel, path: str | Path, n_modes: int = 40) -> None:
    """Write the model as a Nastran SOL 103 bulk data file (atomically)."""
    bdf = _bdf()(log=_quiet_log())
    from pyNastran.bdf.case_control_deck import CaseControlDeck

    bdf.sol = 103
    control = ["METHOD = 1"] + ([f"SPC = {SUPPORT_SET}"] if model.supports else [])
    bdf.case_control_deck = CaseControlDeck(control + ["DISPLACEMENT(PLOT) = ALL", "BEGIN BULK"])
    names = {i: n for i, n in enumerate(model.node_names)}
    point_of = {v: k for k, v in model.points.items()}
    for i, xyz in enumerate(model.xyz):
        comment = f"node {names[i]}" + (f"\n point {point_of[i]}" if i in point_of else "")
        bdf.add_grid(i + 1, list(xyz), comment=comment)
    pid = {}
    for k, (name, s) in enumerate(model.sections.items(), start=1):
        bdf.add_mat1(k, s.e, s.g, None, rho=s.density, comment=f"section {name}")
        # Nastran: I1 bends in plane 1 (element x-y), i.e. about local z.
        shear = NO_SHEAR if s.shear_factor is None else s.shear_factor  # the shear area is K A in both planes
        bdf.add_pbar(k, k, A=s.area, i1=s.iz, i2=s.iy, j=s.j, k1=shear, k2=shear)
        pid[name] = k
    for e, el in enumerate(model.elements, start=1):
        bdf.add_cbar(e, pid[el.section], [el.a + 1, el.b + 1], list(el.orientation), None, comment=f"group {el.group}")
    for k, lm in enumerate(model.masses, start=len(model.elements) + 1):
        ix, iy, iz = lm.inertia
        bdf.add_conm2(k, lm.node + 1, lm.mass, I=[ix, 0.0, iy, 0.0, 0.0, iz], comment=f"group {lm.group}")
    for node, held in _supports_by_node(model.supports).items():
        bdf.add_spc1(SUPPORT_SET, "".join(str(d + 1) for d in held), [node + 1])
    bdf.add_eigrl(1, nd=n_modes)
    with atomic_path(path) as tmp:
        bdf.write_bdf(str(tmp), size=16, is_double=True, enddata=True)  # 16-digit fields: exact round trip


def _supports_by_node(supports: list) -> dict[int, list[int]]:
    """Held DOFs (0..5) of each supported node."""
    out: dict[int, list[int]] = {}
    for dof in supports:
        out.setdefault(dof // 6, []).append(dof % 6)
    return out


def _tag(comment: str, key: str) -> str | None:
    for line in (comment or "").splitlines():
        words = line.strip().lstrip("$").split()
        if len(words) == 2 and words[0] == key:
            return words[1]
    return None


#: Bounds of a section's PBAR/PBEAM values (far outside any airframe, as a fuselage file's).
SECTION_FIELDS = {"A": Field(float, "m^2", 1e-12, 10.0), "I1": Field(float, "m^4", 1e-20, 10.0),
                  "I2": Field(float, "m^4", 1e-20, 10.0), "J": Field(float, "m^4", 1e-20, 10.0)}
#: The MAT1 values a section needs, by card field, with the fuselage file's bounds.
MAT1_FIELDS = {"E": MATERIAL_FIELDS["E"], "G": MATERIAL_FIELDS["G"], "RHO": MATERIAL_FIELDS["density"]}
#: The cards :func:`import_bdf` reads (EIGRL, ENDDATA and PARAM are passed over); any other is refused.
CARDS_READ = ("GRID", "CBAR", "CBEAM", "PBAR", "PBEAM", "MAT1", "CONM2", "SPC1", "EIGRL", "ENDDATA", "PARAM")
#: Longest message of pyNastran's quoted in an error (its own run to many lines).
MESSAGE_CHARS = 240


def _one_line(exc: Exception) -> str:
    """pyNastran's message of ``exc`` as one line, shortened."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= MESSAGE_CHARS else text[:MESSAGE_CHARS - 3] + "..."


def _quiet_log() -> logging.Logger:
    """A logger that drops pyNastran's messages (it logs card tracebacks at ERROR level)."""
    log = logging.getLogger("symrotor.nastran")
    if not log.handlers:
        log.addHandler(logging.NullHandler())
    log.propagate = False
    return log


def _read_deck(path: str | Path):
    """The parsed deck (pyNastran's BDF, not cross-referenced).

    Raises
    ------
    InputError
        Naming the file: not a readable text file (:func:`symrotor.validation.read_text`)
        or not bulk data pyNastran can read, with its message on one line.
    """
    source = str(path)
    read_text(path)  # missing, a directory, a special file, not UTF-8, empty: one line each
    bdf = _bdf()(log=_quiet_log())
    try:
        # pyNastran prints a bad card (the error says it) and warns of values that the checks
        # below refuse in one line each.
        with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            bdf.read_bdf(source, xref=False, punch=False)
    except Exception as exc:  # pyNastran raises many kinds, with messages of many lines
        raise InputError(source, "", f"not a readable bulk data file: {_one_line(exc)}") from None
    return bdf


def import_bdf(path: str | Path) -> FuselageModel:
    """Read GRID, CBAR/CBEAM, PBAR/PBEAM, MAT1, CONM2 and SPC1 cards into a fuselage model.

    Raises
    ------
    InputError
        Naming the file and the card: a deck pyNastran cannot read, a card of a kind not
        supported, a reference to a card that is missing, or a value out of the range a
        fuselage file accepts.
    """
    source = str(path)
    bdf = _read_deck(path)
    for card in bdf.card_count:
        if card not in CARDS_READ:  # not silently dropped: an RBE2 or a CELAS would change the model
            raise InputError(source, card, f"cards of this kind are not supported (read: {', '.join(CARDS_READ)})")
    ids = sorted(bdf.nodes)
    index = {nid: i for i, nid in enumerate(ids)}
    names, points = [], {}
    for nid in ids:
        g = bdf.nodes[nid]
        names.append(_tag(g.comment, "node") or f"n{nid}")
        p = _tag(g.comment, "point")
        if p:
            points[p] = index[nid]
    xyz = np.array([check_list(source, f"GRID {nid}", [float(x) for x in bdf.nodes[nid].xyz], COORDINATE, length=3)
                    for nid in ids], dtype=float).reshape(-1, 3)
    for nid in ids:
        _basic_frame(source, f"GRID {nid}", ("CP", bdf.nodes[nid].cp), ("CD", bdf.nodes[nid].cd))
    sections = {f"p{pid}": _section(source, bdf, pid, prop) for pid, prop in bdf.properties.items()}
    elements = [_element(source, index, xyz, sections, eid, el) for eid, el in sorted(bdf.elements.items())]
    masses = [_mass(source, index, m) for _, m in sorted(bdf.masses.items())]
    model = FuselageModel(source, names, xyz, sections, elements, masses, points, _read_supports(source, bdf, index))
    check_connectivity(model)
    return model


def _section(source: str, bdf, pid: int, prop) -> Section:
    """The section of a PBAR or PBEAM card and its MAT1, every value checked."""
    where = f"property {pid}"
    if prop.type == "PBAR":
        values, shear = (prop.A, prop.i1, prop.i2, prop.j), _shear_factor(source, pid, prop.k1, prop.k2)
    elif prop.type == "PBEAM":
        values, shear = (prop.A[0], prop.i1[0], prop.i2[0], prop.j[0]), None
    else:
        raise InputError(source, where, f"{prop.type} is not supported (PBAR, PBEAM)")
    area, i1, i2, j = (check_value(source, f"{where}.{name}", _number(v), spec)
                       for (name, spec), v in zip(SECTION_FIELDS.items(), values))
    mat = bdf.materials.get(prop.mid)
    if mat is None or mat.type != "MAT1":
        raise InputError(source, where, f"refers to material {prop.mid}, which has no MAT1 card")
    if mat.nu is not None and not math.isfinite(mat.nu):  # unused (E and G define the section), yet not NaN
        raise InputError(source, f"material {prop.mid}.NU", f"must be a finite number (got {mat.nu})")
    e, g, rho = (check_value(source, f"material {prop.mid}.{name}", _number(v), spec)
                 for (name, spec), v in zip(MAT1_FIELDS.items(), (mat.e, mat.g, mat.rho)))
    # Nastran: I1 bends in plane 1 (element x-y), i.e. about local z.
    return Section(area, i2, i1, j, e, g, rho, shear)


def _basic_frame(source: str, where: str, *fields: tuple) -> None:
    """Refuse a card whose coordinate systems (``(name, id)`` pairs) are not the basic one."""
    for name, cid in fields:
        if cid not in (None, 0):
            raise InputError(source, f"{where}.{name}", f"coordinate system {cid}: only the basic one (0 or blank) "
                                                       "is supported")


def _element(source: str, index: dict, xyz: np.ndarray, sections: dict, eid: int, el) -> Element:
    """A CBAR or CBEAM card as an element, its nodes, property and orientation checked."""
    where = f"element {eid}"
    if el.type not in ("CBAR", "CBEAM"):
        raise InputError(source, where, f"{el.type} is not supported (CBAR, CBEAM)")
    if el.x is None:
        raise InputError(source, where, "needs an orientation vector (X1, X2, X3), not G0")
    if f"p{el.pid}" not in sections:
        raise InputError(source, where, f"refers to property {el.pid}, which has no PBAR or PBEAM card")
    if el.pa or el.pb or np.any(el.wa) or np.any(el.wb):
        raise InputError(source, where, "pin flags (PA, PB) and offsets (W1A .. W3B) are not supported")
    a, b = (_grid(source, index, n, where) for n in el.node_ids)
    orientation = np.array(check_list(source, f"{where}.orientation", [_number(x) for x in el.x], ORIENTATION,
                                      length=3))
    orientation = check_element_geometry(source, where, xyz[a], xyz[b], orientation, tuple(el.node_ids))
    return Element(a, b, f"p{el.pid}", orientation, _tag(el.comment, "group") or "structure")


def _mass(source: str, index: dict, m) -> LumpedMass:
    """A CONM2 card as a lumped mass, its mass and rotary inertias (I11, I22, I33) checked."""
    where = f"mass {m.eid}"
    _basic_frame(source, where, ("CID", m.cid))
    if np.any(m.X) or np.any(m.I[[1, 3, 4]]):
        raise InputError(source, where, "offsets (X1 .. X3) and products of inertia (I21, I31, I32) are not supported")
    mass = check_value(source, f"{where}.M", _number(m.mass), MASS)
    inertia = check_list(source, f"{where}.I", [_number(m.I[k]) for k in (0, 2, 5)], INERTIA, length=3)
    return LumpedMass(_grid(source, index, m.nid, where), mass, np.array(inertia), _tag(m.comment, "group") or "mass")


def _number(value):
    """A card's numeric field as a Python float (None, a blank, stays None: reported missing)."""
    return None if value is None else float(value)


def _shear_factor(source: str, pid: int, k1, k2) -> float | None:
    """The section's Timoshenko shear factor from PBAR K1, K2 (None: no shear flexibility)."""
    if k1 in (None, NO_SHEAR) and k2 in (None, NO_SHEAR):
        return None
    if k1 != k2:
        raise InputError(source, f"property {pid}", f"K1 = {k1} and K2 = {k2}: only equal shear factors are supported")
    return float(k1)


def _grid(source: str, index: dict, nid: int, where: str) -> int:
    """The node index of GRID ``nid``, named by the card ``where`` that refers to it."""
    if nid not in index:
        raise InputError(source, where, f"refers to node {nid}, which has no GRID card")
    return index[nid]


def _read_supports(source: str, bdf, index: dict) -> list[int]:
    """Global DOFs held by the deck's SPC1 cards."""
    held = []
    for sid, cards in bdf.spcs.items():
        for card in cards:
            if card.type != "SPC1":
                raise InputError(source, f"constraint set {sid}", f"{card.type} is not supported (SPC1)")
            for nid in card.node_ids:
                node = _grid(source, index, nid, f"constraint set {sid}")
                held += [6 * node + int(c) - 1 for c in str(card.components)]
    return sorted(set(held))
