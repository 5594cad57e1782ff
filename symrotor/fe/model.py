"""The fuselage model: nodes, beam elements, sections, lumped masses and named points.

A fuselage file (TOML, keys in ``docs/fuselage.md``) lists ``[materials]`` and
``[sections]`` (tubes), and then either explicit ``[[nodes]]``, ``[[elements]]`` or a
``[truss]`` table from which :func:`build_truss` generates the light-helicopter truss, or
both. ``[[masses]]`` are lumped masses (with optional rotary inertia) at nodes or named
points, ``[points]`` names nodes, optional ``[[supports]]`` hold DOFs of nodes (free-free by
default), ``[structure] mass`` sets the total mass of the beam
elements: their material density is scaled to it, so that the truss carries the mass of
the skins, frames and fittings it stands for. Validation names the file and the field of
the first problem: unknown keys or names, missing sections, zero-length elements,
disconnected parts, nodes without stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..errors import InputError
from ..validation import Field, check_table, load_toml
from .beam import Section

POS = dict(low=0.0, low_open=True)
MATERIAL_FIELDS = {"E": Field(float, "Pa", **POS), "G": Field(float, "Pa", **POS), "density": Field(float, "kg/m^3", **POS)}
SECTION_FIELDS = {"material": Field(str), "outer_diameter": Field(float, "m", **POS), "wall": Field(float, "m", **POS),
                  "timoshenko": Field(bool, required=False, default=False)}
POINT_NAMES = ("hub", "port", "starboard", "engine", "tail_gearbox", "end_plate")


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
    """

    source: str
    node_names: list
    xyz: np.ndarray
    sections: dict
    elements: list
    masses: list
    points: dict = field(default_factory=dict)
    supports: list = field(default_factory=list)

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
        """Global DOF index of a named point (or node) and direction x, y, z, rx, ry, rz."""
        dirs = ("x", "y", "z", "rx", "ry", "rz")
        node = self.points[point] if point in self.points else self.node_names.index(point)
        return 6 * node + dirs.index(direction)


def _default_orientation(xa, xb) -> np.ndarray:
    d = np.asarray(xb) - np.asarray(xa)
    d = d / np.linalg.norm(d)
    return np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])


def _vector(source, name, value, n=3):
    ok = isinstance(value, list) and len(value) == n and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    if not ok:
        raise InputError(source, name, f"must be a list of {n} numbers")
    return np.array(value, dtype=float)


def build_truss(source: str, t: dict) -> tuple[list, list, list, dict]:
    """Nodes, elements (node names), groups and named points of the light-helicopter truss.

    Cabin frames of six nodes (floor and roof, port, centre, starboard) at the cabin
    stations, an engine bay of rectangular frames tapering aft, a triangular tail boom
    tapering to the tail gearbox, a transmission deck with struts to the gearbox and the
    mast up to the hub, an engine mount on the engine deck and an end plate behind the
    tail gearbox. Every bay is braced by diagonals.
    """
    spec = {
        "cabin_stations": Field(str), "cabin_half_width": Field(float, "m", **POS), "floor_z": Field(float, "m"),
        "roof_z": Field(float, "m"), "engine_stations": Field(str), "engine_half_width": Field(float, "m", **POS),
        "engine_floor_z": Field(float, "m"), "boom_end_x": Field(float, "m"), "boom_bays": Field(int, "", 1, 40),
        "boom_root_half_width": Field(float, "m", **POS), "boom_tip_half_width": Field(float, "m", **POS),
        "boom_root_height": Field(float, "m", **POS), "boom_tip_height": Field(float, "m", **POS),
        "boom_top_z": Field(float, "m"), "gearbox_z": Field(float, "m"), "hub_z": Field(float, "m"),
        "engine_mount_z": Field(float, "m"), "end_plate_offset": Field(float, "m", **POS),
        "sections": Field(str),
    }
    lists = ("cabin_stations", "engine_stations")
    raw = {k: v for k, v in t.items() if k not in lists + ("sections",)}
    p = check_table(source, "truss", raw, {k: v for k, v in spec.items() if k not in lists + ("sections",)})
    for k in lists:
        if k not in t or not isinstance(t[k], list) or not all(isinstance(v, (int, float)) for v in t[k]):
            raise InputError(source, f"truss.{k}", "must be a list of stations x, m (increasing)")
        if any(b <= a for a, b in zip(t[k], t[k][1:])):
            raise InputError(source, f"truss.{k}", "stations must increase")
        p[k] = [float(v) for v in t[k]]
    sec = t.get("sections")
    roles = ("frame", "longeron", "diagonal", "boom", "mast", "strut")
    if not isinstance(sec, dict):
        raise InputError(source, "truss.sections", "must be a table mapping " + ", ".join(roles) + " to section names")
    for r in roles:
        if r not in sec:
            raise InputError(source, f"truss.sections.{r}", "missing (a section name)")

    nodes, elems = [], []

    def node(name, x, y, z):
        nodes.append((name, [x, y, z]))
        return name

    def beam(a, b, role, group):
        elems.append((a, b, sec[role], group))

    w, fz, rz = p["cabin_half_width"], p["floor_z"], p["roof_z"]
    frames = []
    for i, x in enumerate(p["cabin_stations"]):
        f = {k: node(f"c{i}_{k}", x, y, z) for k, y, z in
             (("fp", -w, fz), ("fc", 0.0, fz), ("fs", w, fz), ("rp", -w, rz), ("rc", 0.0, rz), ("rs", w, rz))}
        for a, b in (("fp", "fc"), ("fc", "fs"), ("rp", "rc"), ("rc", "rs"), ("fp", "rp"), ("fs", "rs")):
            beam(f[a], f[b], "frame", "cabin")
        for a, b in (("fc", "rp"), ("fc", "rs")):
            beam(f[a], f[b], "diagonal", "cabin")
        frames.append(f)
    for f0, f1 in zip(frames, frames[1:]):
        for k in f0:
            beam(f0[k], f1[k], "longeron", "cabin")
        for a, b in (("fp", "rp"), ("fs", "rs"), ("fp", "fc"), ("rc", "rs")):
            beam(f0[a], f1[b], "diagonal", "cabin")

    we, ez = p["engine_half_width"], p["engine_floor_z"]
    prev = {k: frames[-1][k] for k in ("fp", "fs", "rp", "rs")}
    eng_frames = []
    for i, x in enumerate(p["engine_stations"]):
        f = {k: node(f"e{i}_{k}", x, y, z) for k, y, z in
             (("fp", -we, ez), ("fs", we, ez), ("rp", -we, rz), ("rs", we, rz))}
        for a, b in (("fp", "fs"), ("rp", "rs"), ("fp", "rp"), ("fs", "rs")):
            beam(f[a], f[b], "frame", "engine_bay")
        beam(f["fp"], f["rs"], "diagonal", "engine_bay")
        for k in f:
            beam(prev[k], f[k], "longeron", "engine_bay")
        for a, b in (("fp", "rp"), ("fs", "rs"), ("rp", "rs"), ("fp", "fs")):
            beam(prev[a], f[b], "diagonal", "engine_bay")
        prev = f
        eng_frames.append(f)

    x0, x1, nb = p["engine_stations"][-1], p["boom_end_x"], p["boom_bays"]
    if x1 <= x0:
        raise InputError(source, "truss.boom_end_x", f"must be aft of the last engine station ({x0:g} m)")
    top = p["boom_top_z"]
    prev_b = {"t": prev["rp"], "bp": prev["fp"], "bs": prev["fs"]}
    boom = []
    for i in range(1, nb + 1):
        s = i / nb
        x = x0 + s * (x1 - x0)
        hw = p["boom_root_half_width"] + s * (p["boom_tip_half_width"] - p["boom_root_half_width"])
        h = p["boom_root_height"] + s * (p["boom_tip_height"] - p["boom_root_height"])
        f = {"t": node(f"b{i}_t", x, 0.0, top), "bp": node(f"b{i}_bp", x, -hw, top - h), "bs": node(f"b{i}_bs", x, hw, top - h)}
        for a, b in (("t", "bp"), ("t", "bs"), ("bp", "bs")):
            beam(f[a], f[b], "boom", "tail_boom")
        for k in f:
            beam(prev_b[k], f[k], "boom", "tail_boom")
        for a, b in (("t", "bp"), ("bs", "t"), ("bp", "bs")):
            beam(prev_b[a], f[b], "diagonal", "tail_boom")
        prev_b = f
        boom.append(f)
    if len(p["engine_stations"]):  # the boom root also ties to the other roof corner
        beam(eng_frames[-1]["rs"], boom[0]["t"], "boom", "tail_boom")

    # Transmission deck: the gearbox sits on struts from the roof corners of the two cabin
    # frames nearest the hub (x = 0); the mast carries the hub above it.
    xs = np.array(p["cabin_stations"])
    near = sorted(np.argsort(np.abs(xs))[:2])
    gb = node("gearbox", 0.0, 0.0, p["gearbox_z"])
    for i in near:
        for k in ("rp", "rc", "rs"):
            beam(frames[i][k], gb, "strut", "transmission")
    hub = node("hub", 0.0, 0.0, p["hub_z"])
    beam(gb, hub, "mast", "transmission")
    # Engine mount on the engine deck, between the engine-bay roof corners.
    ex = 0.5 * (p["cabin_stations"][-1] + p["engine_stations"][-1])
    eng = node("engine", ex, 0.0, p["engine_mount_z"])
    for k in ("rp", "rs"):
        beam(frames[-1][k], eng, "strut", "engine_bay")
        beam(eng_frames[-1][k], eng, "strut", "engine_bay")
    end = node("end_plate", x1 + p["end_plate_offset"], 0.0, top)
    for k in ("t", "bp", "bs"):
        beam(boom[-1][k], end, "strut", "tail_boom")
    mid = len(frames) // 2 if len(frames) < 3 else 1
    points = {"hub": hub, "port": frames[mid]["fp"], "starboard": frames[mid]["fs"], "engine": eng,
              "tail_gearbox": boom[-1]["t"], "end_plate": end}
    return nodes, elems, points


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


TOP = ("materials", "sections", "truss", "nodes", "elements", "masses", "points", "structure", "supports")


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
    for k, n in enumerate(raw.get("nodes", [])):
        check_table(source, f"nodes[{k}]", {kk: v for kk, v in n.items() if kk != "xyz"}, {"name": Field(str)}, ("xyz",))
        nodes.append((n["name"], list(_vector(source, f"nodes[{k}].xyz", n.get("xyz")))))
    names = [n for n, _ in nodes]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(source, "nodes", f"node name '{dup}' used twice")
    index = {n: i for i, n in enumerate(names)}
    xyz = np.array([c for _, c in nodes], dtype=float)
    for k, e in enumerate(raw.get("elements", [])):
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
        if np.linalg.norm(xyz[ib] - xyz[ia]) < 1e-9:
            raise InputError(source, f"{where}.nodes", f"zero-length element between '{a}' and '{b}'")
        orient = _default_orientation(xyz[ia], xyz[ib]) if orient is None else _vector(source, f"{where}.orientation", orient)
        d = (xyz[ib] - xyz[ia]) / np.linalg.norm(xyz[ib] - xyz[ia])
        if np.linalg.norm(np.cross(d, orient)) < 1e-6 * np.linalg.norm(orient):
            raise InputError(source, f"{where}.orientation", "must not be parallel to the element")
        elements.append(Element(ia, ib, sec, orient, group))
    for name, node in check_table(source, "points", raw.get("points", {}), {p: Field(str, required=False) for p in POINT_NAMES},
                                  extra_ok=tuple(k for k in raw.get("points", {}) if k not in POINT_NAMES)).items():
        points[name] = node
    for name, node in list(points.items()):
        if node not in index:
            raise InputError(source, f"points.{name}", f"unknown node '{node}'")
    points = {k: index[v] for k, v in points.items()}
    missing = [p for p in POINT_NAMES if p not in points]
    if missing:
        raise InputError(source, "points", "missing named points: " + ", ".join(missing))
    masses = []
    for k, m in enumerate(raw.get("masses", [])):
        check_table(source, f"masses[{k}]", {kk: v for kk, v in m.items() if kk != "inertia"},
                    {"node": Field(str), "mass": Field(float, "kg", 0.0), "group": Field(str)}, ("inertia",))
        target = m["node"]
        node = points.get(target, index.get(target))
        if node is None:
            raise InputError(source, f"masses[{k}].node", f"unknown node or point '{target}'")
        inertia = _vector(source, f"masses[{k}].inertia", m["inertia"]) if "inertia" in m else np.zeros(3)
        if np.any(inertia < 0):
            raise InputError(source, f"masses[{k}].inertia", "must be >= 0 kg m^2")
        masses.append(LumpedMass(node, float(m["mass"]), inertia, m["group"]))
    supports = []
    for k, sp in enumerate(raw.get("supports", [])):
        check_table(source, f"supports[{k}]", {kk: v for kk, v in sp.items() if kk != "dofs"}, {"node": Field(str)}, ("dofs",))
        node = points.get(sp["node"], index.get(sp["node"]))
        if node is None:
            raise InputError(source, f"supports[{k}].node", f"unknown node or point '{sp['node']}'")
        dirs = ("x", "y", "z", "rx", "ry", "rz")
        held = sp.get("dofs", list(dirs))
        if not isinstance(held, list) or any(d not in dirs for d in held):
            raise InputError(source, f"supports[{k}].dofs", "must be a list of x, y, z, rx, ry, rz")
        supports += [6 * node + dirs.index(d) for d in held]
    model = FuselageModel(source, names, xyz, sections, elements, masses, points, sorted(set(supports)))
    _check_connectivity(model)
    structure = check_table(source, "structure", raw.get("structure", {}), {"mass": Field(float, "kg", **POS, required=False)})
    if "mass" in structure:
        scale = structure["mass"] / model.structural_mass()
        model.sections = {n: _scaled(s, scale) for n, s in model.sections.items()}
    return model


def _scaled(s: Section, factor: float) -> Section:
    return replace(s, density=s.density * factor)


def _check_connectivity(model: FuselageModel) -> None:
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
