"""What a blade model is to the solvers: a registry of named CasADi Functions.

Every form of the blade equations (the exact Hodges-Ormiston model of :mod:`symrotor.blade`,
or another form of the same equations) is a subclass of :class:`BladeFunctions`. It
provides each Function of :data:`BLADE_FUNCTIONS` with exactly the inputs and outputs
stated there, built on first use, together with its discretisation ``disc`` and
``tip_deflection``. The solvers (periodic response, trim, march, stability, modes) call only
these; :func:`symrotor.models.build_blade_model` is the one factory they use.

Inputs, all nondimensional (:mod:`symrotor.conventions`), time derivatives per
``tau = Omega_ref t``:

``q, qd, qdd`` (n)
    Generalised coordinates ``[flap, lag, torsion]`` and their rates.
``pitch`` (3)
    ``[theta, dtheta/dtau, d2theta/dtau2]``: swash-plate pitch of this blade, rad, nose up
    (the blade's ``pitch_offset`` parameter is added inside).
``psi`` (1)
    Azimuth of the blade, rad (0 over the tail).
``flight`` (6)
    Air velocity at the hub in the hub frame H over ``Omega_ref R`` and its rate,
    ``[Vx, Vy, Vz, dVx/dtau, dVy/dtau, dVz/dtau]`` (:func:`symrotor.gust.steady_flight`
    in steady flight; gusts add to it).
``p``
    Blade parameters (:mod:`symrotor.parameters`).

To add a form: subclass :class:`BladeFunctions`, implement :meth:`BladeFunctions.build` for
every key, and let :func:`symrotor.models.build_blade_model` choose the class.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .codegen import cache_dir, cache_key, compiled_functions, is_cached, shared_subexpressions
from .discretisation import BladeDiscretisation

#: The inputs of the residual and of everything evaluated along a motion.
FULL_INPUTS = ("q", "qd", "qdd", "pitch", "psi", "flight", "p")


@dataclass(frozen=True)
class FunctionSpec:
    """One named Function of a blade model.

    Attributes
    ----------
    name : str
        The CasADi name of the Function.
    inputs, outputs : tuple of str
        Names in order (inputs from the module docstring).
    meaning : str
        What the outputs are, with their frames and scales.
    """

    name: str
    inputs: tuple
    outputs: tuple
    meaning: str


#: Every Function a blade model provides, by attribute name.
BLADE_FUNCTIONS: dict[str, FunctionSpec] = {
    "residual": FunctionSpec("blade_residual", FULL_INPUTS, ("R",),
                             "the residual of the equations of motion, zero on a solution (generalised force "
                             "over m_ref Omega_ref^2 R^3)"),
    "jacobians": FunctionSpec("blade_residual_jac", FULL_INPUTS, ("R", "dR_dq", "dR_dqd", "dR_dqdd"),
                              "the residual and its exact Jacobians"),
    "residual_mass": FunctionSpec("blade_residual_mass", FULL_INPUTS, ("R", "dR_dqdd"),
                                  "the residual and its mass matrix; R is linear in qdd, so an explicit "
                                  "acceleration is qdd_0 - dR_dqdd^-1 R(q, qd, qdd_0)"),
    "sensitivities": FunctionSpec("blade_residual_sens", FULL_INPUTS,
                                  ("R", "dR_dq", "dR_dqd", "dR_dqdd", "dR_dpitch", "dR_dflight"),
                                  "the Jacobians a trim needs: also with respect to the pitch and the air velocity"),
    "parameter_sensitivity": FunctionSpec("blade_residual_param", FULL_INPUTS, ("R", "dR_dp"),
                                          "the residual and its Jacobian with respect to the blade parameters p: "
                                          "what a design optimisation or an influence coefficient needs"),
    "mass": FunctionSpec("blade_mass", ("q", "pitch", "p"), ("M",),
                         "dR/dqdd of the structure in vacuum"),
    "energy": FunctionSpec("blade_energy", ("q", "qd", "pitch", "p"), ("h",),
                           "the Jacobi integral qd.dL/dqd - L, conserved at constant pitch without air: the "
                           "energy of the blade in the rotating frame"),
    "section_flow": FunctionSpec("blade_section_flow", ("q", "qd", "pitch", "psi", "flight", "p"), ("x", "U_T", "U_P"),
                                 "at the span stations: x from the clamp over R, and the relative air velocity "
                                 "along (U_T) and normal to (U_P) the deformed, pitched chord over Omega_ref R, "
                                 "so the angle of attack is atan2(-U_P, U_T)"),
    "root_loads": FunctionSpec("blade_root_loads", FULL_INPUTS, ("F", "M"),
                               "force and moment the blade exerts on the hub at its clamp by force summation, "
                               "rotating frame (x radial, y lead, z up; moment about the clamp), F over "
                               "m_ref Omega_ref^2 R^2, M over m_ref Omega_ref^2 R^3"),
    "root_loads_modal": FunctionSpec("blade_root_loads_modal", ("q", "pitch", "p"), ("M", "S"),
                                     "elastic root moment from the curvatures at the clamp and the transverse "
                                     "shear b1 x dM/dx it implies (S[0] is zero: an inextensible blade has no "
                                     "elastic tension), rotating frame, scaled as root_loads"),
}


class _Registered:
    """A blade model's Function of :data:`BLADE_FUNCTIONS` under the attribute's name, built on first use."""

    def __set_name__(self, owner, name: str) -> None:
        self.key = name
        spec = BLADE_FUNCTIONS[name]
        self.__doc__ = f"``{spec.name}({', '.join(spec.inputs)}) -> ({', '.join(spec.outputs)})``: {spec.meaning}."

    def __get__(self, model, owner=None):
        return self if model is None else model.function(self.key)


class BladeFunctions:
    """Base of every blade model: the registry's Functions, built lazily and checked.

    Parameters
    ----------
    disc : BladeDiscretisation
        Mode counts, quadrature, root offset and ordering.
    """

    residual = _Registered()
    jacobians = _Registered()
    residual_mass = _Registered()
    sensitivities = _Registered()
    parameter_sensitivity = _Registered()
    mass = _Registered()
    energy = _Registered()
    section_flow = _Registered()
    root_loads = _Registered()
    root_loads_modal = _Registered()

    def __init__(self, disc: BladeDiscretisation) -> None:
        self.disc = disc
        self._functions: dict[str, ca.Function] = {}
        self._fast: dict[tuple, ca.Function] = {}

    def build(self, key: str) -> ca.Function:
        """Build the Function ``key`` of :data:`BLADE_FUNCTIONS` (subclasses implement this)."""
        raise NotImplementedError(f"{type(self).__name__} does not build '{key}'")

    def function(self, key: str) -> ca.Function:
        """The Function ``key`` of :data:`BLADE_FUNCTIONS`, built once and checked against its spec.

        Raises
        ------
        KeyError
            For a name that is not in the registry.
        TypeError
            If the built Function's name, inputs or outputs are not those of the spec.
        """
        if key not in self._functions:
            spec = BLADE_FUNCTIONS[key]
            fun = self.build(key)
            got = (fun.name(), tuple(fun.name_in()), tuple(fun.name_out()))
            if got != (spec.name, spec.inputs, spec.outputs):
                raise TypeError(f"{type(self).__name__}.{key} is {got}, not {(spec.name, spec.inputs, spec.outputs)}")
            self._functions[key] = fun
        return self._functions[key]

    def fast(self, names: tuple, compiled: bool = True, announce=None) -> dict[str, ca.Function]:
        """The Functions ``names`` prepared for many evaluations: the fast path of the solvers.

        Subexpressions shared and, with ``compiled`` and a C compiler, compiled once per
        model structure (the form, its discretisation and symrotor's sources; never per set
        of blade properties, which stay inputs) and cached on disk (:mod:`symrotor.codegen`).
        ``root_loads`` carries its Jacobian, which the trim's targets need. Built once per
        model and process.
        """
        where = str(cache_dir()) if compiled else None
        missing = tuple(n for n in names if (n, where) not in self._fast)
        if missing:
            funs = {n: self.function(n) for n in missing}
            if compiled:
                funs, _ = compiled_functions(funs, self.library_key(), ("root_loads",), announce)
            else:
                funs = {n: shared_subexpressions(f) for n, f in funs.items()}
            self._fast.update({(n, where): f for n, f in funs.items()})
        return {n: self._fast[(n, where)] for n in names}

    def library_key(self) -> str:
        """The key of this model structure's compiled libraries."""
        return cache_key("blade", type(self).__name__, self.disc)

    def fast_is_cached(self, names: tuple) -> bool:
        """Whether :meth:`fast` would load every Function ``names`` compiled without compiling
        (their libraries are in the cache), e.g. to choose the virtual machine instead."""
        key = self.library_key()
        return all(is_cached(BLADE_FUNCTIONS[n].name, f"{key}-{n}") for n in names)

    def tip_deflection(self, q: np.ndarray) -> dict:
        """Tip deflections of coordinates ``q`` (:meth:`BladeDiscretisation.tip_deflection`).

        For one state (``q`` of shape (n,)) the values are floats: ``w_tip_over_R``,
        ``v_tip_over_R`` and ``phi_tip`` (rad).
        """
        tips = self.disc.tip_deflection(np.asarray(q, dtype=float))
        return {k: float(v) if np.ndim(v) == 0 else v for k, v in tips.items()}
