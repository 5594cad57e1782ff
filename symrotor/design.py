"""Design variables of the blades: which properties a design study may change, and by how much.

A case file's ``[design]`` table (``docs/optimisation.md``) lists the variables: a blade
field by its name in the rotor file, the blades it applies to (one variable for the whole
rotor, or one per blade) and its bounds, in the field's own units (SI; degrees only in
fields named ``*_deg``):

```toml
[[design.variables]]
field = "mass_per_length"     # kg/m
blades = "all"                # one rotor-wide variable; or a list of blade numbers, one each
lower = 5.605
upper = 6.195
```

Every field a design may name (:func:`design_field`: the scalar ones of
:data:`SCALAR_FIELDS`, a concentrated mass or offset, a distribution factor at a node) enters the nondimensional blade parameter vector
``p`` (:mod:`symrotor.parameters`) linearly, so each blade's ``p`` is an affine function of
the design vector ``d``: ``p_b(d) = p_b0 + S_b (d - d_0)``. The solvers keep ``d``
symbolic (:class:`symrotor.trim.TrimProblem`), so every derivative with respect to a design
variable is exact. Internally each variable is scaled by its initial value (or by a unit
for a field that starts at zero), so that IPOPT sees numbers of order one.

This module is a schema: it imports no solver.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .parameters import parameter_names, unpack
from .rotordata import (BLADE_FIELDS, DISTRIBUTION_FACTOR_FIELD, PITCH_OFFSET_FIELD, POINT_MASS_FIELD,
                        POINT_OFFSET_FIELD, BladeProperties, RotorData, parse_rotor)
from .tomlout import toml_text
from .validation import Field, check_table, check_tables, check_value, load_toml

@dataclass(frozen=True)
class DesignField:
    """How one blade field of the rotor file enters the parameter vector.

    Attributes
    ----------
    name : str
        The field as a design file names it, e.g. ``mass_per_length``, ``masses[0].mass``
        or ``distribution.flap_stiffness[1]``.
    entry : str
        The entry of ``p`` it sets (:func:`symrotor.parameters.parameter_names`).
    unit : str
        Its unit in the file.
    zero_scale : float
        The scale of a variable whose initial value is zero, in the field's unit.
    property_name : str
        The attribute of :class:`symrotor.rotordata.BladeProperties` (SI, rad for angles).
    index : int or None
        The entry of that attribute, for the concentrated masses and the distributions.
    in_degrees : bool
        Whether the file gives it in degrees (the property is in rad).
    spec : Field or None
        The field's declaration in the rotor schema: the range every design must stay in.
    """

    name: str
    entry: str
    unit: str
    zero_scale: float
    property_name: str
    index: int | None = None
    in_degrees: bool = False
    spec: Field | None = None

    def per_unit(self, rotor: RotorData) -> float:
        """The parameter entry per unit of the field (the field is linear in it)."""
        m_ref = rotor.base_blade.mass_per_length
        stiff = m_ref * rotor.omega**2 * rotor.radius**4
        group = self.entry.split("[")[0]
        return {"mass": 1.0 / m_ref, "flap_stiffness": 1.0 / stiff, "lag_stiffness": 1.0 / stiff,
                "torsion_stiffness": 1.0 / stiff, "pitch_offset": math.pi / 180.0, "lift_slope": 1.0, "cd0": 1.0,
                "cm0": 1.0, "point_mass": 1.0 / (m_ref * rotor.radius), "point_offset": 1.0 / rotor.radius,
                }.get(group, 1.0)  # distribution factors enter as they are

    def value(self, blade: BladeProperties) -> float:
        """The field's value on ``blade``, in its unit."""
        value = getattr(blade, self.property_name)
        value = value if self.index is None else value[self.index]
        return math.degrees(value) if self.in_degrees else float(value)

    def set(self, blade: BladeProperties, value: float) -> BladeProperties:
        """``blade`` with the field set to ``value`` (its unit)."""
        value = math.radians(value) if self.in_degrees else float(value)
        if self.index is not None:
            entries = list(getattr(blade, self.property_name))
            entries[self.index] = value
            value = tuple(entries)
        return dataclasses.replace(blade, **{self.property_name: value})


#: Scalar blade fields a design may vary: ``(entry of p, unit, scale of a zero start)``.
SCALAR_FIELDS = {
    "mass_per_length": ("mass", "kg/m", 1.0),
    "flap_stiffness": ("flap_stiffness", "N m^2", 1e4),
    "lag_stiffness": ("lag_stiffness", "N m^2", 1e4),
    "torsion_stiffness": ("torsion_stiffness", "N m^2", 1e3),
    "pitch_offset_deg": ("pitch_offset", "deg", 1.0),
    "lift_slope": ("lift_slope", "1/rad", 1.0),
    "tab_cm0": ("cm0", "", 0.01),
}
#: Concentrated masses (``masses[k].mass``, kg; ``masses[k].offset``, m toward the leading edge).
MASS_FIELDS = {"mass": ("point_mass", "kg", 0.1), "offset": ("point_offset", "m", 0.01)}
#: Distribution factors at the nodes (``distribution.<field>[k]``).
FACTOR_FIELDS = ("mass_per_length", "flap_stiffness", "lag_stiffness", "torsion_stiffness")
#: What a design file may name, in words (for messages).
FIELD_FORMS = (tuple(SCALAR_FIELDS) + ("masses[k].mass", "masses[k].offset")
               + tuple(f"distribution.{f}[k]" for f in FACTOR_FIELDS))
_INDEXED = re.compile(r"^masses\[(\d+)\]\.(mass|offset)$|^distribution\.(\w+)\[(\d+)\]$")


def design_field(source: str, where: str, name, rotor: RotorData) -> DesignField:
    """The :class:`DesignField` a design file's ``field`` names, checked against the rotor.

    Raises
    ------
    InputError
        For a field the model does not have (e.g. a mass station or a node beyond the rotor's).
    """
    if isinstance(name, str) and name in SCALAR_FIELDS:
        entry, unit, zero = SCALAR_FIELDS[name]
        pitch = name == "pitch_offset_deg"
        prop = "pitch_offset" if pitch else name
        spec = PITCH_OFFSET_FIELD if pitch else BLADE_FIELDS[name]
        return DesignField(name, entry, unit, zero, prop, in_degrees=pitch, spec=spec)
    match = _INDEXED.match(name) if isinstance(name, str) else None
    if match is None:
        raise InputError(source, where, f"unknown design field {name!r}; allowed: {', '.join(FIELD_FORMS)}")
    disc = rotor.discretisation
    if match.group(1) is not None:
        k, part = int(match.group(1)), match.group(2)
        if k >= len(disc.point_masses):
            raise InputError(source, where, f"the rotor has {len(disc.point_masses)} [[masses]] stations, so "
                                            f"masses[k] needs k in [0, {len(disc.point_masses) - 1}]"
                             if disc.point_masses else "the rotor has no [[masses]] stations")
        group, unit, zero = MASS_FIELDS[part]
        spec = POINT_MASS_FIELD if part == "mass" else POINT_OFFSET_FIELD
        return DesignField(name, f"{group}[{k}]", unit, zero, group, k, spec=spec)
    field, k = match.group(3), int(match.group(4))
    if field not in FACTOR_FIELDS:
        raise InputError(source, where, f"unknown distribution field {field!r}; allowed: {', '.join(FACTOR_FIELDS)}")
    if k >= disc.n_nodes:
        raise InputError(source, where, f"the rotor's [distribution] has {disc.n_nodes} nodes, so the index must be "
                                        f"in [0, {disc.n_nodes - 1}]" if disc.n_nodes else
                         "the rotor has no [distribution] table")
    group = "mass_factors" if field == "mass_per_length" else f"{field}_factors"
    return DesignField(name, f"{group}[{k}]", "", 0.1, group, k, spec=DISTRIBUTION_FACTOR_FIELD)


VARIABLE_KEYS = {
    "lower": Field(float),
    "upper": Field(float),
}


@dataclass(frozen=True)
class DesignVariable:
    """One design variable: a blade field of some blades.

    Attributes
    ----------
    field : str
        Its name in the design file (:func:`design_field`).
    blades : tuple of int
        The blades (0-based) it sets.
    initial, lower, upper : float
        In the field's unit.
    scale : float
        Its unit in the design vector ``d`` (``value = scale * d``).
    """

    field: str
    blades: tuple
    initial: float
    lower: float
    upper: float
    scale: float
    ref: DesignField | None = None

    @property
    def name(self) -> str:
        """E.g. ``mass_per_length`` (rotor-wide) or ``mass_per_length[blade 2]``."""
        return self.field if len(self.blades) != 1 else f"{self.field}[blade {self.blades[0] + 1}]"




class DesignSpace:
    """The design vector ``d`` of a rotor and each blade's parameter vector as a function of it.

    Parameters
    ----------
    rotor : RotorData
        The rotor the design starts from (its blades are the initial design).
    variables : list of DesignVariable
    source : str
        Where the variables were declared, for messages.
    """

    def __init__(self, rotor: RotorData, variables: list[DesignVariable], source: str = "design") -> None:
        self.rotor, self.variables, self.source = rotor, list(variables), source
        seen = {}
        for k, var in enumerate(self.variables):
            for b in var.blades:
                if (var.field, b) in seen:
                    raise InputError(source, f"design.variables[{k}].blades",
                                     f"blade {b + 1}'s {var.field} is already variable {seen[(var.field, b)] + 1}")
                seen[(var.field, b)] = k

    @property
    def size(self) -> int:
        """Number of design variables."""
        return len(self.variables)

    @property
    def initial(self) -> np.ndarray:
        """The initial design vector ``d_0``."""
        return np.array([v.initial / v.scale for v in self.variables])

    def scales(self) -> np.ndarray:
        """Each variable's unit in ``d``: a change of ``d`` times it is the change of the field."""
        return np.array([v.scale for v in self.variables])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of ``d``."""
        return (np.array([v.lower / v.scale for v in self.variables]),
                np.array([v.upper / v.scale for v in self.variables]))

    def values(self, d: np.ndarray) -> dict[str, float]:
        """Each variable's value in the field's unit, by :attr:`DesignVariable.name`."""
        return {v.name: float(v.scale * x) for v, x in zip(self.variables, np.asarray(d).ravel())}

    def sensitivity(self, b: int) -> np.ndarray:
        """``S_b = dp_b/dd`` (n_p, n_d): constant, the design is affine."""
        names = parameter_names(self.rotor.discretisation)
        out = np.zeros((len(names), self.size))
        for j, var in enumerate(self.variables):
            if b in var.blades:
                out[names.index(var.ref.entry), j] = var.ref.per_unit(self.rotor) * var.scale
        return out

    def parameters(self, b: int, d):
        """Blade ``b``'s parameter vector at the design ``d`` (NumPy or CasADi)."""
        p0 = self.rotor.parameters(b).vector()
        return p0 + self.sensitivity(b) @ (d - self.initial)

    def distinct_blades(self) -> list[int]:
        """For each blade, the first blade that equals it at every design: same initial blade
        and the same variables."""
        def key(b):
            return self.rotor.blades[b], tuple(j for j, v in enumerate(self.variables) if b in v.blades)
        keys = [key(b) for b in range(self.rotor.n_blades)]
        return [keys.index(k) for k in keys]

    def blades_at(self, d: np.ndarray) -> list[BladeProperties]:
        """Every blade's properties at the design ``d``."""
        blades = list(self.rotor.blades)
        for var, x in zip(self.variables, np.asarray(d).ravel()):
            for b in var.blades:
                blades[b] = var.ref.set(blades[b], float(var.scale * x))
        return blades


def _blades(source: str, where: str, value, n_blades: int) -> tuple:
    if value == "all":
        return tuple(range(n_blades))
    if (not isinstance(value, list) or not value or any(isinstance(b, bool) or not isinstance(b, int)
                                                       or not 1 <= b <= n_blades for b in value)
            or len(set(value)) != len(value)):
        raise InputError(source, where, f"must be \"all\" or a list of distinct blade numbers in [1, {n_blades}]")
    return tuple(b - 1 for b in value)


def parse_variables(source: str, tables: list, rotor: RotorData, prefix: str = "design.variables") -> list:
    """The design variables of ``[[design.variables]]`` tables.

    A table with a list of blades gives one variable per blade; ``blades = "all"`` (the
    default) one rotor-wide variable. Bounds must hold the initial design.
    """
    out = []
    for k, table in enumerate(check_tables(source, prefix, tables)):
        where = f"{prefix}[{k}]"
        values = check_table(source, where, table, VARIABLE_KEYS, extra_ok=("field", "blades"))
        if "field" not in table:
            raise InputError(source, f"{where}.field", f"missing; allowed: {', '.join(FIELD_FORMS)}")
        ref = design_field(source, f"{where}.field", table["field"], rotor)
        blades_value = table.get("blades", "all")
        blades = _blades(source, f"{where}.blades", blades_value, rotor.n_blades)
        field, lo, hi = ref.name, values["lower"], values["upper"]
        if not lo < hi:
            raise InputError(source, f"{where}.upper", f"must be above lower = {lo:g} (got {hi:g})")
        for key, value in (("lower", lo), ("upper", hi)):  # a design the rotor file could not hold is refused
            check_value(source, f"{where}.{key}", value, dataclasses.replace(ref.spec, required=True))
        groups = [blades] if blades_value == "all" else [(b,) for b in blades]
        for group in groups:
            inits = {ref.value(rotor.blades[b]) for b in group}
            if len(inits) > 1:
                raise InputError(source, f"{where}.blades",
                                 f"the blades differ in {field} ({', '.join(f'{v:g}' for v in sorted(inits))}): "
                                 f"give one variable per blade (a list of blade numbers)")
            init = inits.pop()
            if not lo <= init <= hi:
                raise InputError(source, f"{where}.lower",
                                 f"the bounds [{lo:g}, {hi:g}] {ref.unit} exclude the initial design {init:g}")
            # Of order one in d whatever the start: a start near zero would blow the bounds up.
            scale = max(abs(init), ref.zero_scale)
            out.append(DesignVariable(field, group, init, lo, hi, scale, ref))
    if not out:
        raise InputError(source, prefix, "no design variables")
    return out


def relative_variables(rotor: RotorData, changes: dict[str, float], blades: str | list = "all") -> list:
    """Design variables of some fields, each within a relative change of its initial value,
    e.g. ``{"mass_per_length": 0.05}`` for +-5 %."""
    tables = []
    for field, change in changes.items():
        init = design_field("design", field, field, rotor).value(rotor.blades[0])
        span = abs(init) * change if init else design_field("design", field, field, rotor).zero_scale * change
        tables.append({"field": field, "blades": blades, "lower": init - span, "upper": init + span})
    return parse_variables("design", tables, rotor)


def blade_mass(rotor: RotorData, p) -> tuple:
    """Mass (kg) of a blade's flexible part and its first moment about the shaft (kg m), the
    distribution and the concentrated masses included: ``Omega^2`` times the moment is the
    centrifugal load the hub carries. ``p`` NumPy or CasADi (the result is linear in it)."""
    disc, r = rotor.discretisation, rotor.radius
    par = unpack(p, disc)
    m_ref = rotor.base_blade.mass_per_length
    # The quadrature's segments end on the distribution's nodes: exact for m and m r.
    x, w, _ = disc.quadrature()
    if disc.n_nodes:
        hats = disc.hat_functions(x)
        shares = [float(np.sum(w * hats[:, k])) for k in range(disc.n_nodes)]
        arms = [float(np.sum(w * hats[:, k] * (disc.root_offset + x))) for k in range(disc.n_nodes)]
        factor = sum(f * s for f, s in zip(par["mass_factors"], shares))
        arm = sum(f * s for f, s in zip(par["mass_factors"], arms))
    else:
        factor, arm = float(np.sum(w)), float(np.sum(w * (disc.root_offset + x)))
    mass = par["mass"] * m_ref * r * factor
    moment = par["mass"] * m_ref * r**2 * arm
    for k, station in enumerate(disc.point_masses):
        mass = mass + par["point_mass"][k] * m_ref * r
        moment = moment + par["point_mass"][k] * m_ref * r * station * r
    return mass, moment


#: The ``[design]`` table's scalar keys; ``variables`` is its array of tables.
GOAL_KEYS = {
    "objective": Field(str, "", choices=("cabin", "hub"), required=False, default="cabin"),
    "harmonic": Field(int, "", 1, 20, required=False),
    "frequency_margin": Field(float, "per rev", 0.0, 0.45, required=False, default=0.1),
    "mass_change": Field(float, "", 0.0, 1.0, required=False, default=0.05),
    "root_load_factor": Field(float, "", 1.0, 100.0, required=False, default=1.5),
}


@dataclass(frozen=True)
class DesignGoal:
    """What a design optimisation minimises and the limits it keeps.

    Attributes
    ----------
    objective : str
        ``"cabin"``: the sum of the squared amplitudes of the ``harmonic``/rev acceleration
        at the points and directions (m/s^2)^2; ``"hub"``: the sum of the squared harmonic
        hub forces (N^2) and moments over R (N^2).
    harmonic : int
        The rotor harmonic n (n Omega); default the blade count.
    points, directions : tuple of str
        Fuselage points and their directions (x, y, z) of the cabin objective.
    frequency_margin : float
        Least distance, per rev, of every rotating blade frequency (in vacuum) from an
        integer multiple of the rotor speed.
    mass_change : float
        Largest relative change of each blade's mass and of its first moment.
    root_load_factor : float
        Each root load's peak over the revolution at most this times its initial peak.
    """

    objective: str
    harmonic: int
    points: tuple = ("port", "starboard")
    directions: tuple = ("z",)
    frequency_margin: float = 0.1
    mass_change: float = 0.05
    root_load_factor: float = 1.5


def parse_goal(source: str, table: dict, n_blades: int, points: tuple) -> DesignGoal:
    """The goal of a ``[design]`` table (its ``variables`` aside)."""
    values = check_table(source, "design", table, GOAL_KEYS, extra_ok=("variables", "points", "directions"))
    pts = table.get("points", list(points))
    dirs = table.get("directions", ["z"])
    for name, value, allowed in (("points", pts, None), ("directions", dirs, ("x", "y", "z"))):
        if (not isinstance(value, list) or not value or any(not isinstance(v, str) for v in value)
                or len(set(value)) != len(value) or (allowed and any(v not in allowed for v in value))):
            what = f"distinct names from {allowed}" if allowed else "distinct point names of the fuselage"
            raise InputError(source, f"design.{name}", f"must be a non-empty list of {what}")
    return DesignGoal(values["objective"], values.get("harmonic", n_blades), tuple(pts), tuple(dirs),
                      values["frequency_margin"], values["mass_change"], values["root_load_factor"])


#: Relative change of each field of the default design space (a case without ``[design]``
#: variables): the blade's mass within the default mass change, its stiffnesses within 20 %.
DEFAULT_CHANGES = {"mass_per_length": 0.05, "flap_stiffness": 0.2, "lag_stiffness": 0.2, "torsion_stiffness": 0.2}


def load_design(case_path: str | Path, case, points: tuple) -> tuple[DesignSpace, DesignGoal]:
    """The design space and goal of a case file's ``[design]`` table (defaults without one)."""
    source = str(case_path)
    table = load_toml(case_path).get("design", {})
    if not isinstance(table, dict):
        raise InputError(source, "design", "must be a table")
    goal = parse_goal(source, table, case.rotor.n_blades, points)
    if "variables" in table:
        variables = parse_variables(source, table["variables"], case.rotor)
    else:
        changes = dict(DEFAULT_CHANGES, mass_per_length=goal.mass_change)
        variables = relative_variables(case.rotor, changes)
    return DesignSpace(case.rotor, variables, source), goal


def _blade_table(blade: BladeProperties) -> dict:
    """A rotor file's ``[blade]`` (or override) fields of a resolved blade: stiffnesses in
    N m^2, not frequencies; the tab's moment coefficient."""
    out = {"chord": blade.chord, "mass_per_length": blade.mass_per_length, "flap_stiffness": blade.flap_stiffness,
           "lag_stiffness": blade.lag_stiffness, "torsion_stiffness": blade.torsion_stiffness, "km": blade.km,
           "km1": blade.km1, "lift_slope": blade.lift_slope, "cd0": blade.cd0,
           "structural_coupling": blade.structural_coupling, "tab_cm0": blade.tab_cm0}
    if blade.pitch_offset:
        out["pitch_offset_deg"] = math.degrees(blade.pitch_offset)
    return out


def _factors(blade: BladeProperties) -> dict:
    return {f: list(getattr(blade, "mass_factors" if f == "mass_per_length" else f"{f}_factors"))
            for f in FACTOR_FIELDS}


def _override_table(blade: BladeProperties, index: int, disc) -> dict:
    """An ``[[overrides]]`` entry that sets every property of ``blade``."""
    out = {"blade": index + 1, **_blade_table(blade)}
    if disc.point_masses:
        out["masses"], out["mass_offsets"] = list(blade.point_mass), list(blade.point_offset)
    if disc.n_nodes:
        out["distribution"] = _factors(blade)
    return out


def designed_files(case_path: str | Path, space: DesignSpace, d: np.ndarray, header: str,
                   fuselage: str | Path | None = None, controls_deg: dict | None = None) -> dict[str, str]:
    """The TOML texts of the design ``d``: a rotor file and a case file that names it.

    ``header`` heads both files (e.g. which command wrote them and whether it converged);
    ``fuselage`` is the airframe the case names (default the original case's), as an
    absolute path so that the files can be moved; ``controls_deg`` (theta0, theta1c,
    theta1s) the controls the design was trimmed to, written as the case's controls.

    The rotor file holds the case's blades at ``d`` (the ``[blade]`` table's blade with the
    rotor-wide variables, every blade that differs from it as an ``[[overrides]]`` entry
    with all its properties), so the case file keeps only the
    flight, controls, inflow, trim, gust and solver tables of the original case (its own
    blade overrides are in the rotor now). The rotor's ``[reference]`` checks are dropped:
    a new design need not have the old Lock number.
    """
    case_path = Path(case_path)
    raw_case = load_toml(case_path)
    rotor_path = case_path.parent / raw_case["rotor"]
    raw_rotor = load_toml(rotor_path)
    rotor = space.rotor
    blades = space.blades_at(d)
    base = rotor.base_blade
    for var, x in zip(space.variables, np.asarray(d).ravel()):
        if len(var.blades) == rotor.n_blades:
            base = var.ref.set(base, float(var.scale * x))
    raw_rotor = {k: v for k, v in raw_rotor.items() if k not in ("reference", "overrides")}
    disc = rotor.discretisation
    structure = {k: raw_rotor["blade"][k] for k in ("tab_start", "tab_end") if k in raw_rotor["blade"]}
    if base.pitch_offset:  # [blade] has no pitch offset: every blade gets its own override
        base = dataclasses.replace(base, pitch_offset=0.0)
    raw_rotor["blade"] = {**{k: v for k, v in _blade_table(base).items() if k != "pitch_offset_deg"}, **structure}
    if disc.point_masses:
        raw_rotor["masses"] = [{"station": r, "mass": m, "offset": o}
                               for r, m, o in zip(disc.point_masses, base.point_mass, base.point_offset)]
    if disc.n_nodes:
        raw_rotor["distribution"] = {"stations": list(disc.distribution_stations), **_factors(base)}
    overrides = [_override_table(blades[b], b, disc) for b in range(rotor.n_blades) if blades[b] != base]
    if overrides:
        raw_rotor["overrides"] = overrides
    rotor_text = toml_text(raw_rotor, header)
    written = parse_rotor(tomllib.loads(rotor_text), "rotor.toml")
    if list(written.blades) != list(blades):
        raise RuntimeError("the rotor file written for the design does not reproduce its blades")
    new_case = {k: v for k, v in raw_case.items() if k not in ("overrides", "design")}
    new_case["rotor"] = "rotor.toml"
    if controls_deg is not None:
        new_case["controls"] = {f"{k}_deg": float(v) for k, v in controls_deg.items()}
    fuselage = fuselage if fuselage is not None else (case_path.parent / raw_case["fuselage"]
                                                      if "fuselage" in raw_case else None)
    if fuselage is not None:
        new_case["fuselage"] = os.path.abspath(fuselage)
    return {"rotor.toml": rotor_text, "case.toml": toml_text(new_case, header)}


