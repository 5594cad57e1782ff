"""The parametric light-helicopter truss of a fuselage file's ``[truss]`` table.

Cabin frames of six nodes (floor and roof, port/centre/starboard) at the cabin stations, an
engine bay of rectangular frames tapering aft, a triangular tail boom tapering to the tail
gearbox, a transmission deck with struts to the gearbox and the mast up to the hub, an
engine mount on the engine deck and an end plate behind the tail gearbox. Every bay is
braced by diagonals. Frame: x aft, y starboard, z up, m (``docs/fuselage.md``).

:func:`build_truss` returns plain lists (node names and coordinates, elements by node
names, section roles and groups) and the helicopter's named points; the generic model
(:mod:`symrotor.fe.model`) turns them into a :class:`~symrotor.fe.model.FuselageModel`.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..validation import Field, check_list, check_table

#: A length, m, and a coordinate, m (fuselage frame), as the fuselage file bounds them.
LENGTH = dict(low=1e-3, high=100.0)
COORDINATE = Field(float, "m", -100.0, 100.0)

#: The named points the truss provides (what the cabin-vibration analyses look for).
HELICOPTER_POINTS = ("hub", "port", "starboard", "engine", "tail_gearbox", "end_plate")

#: Roles of the tubes, each mapped to a section name by ``[truss] sections``.
ROLES = ("frame", "longeron", "diagonal", "boom", "mast", "strut")

SCALARS = {
    "cabin_half_width": Field(float, "m", **LENGTH), "floor_z": COORDINATE, "roof_z": COORDINATE,
    "engine_half_width": Field(float, "m", **LENGTH), "engine_floor_z": COORDINATE,
    "boom_end_x": COORDINATE, "boom_bays": Field(int, "", 1, 40),
    "boom_root_half_width": Field(float, "m", **LENGTH), "boom_tip_half_width": Field(float, "m", **LENGTH),
    "boom_root_height": Field(float, "m", **LENGTH), "boom_tip_height": Field(float, "m", **LENGTH),
    "boom_top_z": COORDINATE, "gearbox_z": COORDINATE, "hub_z": COORDINATE,
    "engine_mount_z": COORDINATE, "end_plate_offset": Field(float, "m", **LENGTH),
}
#: The station lists and the fewest stations each needs: two cabin frames carry the
#: transmission struts, one engine-bay frame the engine mount and the boom root.
STATION_LISTS = {"cabin_stations": 2, "engine_stations": 1}


class _Truss:
    """Collects nodes ``(name, [x, y, z])`` and elements ``(a, b, section, group)``."""

    def __init__(self, sections: dict) -> None:
        self.sections = sections
        self.nodes: list = []
        self.elements: list = []

    def node(self, name: str, x: float, y: float, z: float) -> str:
        self.nodes.append((name, [x, y, z]))
        return name

    def beam(self, a: str, b: str, role: str, group: str) -> None:
        self.elements.append((a, b, self.sections[role], group))


def truss_parameters(source: str, table: dict) -> tuple[dict, dict]:
    """The checked values of a ``[truss]`` table and its section of each role.

    Raises
    ------
    InputError
        Naming the file and the ``truss.*`` field.
    """
    if not isinstance(table, dict):
        raise InputError(source, "truss", "must be a table")
    raw = {k: v for k, v in table.items() if k not in (*STATION_LISTS, "sections")}
    p = check_table(source, "truss", raw, SCALARS)
    for k, fewest in STATION_LISTS.items():
        p[k] = check_list(source, f"truss.{k}", table.get(k), COORDINATE, min_length=fewest)
        if any(b <= a for a, b in zip(p[k], p[k][1:])):
            raise InputError(source, f"truss.{k}", "stations must increase")
    sec = table.get("sections")
    if not isinstance(sec, dict):
        raise InputError(source, "truss.sections", "must be a table mapping " + ", ".join(ROLES) + " to section names")
    sec = check_table(source, "truss.sections", sec, {r: Field(str) for r in ROLES})
    if p["engine_stations"][0] <= p["cabin_stations"][-1]:
        raise InputError(source, "truss.engine_stations", f"must be aft of the last cabin station ({p['cabin_stations'][-1]:g} m)")
    if p["boom_end_x"] <= p["engine_stations"][-1]:
        raise InputError(source, "truss.boom_end_x", f"must be aft of the last engine station ({p['engine_stations'][-1]:g} m)")
    return p, sec


def _cabin(t: _Truss, p: dict) -> list[dict]:
    """Cabin frames at the cabin stations, longerons and the diagonals of every bay."""
    w, fz, rz = p["cabin_half_width"], p["floor_z"], p["roof_z"]
    frames = []
    for i, x in enumerate(p["cabin_stations"]):
        f = {k: t.node(f"c{i}_{k}", x, y, z) for k, y, z in
             (("fp", -w, fz), ("fc", 0.0, fz), ("fs", w, fz), ("rp", -w, rz), ("rc", 0.0, rz), ("rs", w, rz))}
        for a, b in (("fp", "fc"), ("fc", "fs"), ("rp", "rc"), ("rc", "rs"), ("fp", "rp"), ("fs", "rs")):
            t.beam(f[a], f[b], "frame", "cabin")
        for a, b in (("fc", "rp"), ("fc", "rs")):
            t.beam(f[a], f[b], "diagonal", "cabin")
        frames.append(f)
    for f0, f1 in zip(frames, frames[1:]):
        for k in f0:
            t.beam(f0[k], f1[k], "longeron", "cabin")
        for a, b in (("fp", "rp"), ("fs", "rs"), ("fp", "fc"), ("rc", "rs")):
            t.beam(f0[a], f1[b], "diagonal", "cabin")
    return frames


def _engine_bay(t: _Truss, p: dict, cabin_end: dict) -> list[dict]:
    """Rectangular frames aft of the cabin, tapering, with a raised floor."""
    we, ez, rz = p["engine_half_width"], p["engine_floor_z"], p["roof_z"]
    prev = {k: cabin_end[k] for k in ("fp", "fs", "rp", "rs")}
    frames = []
    for i, x in enumerate(p["engine_stations"]):
        f = {k: t.node(f"e{i}_{k}", x, y, z) for k, y, z in
             (("fp", -we, ez), ("fs", we, ez), ("rp", -we, rz), ("rs", we, rz))}
        for a, b in (("fp", "fs"), ("rp", "rs"), ("fp", "rp"), ("fs", "rs")):
            t.beam(f[a], f[b], "frame", "engine_bay")
        t.beam(f["fp"], f["rs"], "diagonal", "engine_bay")
        for k in f:
            t.beam(prev[k], f[k], "longeron", "engine_bay")
        for a, b in (("fp", "rp"), ("fs", "rs"), ("rp", "rs"), ("fp", "fs")):
            t.beam(prev[a], f[b], "diagonal", "engine_bay")
        prev = f
        frames.append(f)
    return frames


def _tail_boom(t: _Truss, p: dict, bay_end: dict) -> list[dict]:
    """A triangular boom of ``boom_bays`` bays from the engine bay to the tail gearbox."""
    x0, x1, nb = p["engine_stations"][-1], p["boom_end_x"], p["boom_bays"]
    top = p["boom_top_z"]
    prev = {"t": bay_end["rp"], "bp": bay_end["fp"], "bs": bay_end["fs"]}
    boom = []
    for i in range(1, nb + 1):
        s = i / nb
        x = x0 + s * (x1 - x0)
        hw = p["boom_root_half_width"] + s * (p["boom_tip_half_width"] - p["boom_root_half_width"])
        h = p["boom_root_height"] + s * (p["boom_tip_height"] - p["boom_root_height"])
        f = {"t": t.node(f"b{i}_t", x, 0.0, top), "bp": t.node(f"b{i}_bp", x, -hw, top - h),
             "bs": t.node(f"b{i}_bs", x, hw, top - h)}
        for a, b in (("t", "bp"), ("t", "bs"), ("bp", "bs")):
            t.beam(f[a], f[b], "boom", "tail_boom")
        for k in f:
            t.beam(prev[k], f[k], "boom", "tail_boom")
        for a, b in (("t", "bp"), ("bs", "t"), ("bp", "bs")):
            t.beam(prev[a], f[b], "diagonal", "tail_boom")
        prev = f
        boom.append(f)
    return boom


def _transmission(t: _Truss, p: dict, frames: list[dict]) -> str:
    """The gearbox on struts from the roof corners of the two cabin frames nearest the hub
    (x = 0), and the mast up to the hub; returns the hub node."""
    xs = np.array(p["cabin_stations"])
    near = sorted(np.argsort(np.abs(xs))[:2])
    gb = t.node("gearbox", 0.0, 0.0, p["gearbox_z"])
    for i in near:
        for k in ("rp", "rc", "rs"):
            t.beam(frames[i][k], gb, "strut", "transmission")
    hub = t.node("hub", 0.0, 0.0, p["hub_z"])
    t.beam(gb, hub, "mast", "transmission")
    return hub


def _engine_mount(t: _Truss, p: dict, cabin_end: dict, bay_end: dict) -> str:
    """The engine on struts between the roof corners of the cabin's last frame and the engine bay's."""
    ex = 0.5 * (p["cabin_stations"][-1] + p["engine_stations"][-1])
    eng = t.node("engine", ex, 0.0, p["engine_mount_z"])
    for k in ("rp", "rs"):
        t.beam(cabin_end[k], eng, "strut", "engine_bay")
        t.beam(bay_end[k], eng, "strut", "engine_bay")
    return eng


def _end_plate(t: _Truss, p: dict, boom_end: dict) -> str:
    """The end plate behind the tail gearbox on three struts."""
    end = t.node("end_plate", p["boom_end_x"] + p["end_plate_offset"], 0.0, p["boom_top_z"])
    for k in ("t", "bp", "bs"):
        t.beam(boom_end[k], end, "strut", "tail_boom")
    return end


def build_truss(source: str, table: dict) -> tuple[list, list, dict]:
    """Nodes, elements and named points of the light-helicopter truss of a ``[truss]`` table.

    Returns
    -------
    nodes : list
        ``(name, [x, y, z])``, m.
    elements : list
        ``(node a, node b, section name, group)``.
    points : dict
        Node name of each of :data:`HELICOPTER_POINTS`.
    """
    p, sections = truss_parameters(source, table)
    t = _Truss(sections)
    frames = _cabin(t, p)
    bay = _engine_bay(t, p, frames[-1])
    boom = _tail_boom(t, p, bay[-1])
    t.beam(bay[-1]["rs"], boom[0]["t"], "boom", "tail_boom")  # the boom root also ties to the other roof corner
    hub = _transmission(t, p, frames)
    eng = _engine_mount(t, p, frames[-1], bay[-1])
    end = _end_plate(t, p, boom[-1])
    mid = len(frames) // 2 if len(frames) < 3 else 1
    points = {"hub": hub, "port": frames[mid]["fp"], "starboard": frames[mid]["fs"], "engine": eng,
              "tail_gearbox": boom[-1]["t"], "end_plate": end}
    return t.nodes, t.elements, points
