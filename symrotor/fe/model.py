"""The fuselage model: nodes, beam elements, sections, lumped masses, named points, supports.

A fuselage file (TOML, keys in ``docs/fuselage.md``) lists ``[materials]`` and
``[sections]`` (tubes), and then either explicit ``[[nodes]]``, ``[[elements]]`` or a
``[truss]`` table from which :func:`symrotor.fe.truss.build_truss` generates the
light-helicopter truss, or both. ``[[masses]]`` are lumped masses (with optional rotary
inertia) at nodes or named points, ``[points]`` names nodes (any names: the model itself
needs none; the analyses ask for the points they use, such as ``hub``), optional
``[[supports]]`` hold DOFs of nodes (free-free by default), ``[structure] mass`` sets the
total mass of the beam elements: their material density is scaled to it, so that the truss
carries the mass of the skins, frames and fittings it stands for; optional ``[modal]
damping`` is the modal damping ratio of the elastic modes that analyses of this airframe
use unless told otherwise (in [0, 1); unset, each analysis has its own default). Validation
names the file
and the field of the first problem: unknown keys or names, missing sections, zero-length
elements, disconnected parts, nodes without stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..errors import InputError
from ..validation import Field, check_list, check_table, check_tables, load_toml
from .beam import Section
from .truss import build_truss

# Every number is bounded on both sides (far outside any airframe), so that no overflow or
# underflow to zero reaches the eigensolver; the moduli go to 1e18 Pa because the
# sensitivity study stiffens aluminium a millionfold to reach the rigid airframe.
MATERIAL_FIELDS = {"E": Field(float, "Pa", 1.0, 1e18), "G": Field(float, "Pa", 1.0, 1e18),
                   "density": Field(float, "kg/m^3", 1e-3, 1e5)}
SECTION_FIELDS = {"material": Field(str), "outer_diameter": Field(float, "m", 1e-4, 10.0),
                  "wall": Field(float, "m", 1e-5, 5.0), "timoshenko": Field(bool, required=False, default=False)}
#: A coordinate, m (fuselage frame), an orientation vector's entry, a lumped mass and its rotary inertia.
COORDINATE = Field(float, "m", -1e3, 1e3)
ORIENTATION = Field(float, "", -1e3, 1e3)
MASS = Field(float, "kg", 0.0, 1e6)
INERTIA = Field(float, "kg m^2", 0.0, 1e7)
STRUCTURE_FIELDS = {"mass": Field(float, "kg", 0.0, 1e6, low_open=True, required=False)}
#: The six DOFs of a node, in order.
DIRECTIONS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass
class Element:
    """A beam between two nodes (indices), with its section name, orientation and group."""

    a: int
    b: int
    section: str
    orientation: np.ndarray
    group: str


@dataclass
class LumpedMass:
    """A point mass (kg) with rotary inertia (kg m^2, about global x, y, z) at a node."""

    node: int
    mass: float
    inertia: np.ndarray
    group: str


@dataclass
class FuselageModel:
    """A validated fuselage.

    Attributes
    ----------
    source : str
    node_names : list of str
    xyz : numpy.ndarray
        (n_nodes, 3) coordinates, m (fuselage frame: x aft, y starboard, z up).
    sections : dict
        Section by name (density already scaled to the structural mass).
    elements : list of Element
    masses : list of LumpedMass
    points : dict
        Node index by point name.
    supports : list of int
        Global DOFs held fixed (empty: free-free).
    damping : float or None
        Modal damping ratio of the elastic modes from ``[modal] damping``, or None if the
        file sets none.
    """

    source: str
    node_names: list
    xyz: np.ndarray
    sections: dict
    elements: list
    masses: list
    points: dict = field(default_factory=dict)
    supports: list = field(default_factory=list)
    damping: float | None = None

    @property
    def free(self) -> bool:
        """True without supports: a free-free airframe with six rigid-body modes."""
        return not self.supports

    def active_dofs(self) -> np.ndarray:
        """Global DOFs that are not held by a support."""
        return np.setdiff1d(np.arange(self.n_dof), np.array(self.supports, dtype=int))

    @property
    def n_nodes(self) -> int:
        return len(self.node_names)

    @property
    def n_dof(self) -> int:
        return 6 * self.n_nodes

    def element_length(self, el: Element) -> float:
        return float(np.linalg.norm(self.xyz[el.b] - self.xyz[el.a]))

    def structural_mass(self) -> float:
        """Mass of the beam elements, kg."""
        return sum(self.sections[e.section].density * self.sections[e.section].area * self.element_length(e)
                   for e in self.elements)

    def group_masses(self) -> dict[str, float]:
        """Mass by group (the beams are ``structure``), kg."""
        out = {"structure": self.structural_mass()}
        for m in self.masses:
            out[m.group] = out.get(m.group, 0.0) + m.mass
        return out

    def dof(self, point: str, direction: str) -> int:
        """Global DOF index of a named point (or node) and direction x, y, z, rx, ry, rz.

        Raises
        ------
        InputError
            If the model has no such point or node.
        """
        if point in self.points:
            node = self.points[point]
        elif point in self.node_names:
            node = self.node_names.index(point)
        else:
            raise InputError(self.source, "points", f"no point or node '{point}' (points: {', '.join(self.points)})")
        return 6 * node + DIRECTIONS.index(direction)


def _default_orientation(xa, xb) -> np.ndarray:
    d = np.asarray(xb) - np.asarray(xa)
    d = d / np.linalg.norm(d)
    return np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])


def _vector(source: str, name: str, value, spec: Field = COORDINATE) -> np.ndarray:
    """Three checked numbers (:func:`symrotor.validation.check_list`)."""
    return np.array(check_list(source, name, value, spec, length=3), dtype=float)


def _materials_and_sections(source: str, raw: dict) -> dict:
    mats = raw.get("materials")
    if not isinstance(mats, dict) or not mats:
        raise InputError(source, "materials", "missing table of materials")
    mats = {name: check_table(source, f"materials.{name}", m, MATERIAL_FIELDS) for name, m in mats.items()}
    secs = raw.get("sections")
    if not isinstance(secs, dict) or not secs:
        raise InputError(source, "sections", "missing table of sections")
    out = {}
    for name, s in secs.items():
        s = check_table(source, f"sections.{name}", s, SECTION_FIELDS)
        if s["material"] not in mats:
            raise InputError(source, f"sections.{name}.material", f"unknown material '{s['material']}'; known: {', '.join(mats)}")
        if 2 * s["wall"] > s["outer_diameter"]:
            raise InputError(source, f"sections.{name}.wall", f"must be <= half the outer diameter ({s['outer_diameter'] / 2:g} m)")
        m = mats[s["material"]]
        out[name] = Section.tube(s["outer_diameter"], s["wall"], m["E"], m["G"], m["density"], s["timoshenko"])
    return out


TOP = ("materials", "sections", "truss", "nodes", "elements", "masses", "points", "structure", "supports", "modal")
#: A modal damping ratio, a fraction of critical: [0, 1) (an airframe is far below critical).
DAMPING_FIELD = Field(float, "", 0.0, 1.0, high_open=True)
#: ``[modal]``: the damping ratio of every elastic mode.
MODAL_FIELDS = {"damping": replace(DAMPING_FIELD, required=False)}


def _node_list(source: str, raw: dict, nodes: list) -> tuple[list, dict, np.ndarray]:
    """Node names, their index and coordinates: the truss's nodes, then ``[[nodes]]``."""
    for k, n in enumerate(check_tables(source, "nodes", raw.get("nodes", []))):
        check_table(source, f"nodes[{k}]", {kk: v for kk, v in n.items() if kk != "xyz"}, {"name": Field(str)}, ("xyz",))
        nodes.append((n["name"], list(_vector(source, f"nodes[{k}].xyz", n.get("xyz")))))
    names = [n for n, _ in nodes]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(source, "nodes", f"node name '{dup}' used twice")
    return names, {n: i for i, n in enumerate(names)}, np.array([c for _, c in nodes], dtype=float)


def _element_list(source: str, raw: dict, elems: list, index: dict, xyz: np.ndarray, sections: dict) -> list:
    """Elements of the truss and of ``[[elements]]``, checked against nodes and sections."""
    for k, e in enumerate(check_tables(source, "elements", raw.get("elements", []))):
        check_table(source, f"elements[{k}]", {kk: v for kk, v in e.items() if kk not in ("nodes", "orientation")},
                    {"section": Field(str), "group": Field(str, required=False, default="structure")},
                    ("nodes", "orientation"))
        ends = e.get("nodes")
        if not (isinstance(ends, list) and len(ends) == 2 and all(isinstance(v, str) for v in ends)):
            raise InputError(source, f"elements[{k}].nodes", "must be a list of two node names")
        elems.append((ends[0], ends[1], e["section"], e.get("group", "structure"), e.get("orientation"), f"elements[{k}]"))
    elements = []
    for a, b, sec, group, orient, where in elems:
        for end in (a, b):
            if end not in index:
                raise InputError(source, f"{where}.nodes", f"unknown node '{end}'")
        if sec not in sections:
            raise InputError(source, f"{where}.section", f"unknown section '{sec}'; known: {', '.join(sections)}")
        ia, ib = index[a], index[b]
        orient = None if orient is None else _vector(source, f"{where}.orientation", orient, ORIENTATION)
        elements.append(Element(ia, ib, sec, check_element_geometry(source, where, xyz[ia], xyz[ib], orient,
                                                                    (a, b)), group))
    return elements


def check_element_geometry(source: str, where: str, xa: np.ndarray, xb: np.ndarray, orientation: np.ndarray | None,
                           names: tuple) -> np.ndarray:
    """Check that an element has a length and an orientation vector off its axis; return the
    orientation (the default one if None).

    Parameters
    ----------
    source, where : str
        File and element, for messages (``where.nodes``, ``where.orientation``).
    xa, xb : numpy.ndarray
        Its end nodes' coordinates, m.
    orientation : numpy.ndarray or None
        The vector in its local x-y plane, as given.
    names : tuple
        Its end nodes' names, for the message.

    Raises
    ------
    InputError
        For a zero-length element, or a zero orientation vector or one parallel to it.
    """
    if np.linalg.norm(xb - xa) < 1e-9:
        raise InputError(source, f"{where}.nodes", f"zero-length element between '{names[0]}' and '{names[1]}'")
    orient = _default_orientation(xa, xb) if orientation is None else orientation
    d = (xb - xa) / np.linalg.norm(xb - xa)
    if np.linalg.norm(orient) < 1e-9:
        raise InputError(source, f"{where}.orientation", "must not be zero")
    if np.linalg.norm(np.cross(d, orient)) < 1e-6 * np.linalg.norm(orient):
        raise InputError(source, f"{where}.orientation", "must not be parallel to the element")
    return orient


def _point_table(source: str, raw: dict, points: dict, index: dict) -> dict:
    """Named points (the truss's, then ``[points]``) as node indices."""
    table = raw.get("points", {})
    if not isinstance(table, dict):
        raise InputError(source, "points", "must be a table of node names by point name")
    points = {**points, **check_table(source, "points", table, {k: Field(str) for k in table})}
    for name, node in points.items():
        if node not in index:
            raise InputError(source, f"points.{name}", f"unknown node '{node}'")
    return {k: index[v] for k, v in points.items()}


def _node_of(source: str, name: str, target: str, points: dict, index: dict) -> int:
    """The node index of a named point or node (``name`` the field it came from)."""
    node = points.get(target, index.get(target))
    if node is None:
        raise InputError(source, name, f"unknown node or point '{target}'")
    return node


def _mass_list(source: str, raw: dict, points: dict, index: dict) -> list:
    """The ``[[masses]]`` at named points or nodes."""
    masses = []
    for k, m in enumerate(check_tables(source, "masses", raw.get("masses", []))):
        check_table(source, f"masses[{k}]", {kk: v for kk, v in m.items() if kk != "inertia"},
                    {"node": Field(str), "mass": MASS, "group": Field(str)}, ("inertia",))
        node = _node_of(source, f"masses[{k}].node", m["node"], points, index)
        inertia = _vector(source, f"masses[{k}].inertia", m["inertia"], INERTIA) if "inertia" in m else np.zeros(3)
        masses.append(LumpedMass(node, float(m["mass"]), inertia, m["group"]))
    return masses


def _support_list(source: str, raw: dict, points: dict, index: dict) -> list:
    """The global DOFs held by ``[[supports]]``, sorted."""
    supports = []
    for k, sp in enumerate(check_tables(source, "supports", raw.get("supports", []))):
        check_table(source, f"supports[{k}]", {kk: v for kk, v in sp.items() if kk != "dofs"}, {"node": Field(str)}, ("dofs",))
        node = _node_of(source, f"supports[{k}].node", sp["node"], points, index)
        held = sp.get("dofs", list(DIRECTIONS))
        if not isinstance(held, list) or not held or any(not isinstance(d, str) or d not in DIRECTIONS for d in held):
            raise InputError(source, f"supports[{k}].dofs", "must be a list of x, y, z, rx, ry, rz")
        supports += [6 * node + DIRECTIONS.index(d) for d in held]
    return sorted(set(supports))


def parse_fuselage(raw: dict, source: str) -> FuselageModel:
    """Validate a parsed fuselage file into a FuselageModel."""
    for key in raw:
        if key not in TOP:
            raise InputError(source, key, "unknown table; allowed: " + ", ".join(TOP))
    sections = _materials_and_sections(source, raw)
    nodes, elems, points = [], [], {}
    if "truss" in raw:
        nodes, elems, points = build_truss(source, raw["truss"])
        elems = [(a, b, sec, grp, None, f"truss (element {a}-{b})") for a, b, sec, grp in elems]
    names, index, xyz = _node_list(source, raw, nodes)
    elements = _element_list(source, raw, elems, index, xyz, sections)
    points = _point_table(source, raw, points, index)
    masses = _mass_list(source, raw, points, index)
    supports = _support_list(source, raw, points, index)
    modal = check_table(source, "modal", raw.get("modal", {}), MODAL_FIELDS)
    model = FuselageModel(source, names, xyz, sections, elements, masses, points, supports, modal.get("damping"))
    check_connectivity(model)
    structure = check_table(source, "structure", raw.get("structure", {}), STRUCTURE_FIELDS)
    if "mass" in structure:
        scale = structure["mass"] / model.structural_mass()
        model = replace(model, sections={n: _scaled(s, scale) for n, s in model.sections.items()})
    return model


def _scaled(s: Section, factor: float) -> Section:
    return replace(s, density=s.density * factor)


def check_connectivity(model: FuselageModel) -> None:
    """Refuse a model with a node that no element touches or that falls apart into parts.

    Raises
    ------
    InputError
        Naming the model's source and a node.
    """
    n = model.n_nodes
    touched = np.zeros(n, bool)
    rows = [e.a for e in model.elements]
    cols = [e.b for e in model.elements]
    touched[rows] = True
    touched[cols] = True
    if not touched.all():
        bad = model.node_names[int(np.argmin(touched))]
        raise InputError(model.source, "nodes", f"node '{bad}' has no element, so no stiffness")
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    count, labels = connected_components(graph, directed=False)
    if count > 1:
        other = model.node_names[int(np.argmax(labels != labels[0]))]
        raise InputError(model.source, "elements", f"the structure falls apart into {count} parts (e.g. node '{other}' is not connected to '{model.node_names[0]}')")


def load_fuselage(path: str | Path) -> FuselageModel:
    """Load and validate a fuselage file."""
    return parse_fuselage(load_toml(path), str(path))
