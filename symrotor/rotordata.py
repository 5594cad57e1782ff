"""Rotor input files: schema, validation, per-blade overrides and nondimensional parameters.

A rotor file is TOML with the tables ``[rotor]``, ``[blade]``, ``[air]``, ``[model]``, an
optional ``[reference]`` (published values the data must reproduce) and optional
``[[overrides]]`` (per-blade changes for dissimilar rotors). The keys and their units are
documented in ``docs/data.md``; every value is checked and a bad one raises
:class:`symrotor.errors.InputError` naming the file, the field and the allowed range.

Stiffness of each field is given either as the first non-rotating clamped-free frequency
(per rev of ``rotor.omega``) or directly (``flap_stiffness`` etc. in N m^2); exactly one
of the two. Frequencies are turned into stiffness with the mass of the blade they belong
to: a mass override keeps the base blade's stiffness unless a frequency is also given.

Beyond the uniform blade, a file may place a trim tab (``blade.tab_start``, ``tab_end``
with its ``tab_cm0``), concentrated masses (``[[masses]]``) and piecewise-linear spanwise
distributions of mass and stiffness (``[distribution]``, factors of the ``[blade]``
values). Where they are is structure, the same for every blade (part of the
discretisation); their values are blade parameters, overridable per blade.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import astuple, dataclass, fields, replace
from pathlib import Path

import numpy as np

from .discretisation import ORDERINGS, BladeDiscretisation
from .errors import InputError
from .parameters import BladeFeatures, BladeParameters
from .shapes import clamped_free_root, torsion_root
from .validation import Field, check_list, check_table, check_tables, check_value, load_toml

# Every number is bounded on both sides, so that no overflow, underflow to zero or NaN can
# reach a solver: the bounds are far outside any helicopter rotor, well inside what double
# precision holds in the nondimensional parameters (e.g. stiffness over m Omega^2 R^4).
ROTOR_FIELDS = {
    "n_blades": Field(int, "", 1, 12),
    "radius": Field(float, "m", 0.1, 100.0),
    "omega": Field(float, "rad/s", 0.1, 1000.0),
    "root_offset": Field(float, "m", 0.0, 50.0),
    "precone_deg": Field(float, "deg", -15.0, 15.0),
}

#: Physical blade properties (SI, or over R where named so).
BLADE_FIELDS = {
    "chord": Field(float, "m", 1e-3, 10.0),
    "mass_per_length": Field(float, "kg/m", 1e-3, 1e4),
    "km": Field(float, "(k_m/R)", 1e-3, 0.5),
    "km1": Field(float, "(k_m1/R)", 0.0, 0.5),
    "lift_slope": Field(float, "1/rad", 0.0, 8.0, low_open=True),
    "cd0": Field(float, "", 0.0, 0.5),
    "structural_coupling": Field(float, "", 0.0, 1.0),
    "flap_stiffness": Field(float, "N m^2", 0.0, 1e12, low_open=True, required=False),
    "lag_stiffness": Field(float, "N m^2", 0.0, 1e12, low_open=True, required=False),
    "torsion_stiffness": Field(float, "N m^2", 0.0, 1e12, low_open=True, required=False),
    "tab_cm0": Field(float, "", -0.2, 0.2, required=False, default=0.0),
}

#: Where the trim tab is, r/R (structure: in ``[blade]`` only, not overridable).
TAB_FIELDS = {"tab_start": Field(float, "(r/R)", 0.0, 1.0, required=False, default=0.0),
              "tab_end": Field(float, "(r/R)", 0.0, 1.0, required=False, default=1.0)}

#: A concentrated mass, ``[[masses]]``: station (structure), mass and chordwise offset.
MASS_FIELDS = {"station": Field(float, "(r/R)", 0.0, 1.0, low_open=True),
               "mass": Field(float, "kg", 0.0, 1e4),
               "offset": Field(float, "m", -10.0, 10.0, required=False, default=0.0)}
POINT_MASS_FIELD, POINT_OFFSET_FIELD = MASS_FIELDS["mass"], MASS_FIELDS["offset"]

#: The spanwise distributions, ``[distribution]``: nodes r/R and a factor per node and property.
DISTRIBUTION_STATION_FIELD = Field(float, "(r/R)", 0.0, 1.0)
DISTRIBUTION_FACTOR_FIELD = Field(float, "", 0.0, 100.0, low_open=True)
DISTRIBUTED_KEYS = ("mass_per_length", "flap_stiffness", "lag_stiffness", "torsion_stiffness")

#: Alternative stiffness inputs: first non-rotating frequency per rev, by stiffness key.
FREQUENCY_KEYS = {
    "flap_stiffness": "flap_frequency_nonrotating",
    "lag_stiffness": "lag_frequency_nonrotating",
    "torsion_stiffness": "torsion_frequency_nonrotating",
}
FREQUENCY_FIELDS = {k: Field(float, "per rev", 0.0, 100.0, low_open=True, required=False)
                    for k in FREQUENCY_KEYS.values()}

AIR_FIELDS = {"density": Field(float, "kg/m^3", 0.0, 3.0, low_open=True)}

#: Aerodynamic modelling switches (numerical options with documented defaults).
AERO_FIELDS = {"noncirculatory": Field(bool, required=False, default=True)}

MODEL_FIELDS = {
    "flap_modes": Field(int, "", 0, 10),
    "lag_modes": Field(int, "", 0, 10),
    "torsion_modes": Field(int, "", 0, 10),
    "ordering": Field(str, "", choices=ORDERINGS, required=False, default="second_order"),
    "n_gauss": Field(int, "", 6, 64, required=False, default=16),
}

REFERENCE_FIELDS = {
    "lock_number": Field(float, "", 0.0, 1000.0, low_open=True, required=False),
    "solidity": Field(float, "", 0.0, 1.0, low_open=True, required=False),
}

#: Factors of ``[[overrides]] scale``, and a blade's pitch offset.
SCALE_FIELD = Field(float, "", 0.0, 100.0, low_open=True, required=False)
PITCH_OFFSET_FIELD = Field(float, "deg", -10.0, 10.0)

#: Relative mismatch allowed between ``[reference]`` values and those the data imply.
REFERENCE_TOLERANCE = 0.005


@dataclass(frozen=True)
class BladeProperties(BladeFeatures):
    """Physical properties of one blade, SI (``km``, ``km1`` over R).

    Attributes
    ----------
    chord : float
        m.
    mass_per_length : float
        kg/m.
    flap_stiffness, lag_stiffness, torsion_stiffness : float
        EI_flap, EI_lag, GJ in N m^2.
    km, km1 : float
        Polar mass radius of gyration and the one about the chord line, over R.
    lift_slope : float
        1/rad.
    cd0 : float
        Profile-drag coefficient.
    structural_coupling : float
        Hodges-Ormiston's R, 0..1.
    pitch_offset : float
        rad, added to the swash-plate pitch.
    tab_cm0 : float
        Section pitching-moment coefficient on the trim tab (quarter chord, nose up).
    point_mass, point_offset : tuple of float
        Concentrated masses (kg) and their chordwise offsets (m, towards the leading edge),
        one per ``[[masses]]`` station.
    mass_factors, flap_stiffness_factors, lag_stiffness_factors, torsion_stiffness_factors : tuple of float
        Nodal factors of the spanwise distributions of ``mass_per_length`` and the
        stiffnesses (empty without ``[distribution]``).
    """

    chord: float
    mass_per_length: float
    flap_stiffness: float
    lag_stiffness: float
    torsion_stiffness: float
    km: float
    km1: float
    lift_slope: float
    cd0: float
    structural_coupling: float
    pitch_offset: float = 0.0
    tab_cm0: float = 0.0


@dataclass(frozen=True)
class RotorData:
    """A validated rotor: geometry, blades (after overrides), air and discretisation.

    Attributes
    ----------
    source : str
        File it came from.
    n_blades : int
    radius : float
        m.
    omega : float
        Reference rotor speed, rad/s.
    root_offset : float
        m.
    precone : float
        rad.
    air_density : float
        kg/m^3.
    blades : tuple of BladeProperties
        One per blade, blade 1 first.
    base_blade : BladeProperties
        The ``[blade]`` table's blade (the reference for nondimensional mass).
    discretisation : BladeDiscretisation
    noncirculatory : bool
        Whether the apparent-mass airloads are included.
    """

    source: str
    n_blades: int
    radius: float
    omega: float
    root_offset: float
    precone: float
    air_density: float
    blades: tuple
    base_blade: BladeProperties
    discretisation: BladeDiscretisation
    noncirculatory: bool = True

    @property
    def length(self) -> float:
        """Flexible length ``R - e`` of a blade, m."""
        return self.radius - self.root_offset

    @property
    def solidity(self) -> float:
        """Rotor solidity ``N c / (pi R)`` of the base blade."""
        return self.n_blades * self.base_blade.chord / (math.pi * self.radius)

    def flap_inertia(self, blade: BladeProperties | None = None) -> float:
        """Flap inertia about the shaft axis ``I_b = int_e^R m r^2 dr + sum M_k r_k^2``, kg m^2,
        with the mass distribution and the concentrated masses (the base blade by default)."""
        b = blade or self.base_blade
        r, e = self.radius, self.root_offset
        if not b.mass_factors:
            distributed = b.mass_per_length * (r**3 - e**3) / 3.0
        else:
            # The quadrature's segments end on the distribution's nodes: exact for m r^2.
            disc = self.discretisation
            x, w, _ = disc.quadrature()
            factor = disc.hat_functions(x) @ np.asarray(b.mass_factors)
            distributed = b.mass_per_length * r**3 * float(np.sum(w * factor * (disc.root_offset + x) ** 2))
        points = sum(m * (station * r) ** 2 for m, station in zip(b.point_mass, self.discretisation.point_masses))
        return distributed + points

    def lock_number(self, blade: BladeProperties | None = None) -> float:
        """Lock number ``rho a c R^4 / I_b`` with ``I_b`` the flap inertia about the shaft
        (:meth:`flap_inertia`)."""
        b = blade or self.base_blade
        return self.air_density * b.lift_slope * b.chord * self.radius**4 / self.flap_inertia(b)

    def fingerprint(self) -> str:
        """A hash of everything that defines the rotor's equations (not the file it came from):
        what a saved state is checked against."""
        data = (self.n_blades, self.radius, self.omega, self.root_offset, self.precone, self.air_density,
                tuple(astuple(b) for b in self.blades), astuple(self.discretisation), self.noncirculatory)
        return hashlib.sha256(repr(data).encode()).hexdigest()[:16]

    def distinct_blades(self) -> list[int]:
        """For each blade (0-based), the first blade equal to it: identical blades share a solution."""
        return [next(j for j in range(i + 1) if self.blades[j] == b) for i, b in enumerate(self.blades)]

    def parameters(self, index: int, omega: float | None = None) -> BladeParameters:
        """Nondimensional parameter set of blade ``index`` (0-based).

        Parameters
        ----------
        index : int
            Blade number, 0-based.
        omega : float, optional
            Rotor speed, rad/s; default the reference ``rotor.omega``. Scaling always uses
            the reference speed, so this only sets the parameter ``omega``.
        """
        b = self.blades[index]
        m_ref = self.base_blade.mass_per_length
        stiff = m_ref * self.omega**2 * self.radius**4
        km_sq = b.km**2
        return BladeParameters(
            mass=b.mass_per_length / m_ref,
            flap_stiffness=b.flap_stiffness / stiff,
            lag_stiffness=b.lag_stiffness / stiff,
            torsion_stiffness=b.torsion_stiffness / stiff,
            km1_sq=b.km1**2,
            km2_sq=km_sq - b.km1**2,
            structural_coupling=b.structural_coupling,
            precone=self.precone,
            omega=(self.omega if omega is None else omega) / self.omega,
            pitch_offset=b.pitch_offset,
            chord=b.chord / self.radius,
            lift_slope=b.lift_slope,
            cd0=b.cd0,
            air_density=self.air_density * self.radius**2 / m_ref,
            noncirculatory=1.0 if self.noncirculatory else 0.0,
            cm0=b.tab_cm0,
            point_mass=tuple(mass / (m_ref * self.radius) for mass in b.point_mass),
            point_offset=tuple(offset / self.radius for offset in b.point_offset),
            mass_factors=b.mass_factors,
            flap_stiffness_factors=b.flap_stiffness_factors,
            lag_stiffness_factors=b.lag_stiffness_factors,
            torsion_stiffness_factors=b.torsion_stiffness_factors,
        )

    def force_scale(self) -> float:
        """Newtons per unit of nondimensional force, ``m_ref Omega^2 R^2``."""
        return self.base_blade.mass_per_length * self.omega**2 * self.radius**2

    def thrust_reference(self) -> float:
        """Newtons per unit thrust coefficient, ``rho pi R^2 (Omega R)^2``."""
        return self.air_density * math.pi * self.radius**2 * (self.omega * self.radius) ** 2

    def thrust_coefficient(self, thrust):
        """``C_T = T / (rho pi R^2 (Omega R)^2)`` of a thrust ``T`` in N (a float or a CasADi expression)."""
        return thrust / self.thrust_reference()

    def moment_scale(self) -> float:
        """Newton metres per unit of nondimensional moment, ``m_ref Omega^2 R^3``."""
        return self.force_scale() * self.radius

    def nonrotating_frequencies(self, index: int = 0) -> dict[str, float]:
        """First clamped-free frequency of each field of blade ``index``, per rev, of its uniform
        values (the ``[blade]`` table's, after overrides: without distributions or masses)."""
        b = self.blades[index]
        m, length = b.mass_per_length, self.length
        beta1 = clamped_free_root(1)
        polar = m * (b.km * self.radius) ** 2
        return {
            "flap": beta1**2 * math.sqrt(b.flap_stiffness / (m * length**4)) / self.omega,
            "lag": beta1**2 * math.sqrt(b.lag_stiffness / (m * length**4)) / self.omega,
            "torsion": torsion_root(1) * math.sqrt(b.torsion_stiffness / polar) / length / self.omega,
        }


def _stiffness_from_frequency(key: str, freq: float, m: float, km: float, omega: float,
                              radius: float, length: float) -> float:
    """Stiffness (N m^2) whose first clamped-free frequency is ``freq`` per rev."""
    w = freq * omega
    if key == "torsion_stiffness":
        return m * (km * radius) ** 2 * (w * length / torsion_root(1)) ** 2
    return m * length**4 * (w / clamped_free_root(1) ** 2) ** 2


def _resolve_stiffness(source: str, prefix: str, props: dict, table: dict, rotor: dict) -> dict:
    """Fill each stiffness of ``props`` from its frequency key in ``table``, or keep it.

    The frequency is converted with the mass and ``km`` already in ``props``.
    """
    for key, fkey in FREQUENCY_KEYS.items():
        both = key in table and fkey in table
        if both:
            raise InputError(source, f"{prefix}.{fkey}", f"give either {fkey} or {key}, not both")
        if fkey in table:
            freq = check_value(source, f"{prefix}.{fkey}", table[fkey], FREQUENCY_FIELDS[fkey])
            props[key] = _stiffness_from_frequency(
                key, freq, props["mass_per_length"], props["km"], rotor["omega"],
                rotor["radius"], rotor["radius"] - rotor["root_offset"],
            )
        elif key not in props:
            raise InputError(source, f"{prefix}.{fkey}", f"missing: give {fkey} (per rev) or {key} (N m^2)")
    return props


def _check_blade(source: str, prefix: str, b: BladeProperties, radius: float) -> None:
    """Cross-field checks of a resolved blade."""
    if b.km1 > b.km:
        raise InputError(source, f"{prefix}.km1", f"must be <= km = {b.km:g} (got {b.km1:g})")
    if b.chord >= radius:
        raise InputError(source, f"{prefix}.chord", f"must be < rotor.radius = {radius:g} m")
    for f in fields(b):
        spec = BLADE_FIELDS.get(f.name)
        if spec is not None:
            check_value(source, f"{prefix}.{f.name}", getattr(b, f.name), replace(spec, required=True))


def _base_blade(source: str, table: dict, rotor: dict, features: dict) -> BladeProperties:
    """The ``[blade]`` table's blade, with the file's concentrated masses and distributions."""
    values = check_table(source, "blade", table, BLADE_FIELDS, extra_ok=tuple(FREQUENCY_FIELDS) + tuple(TAB_FIELDS))
    values = _resolve_stiffness(source, "blade", values, table, rotor)
    blade = BladeProperties(**values, **features)
    _check_blade(source, "blade", blade, rotor["radius"])
    return blade


def _tab_span(source: str, table: dict) -> tuple[float, float]:
    """``(tab_start, tab_end)`` of ``[blade]``, r/R."""
    tab = check_table(source, "blade", {k: v for k, v in table.items() if k in TAB_FIELDS}, TAB_FIELDS)
    if tab["tab_start"] >= tab["tab_end"]:
        raise InputError(source, "blade.tab_end", f"must be > blade.tab_start = {tab['tab_start']:g} (r/R)")
    return tab["tab_start"], tab["tab_end"]


def _masses(source: str, tables: list, root: float) -> tuple[tuple, dict]:
    """Stations (r/R) and the base blade's masses and offsets of the ``[[masses]]`` tables."""
    stations, masses, offsets = [], [], []
    for k, table in enumerate(tables):
        values = check_table(source, f"masses[{k}]", table, MASS_FIELDS)
        if values["station"] <= root:
            raise InputError(source, f"masses[{k}].station",
                             f"must be in ({root:g}, 1] (r/R, outboard of the clamp; got {values['station']:g})")
        stations.append(values["station"])
        masses.append(values["mass"])
        offsets.append(values["offset"])
    return tuple(stations), {"point_mass": tuple(masses), "point_offset": tuple(offsets)}


def _distribution_factors(source: str, prefix: str, table: dict, n_nodes: int, base: dict | None) -> dict:
    """The factor lists of a ``[distribution]`` table, by BladeProperties field; a property
    not given keeps ``base``'s factors (all 1 in the file's own table)."""
    out = {}
    for key in DISTRIBUTED_KEYS:
        name = f"{key.removesuffix('_per_length')}_factors"
        if key in table:
            out[name] = tuple(check_list(source, f"{prefix}.{key}", table[key], DISTRIBUTION_FACTOR_FIELD,
                                         length=n_nodes))
        else:
            out[name] = base[name] if base is not None else (1.0,) * n_nodes
    return out


def _distribution(source: str, table: dict, root: float) -> tuple[tuple, dict]:
    """Nodes (r/R) and the base blade's factors of the ``[distribution]`` table."""
    check_table(source, "distribution", table, {}, extra_ok=("stations",) + DISTRIBUTED_KEYS)
    nodes = check_list(source, "distribution.stations", table.get("stations"), DISTRIBUTION_STATION_FIELD,
                       min_length=2)
    if nodes[0] < root or any(b <= a for a, b in zip(nodes, nodes[1:])):
        raise InputError(source, "distribution.stations",
                         f"must increase strictly, from at least rotor.root_offset / radius = {root:g} (r/R)")
    return tuple(nodes), _distribution_factors(source, "distribution", table, len(nodes), None)


OVERRIDE_KEYS = ("blade", "scale", "pitch_offset_deg", "masses", "mass_offsets", "distribution")


def _override(source: str, k: int, table: dict, base: BladeProperties, rotor: dict) -> tuple[int, BladeProperties]:
    """Apply one ``[[overrides]]`` table to the base blade; return (0-based index, blade)."""
    prefix = f"overrides[{k}]"
    physical = {n: replace(s, required=False, default=None) for n, s in BLADE_FIELDS.items()}
    for key in TAB_FIELDS:
        if key in table:
            raise InputError(source, f"{prefix}.{key}", "where the tab is is the same for every blade: set it in [blade]")
    values = check_table(source, prefix, table, physical, extra_ok=OVERRIDE_KEYS + tuple(FREQUENCY_FIELDS))
    if "blade" not in table:
        raise InputError(source, f"{prefix}.blade", f"missing (the blade number, 1..{rotor['n_blades']})")
    index = check_value(source, f"{prefix}.blade", table["blade"], Field(int, "", 1, rotor["n_blades"]))
    props = {f.name: getattr(base, f.name) for f in fields(base)}
    props.update(values)
    props.update(_override_features(source, prefix, table, base))
    for key, fkey in FREQUENCY_KEYS.items():
        if fkey in table:
            props.pop(key)
    props = _resolve_stiffness(source, prefix, props, table, rotor)
    if "pitch_offset_deg" in table:
        deg = check_value(source, f"{prefix}.pitch_offset_deg", table["pitch_offset_deg"], PITCH_OFFSET_FIELD)
        props["pitch_offset"] = math.radians(deg)
    scales = table.get("scale", {})
    scale_specs = dict.fromkeys(BLADE_FIELDS, SCALE_FIELD)
    scales = check_table(source, f"{prefix}.scale", scales, scale_specs)
    for key, factor in scales.items():
        props[key] *= factor
    blade = BladeProperties(**props)
    _check_blade(source, prefix, blade, rotor["radius"])
    return index - 1, blade


def _override_features(source: str, prefix: str, table: dict, base: BladeProperties) -> dict:
    """A blade's own concentrated masses, offsets and distribution factors from an override;
    where they are stays the file's."""
    out = {}
    n_points = len(base.point_mass)
    for key, name, spec in (("masses", "point_mass", POINT_MASS_FIELD),
                            ("mass_offsets", "point_offset", POINT_OFFSET_FIELD)):
        if key in table:
            if not n_points:
                raise InputError(source, f"{prefix}.{key}", "the rotor file has no [[masses]] stations")
            out[name] = tuple(check_list(source, f"{prefix}.{key}", table[key], spec, length=n_points))
    if "distribution" in table:
        dist = table["distribution"]
        n_nodes = len(base.mass_factors)
        if not n_nodes:
            raise InputError(source, f"{prefix}.distribution", "the rotor file has no [distribution] stations")
        check_table(source, f"{prefix}.distribution", dist, {}, extra_ok=DISTRIBUTED_KEYS)
        current = {f.name: getattr(base, f.name) for f in fields(base)}
        out.update(_distribution_factors(source, f"{prefix}.distribution", dist, n_nodes, current))
    return out


def _check_reference(source: str, ref: dict, data: RotorData) -> None:
    implied = {"lock_number": data.lock_number(), "solidity": data.solidity}
    for key, value in ref.items():
        if abs(implied[key] - value) > REFERENCE_TOLERANCE * abs(value):
            raise InputError(
                source, f"reference.{key}",
                f"the data imply {implied[key]:.5g}, not {value:g} (tolerance {REFERENCE_TOLERANCE:.1%})",
            )


TOP_LEVEL = ("rotor", "blade", "air", "model", "aero", "reference", "overrides", "masses", "distribution")


def parse_rotor(raw: dict, source: str, extra_overrides: list | None = None,
                extra_source: str | None = None) -> RotorData:
    """Validate a parsed rotor file into RotorData.

    Parameters
    ----------
    raw : dict
        The parsed TOML.
    source : str
        Its file name, for messages.
    extra_overrides : list, optional
        Further ``[[overrides]]`` tables (e.g. from a flight case), applied after the
        file's own; a blade may still be overridden only once.
    extra_source : str, optional
        File the extra overrides came from, for messages.
    """
    for key in raw:
        if key not in TOP_LEVEL:
            raise InputError(source, key, "unknown table; allowed: " + ", ".join(TOP_LEVEL))
    for key in TOP_LEVEL[:4]:
        if key not in raw:
            raise InputError(source, key, "missing table")
    rotor = check_table(source, "rotor", raw["rotor"], ROTOR_FIELDS)
    if rotor["root_offset"] >= 0.5 * rotor["radius"]:
        raise InputError(source, "rotor.root_offset", f"must be in [0, {0.5 * rotor['radius']:g}) m (half the radius)")
    root = rotor["root_offset"] / rotor["radius"]
    if not isinstance(raw["blade"], dict):
        raise InputError(source, "blade", "must be a table")
    tab_span = _tab_span(source, raw["blade"])
    mass_stations, point_values = _masses(source, check_tables(source, "masses", raw.get("masses", [])), root)
    nodes, factors = _distribution(source, raw["distribution"], root) if "distribution" in raw else ((), {})
    base = _base_blade(source, raw["blade"], rotor, {**point_values, **factors})
    air = check_table(source, "air", raw["air"], AIR_FIELDS)
    model = check_table(source, "model", raw["model"], MODEL_FIELDS)
    if model["flap_modes"] + model["lag_modes"] + model["torsion_modes"] == 0:
        raise InputError(source, "model.flap_modes", "at least one mode in all is needed")
    blades = [base] * rotor["n_blades"]
    overrides = check_tables(source, "overrides", raw.get("overrides", []))
    seen = set()
    tagged = [(source, k, t) for k, t in enumerate(overrides)]
    tagged += [(extra_source or source, k, t) for k, t in enumerate(extra_overrides or [])]
    for src, k, table in tagged:
        index, blade = _override(src, k, table, base, rotor)
        if index in seen:
            raise InputError(src, f"overrides[{k}].blade", f"blade {index + 1} is overridden twice")
        seen.add(index)
        blades[index] = blade
    disc = BladeDiscretisation(
        flap_modes=model["flap_modes"], lag_modes=model["lag_modes"],
        torsion_modes=model["torsion_modes"], root_offset=rotor["root_offset"] / rotor["radius"],
        ordering=model["ordering"], n_gauss=model["n_gauss"], tab_span=tab_span,
        point_masses=mass_stations, distribution_stations=nodes,
    )
    aero = check_table(source, "aero", raw.get("aero", {}), AERO_FIELDS)
    data = RotorData(
        source=source, n_blades=rotor["n_blades"], radius=rotor["radius"], omega=rotor["omega"],
        root_offset=rotor["root_offset"], precone=math.radians(rotor["precone_deg"]),
        air_density=air["density"], blades=tuple(blades), base_blade=base, discretisation=disc,
        noncirculatory=aero["noncirculatory"],
    )
    _check_reference(source, check_table(source, "reference", raw.get("reference", {}), REFERENCE_FIELDS), data)
    return data


def load_rotor(path: str | Path) -> RotorData:
    """Load and validate a rotor file.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    RotorData

    Raises
    ------
    InputError
        Naming the file, the field and the allowed range of the first bad value.
    """
    return parse_rotor(load_toml(path), str(path))
